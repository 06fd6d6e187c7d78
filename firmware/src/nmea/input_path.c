/* The firmware's NMEA input path (nmea_decode.h): params, readings applied to
 * the samples, and parse + decode + apply + count for one line. */
#include "detune/nmea_decode.h"

#include "../math/real_math.h"
#include "nmea_private.h"

void dtn_nmea_decode_default_params(dtn_nmea_decode_params_t *params)
{
    params->reference_latitude = DTN_R(0.0);
    params->reference_longitude = DTN_R(0.0);
    params->rudder_scale = -DTN_PI / DTN_R(180.0); /* a calibrated indicator, RSA + starboard */
    params->shaft_number = 0u;
}

dtn_status_t dtn_nmea_decode_init(dtn_nmea_decode_state_t *state, const dtn_nmea_decode_params_t *params)
{
    if (state == NULL || params == NULL) {
        return DTN_ERR_NULL;
    }
    const dtn_real_t v[] = {params->reference_latitude, params->reference_longitude, params->rudder_scale};
    for (int i = 0; i < (int)(sizeof v / sizeof v[0]); ++i) {
        if (!DTN_ISFINITE(v[i])) {
            return DTN_ERR_NOT_FINITE;
        }
    }
    if (DTN_FABS(params->reference_latitude) > DTN_R(0.5) * DTN_PI || DTN_FABS(params->reference_longitude) > DTN_PI ||
        params->rudder_scale == DTN_R(0.0) || DTN_FABS(params->rudder_scale) > DTN_R(10.0) ||
        params->shaft_number > 99u) {
        return DTN_ERR_RANGE;
    }
    dtn_nmea_position_init(state, params);
    state->seapath_attitude_quality = -1;
    return DTN_OK;
}

static dtn_sample_header_t *header_of(dtn_bridge_inputs_t *in, dtn_input_channel_t channel)
{
    dtn_sample_header_t *h = &in->rudder.h;
    if (channel == DTN_INPUT_MRU) {
        h = &in->mru.h;
    } else if (channel == DTN_INPUT_GYRO) {
        h = &in->gyro.h;
    } else if (channel == DTN_INPUT_SPEEDLOG) {
        h = &in->speedlog.h;
    } else if (channel == DTN_INPUT_GNSS) {
        h = &in->gnss.h;
    } else if (channel == DTN_INPUT_SHAFT) {
        h = &in->shaft.h;
    } else {
        h = &in->rudder.h;
    }
    return h;
}

static dtn_real_t *value_of(dtn_bridge_inputs_t *in, dtn_input_channel_t channel, int i)
{
    dtn_real_t *const mru[] = {&in->mru.roll,      &in->mru.pitch,      &in->mru.heave,
                               &in->mru.roll_rate, &in->mru.pitch_rate, &in->mru.yaw_rate};
    dtn_real_t *const gnss[] = {&in->gnss.north, &in->gnss.east, &in->gnss.sog, &in->gnss.cog};
    dtn_real_t *const single[] = {NULL, &in->gyro.heading,      &in->speedlog.speed,
                                  NULL, &in->shaft.shaft_speed, &in->rudder.angle};
    if (channel == DTN_INPUT_MRU) {
        return mru[i];
    }
    return (channel == DTN_INPUT_GNSS) ? gnss[i] : single[channel];
}

void dtn_nmea_apply(const dtn_nmea_reading_t *reading, int64_t utime_us, dtn_bridge_inputs_t *inputs)
{
    /* One unsigned comparison: an enum may be unsigned (arm-none-eabi's short enums). */
    if (reading->present == 0u || (unsigned)reading->channel >= (unsigned)DTN_INPUT_COUNT) {
        return;
    }
    const int n = dtn_input_value_count(reading->channel);
    for (int i = 0; i < n; ++i) {
        if ((reading->present & (1u << (unsigned)i)) != 0u) {
            *value_of(inputs, reading->channel, i) = reading->value[i];
        }
    }
    dtn_sample_header_t *h = header_of(inputs, reading->channel);
    h->utime_us = utime_us;
    h->valid = true;
    h->fresh = true;
}

static void count(dtn_nmea_counters_t *counters, int channel, dtn_nmea_error_t e)
{
    if (counters == NULL) {
        return;
    }
    /* saturating: a flood must not wrap a counter back to a small number */
    uint32_t *c = (e == DTN_NMEA_OK) ? &counters->accepted[channel] : &counters->refused[channel][e];
    *c = (*c == UINT32_MAX) ? *c : *c + 1u;
}

dtn_nmea_error_t dtn_nmea_read_sentence(dtn_nmea_decode_state_t *state, const dtn_nmea_decode_params_t *params,
                                        const char *line, size_t length, int64_t utime_us, dtn_bridge_inputs_t *inputs,
                                        dtn_nmea_counters_t *counters)
{
    dtn_nmea_sentence_t s;
    dtn_nmea_error_t e = dtn_nmea_parse(line, length, &s);
    if (e != DTN_NMEA_OK) {
        count(counters, DTN_NMEA_CHANNEL_UNKNOWN, e);
        return e;
    }
    dtn_nmea_reading_t r;
    e = dtn_nmea_decode(state, params, &s, &r);
    count(counters, dtn_nmea_channel_of(&s), e);
    if (e == DTN_NMEA_OK) {
        dtn_nmea_apply(&r, utime_us, inputs);
    }
    return e;
}
