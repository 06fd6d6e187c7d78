/* GNSS positions (ddmm.mmmm, dddmm.mmmm + hemisphere) to the bridge's local
 * north/east frame: equirectangular projection around a reference point with
 * the WGS-84 radii of curvature there (nmea_decode.h). */
#include <string.h>

#include "../math/real_math.h"
#include "nmea_private.h"

#define WGS84_A DTN_R(6378137.0)               /* m, semi-major axis */
#define WGS84_E2 DTN_R(6.69437999014e-3)       /* first eccentricity squared, f (2 - f) */
#define RAD_PER_MINUTE DTN_R(2.908882086657216e-4) /* pi / 10800 */
#define MINUTES_HALF_TURN 10800                /* 180 deg */

static const int64_t POWER_OF_TEN[19] = {
    1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000, 1000000000, 10000000000,
    100000000000, 1000000000000, 10000000000000, 100000000000000, 1000000000000000,
    10000000000000000, 100000000000000000, 1000000000000000000};

void dtn_nmea_position_init(dtn_nmea_decode_state_t *state, const dtn_nmea_decode_params_t *params)
{
    const dtn_real_t angle[2] = {params->reference_latitude, params->reference_longitude};
    for (int i = 0; i < 2; ++i) {
        const dtn_real_t degrees = angle[i] * DTN_R(180.0) / DTN_PI;
        state->reference_degrees[i] = (int32_t)degrees; /* toward zero: minutes keep the sign */
        state->reference_minutes[i] = (degrees - (dtn_real_t)state->reference_degrees[i]) * DTN_R(60.0);
    }
    const dtn_real_t s = DTN_SIN(params->reference_latitude);
    const dtn_real_t w = DTN_R(1.0) - WGS84_E2 * s * s;
    state->normal_radius = WGS84_A / DTN_SQRT(w);
    state->meridian_radius = WGS84_A * (DTN_R(1.0) - WGS84_E2) / (w * DTN_SQRT(w));
}

/* An angle field and its hemisphere letter, as whole degrees and minutes with
 * the hemisphere's sign. `degree_digits_max`: 90 or 180. */
static dtn_nmea_error_t read_angle(const dtn_nmea_sentence_t *s, int index, int32_t max_degrees,
                                   char positive, char negative, int32_t *degrees, dtn_real_t *minutes)
{
    if (index + 1 >= s->field_count) {
        return DTN_NMEA_ERR_FIELD_COUNT;
    }
    dtn_nmea_decimal_t d;
    dtn_nmea_error_t e = dtn_nmea_field_decimal(s->field[index], &d);
    char hemisphere = '\0';
    if (e == DTN_NMEA_OK) {
        e = dtn_nmea_field_char(s, index + 1, &hemisphere);
    }
    if (e != DTN_NMEA_OK) {
        return e;
    }
    if (d.negative || (hemisphere != positive && hemisphere != negative) || s->field[index].text[0] == '+') {
        return DTN_NMEA_ERR_FIELD_SYNTAX;
    }
    const int64_t whole = d.digits / POWER_OF_TEN[d.scale]; /* dddmm */
    const int64_t fraction = d.digits % POWER_OF_TEN[d.scale];
    const dtn_real_t m = (dtn_real_t)(whole % 100) + (dtn_real_t)fraction / (dtn_real_t)POWER_OF_TEN[d.scale];
    if (whole / 100 > (int64_t)max_degrees || m >= DTN_R(60.0) ||
        (whole / 100 == (int64_t)max_degrees && m > DTN_R(0.0))) {
        return DTN_NMEA_ERR_FIELD_RANGE;
    }
    const int32_t sign = (hemisphere == positive) ? 1 : -1;
    *degrees = sign * (int32_t)(whole / 100);
    *minutes = (dtn_real_t)sign * m;
    return DTN_NMEA_OK;
}

/* The signed difference angle - reference in minutes of arc: whole degrees in
 * integers, so only the minutes (below 60) pass through dtn_real_t. */
static dtn_real_t minutes_from_reference(int32_t degrees, dtn_real_t minutes, int32_t ref_degrees,
                                         dtn_real_t ref_minutes, bool wraps)
{
    int32_t whole = (degrees - ref_degrees) * 60;
    if (wraps && whole > MINUTES_HALF_TURN) {
        whole -= 2 * MINUTES_HALF_TURN; /* across the antimeridian */
    } else if (wraps && whole < -MINUTES_HALF_TURN) {
        whole += 2 * MINUTES_HALF_TURN;
    } else {
        /* already the short way round */
    }
    return (dtn_real_t)whole + (minutes - ref_minutes);
}

dtn_nmea_error_t dtn_nmea_decode_position(const dtn_nmea_decode_state_t *state, const dtn_nmea_sentence_t *sentence,
                                          int lat_field, dtn_nmea_reading_t *reading)
{
    int32_t lat_deg = 0, lon_deg = 0;
    dtn_real_t lat_min = DTN_R(0.0), lon_min = DTN_R(0.0);
    dtn_nmea_error_t e = read_angle(sentence, lat_field, 90, 'N', 'S', &lat_deg, &lat_min);
    if (e == DTN_NMEA_OK) {
        e = read_angle(sentence, lat_field + 2, 180, 'E', 'W', &lon_deg, &lon_min);
    }
    if (e != DTN_NMEA_OK) {
        return e;
    }
    const dtn_real_t dlat = RAD_PER_MINUTE * minutes_from_reference(lat_deg, lat_min, state->reference_degrees[0],
                                                                    state->reference_minutes[0], false);
    const dtn_real_t dlon = RAD_PER_MINUTE * minutes_from_reference(lon_deg, lon_min, state->reference_degrees[1],
                                                                    state->reference_minutes[1], true);
    const dtn_real_t lat0 = RAD_PER_MINUTE * ((dtn_real_t)state->reference_degrees[0] * DTN_R(60.0) +
                                              state->reference_minutes[0]);
    reading->value[0] = state->meridian_radius * dlat;
    reading->value[1] = state->normal_radius * DTN_COS(lat0 + DTN_R(0.5) * dlat) * dlon;
    reading->present |= 3u;
    return DTN_NMEA_OK;
}
