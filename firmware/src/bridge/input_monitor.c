/* Detune firmware — input monitor (see input_monitor.h). */
#include "detune/input_monitor.h"

#include <stddef.h>
#include <string.h>

#include "../math/param_check.h"

#define DEG DTN_R(0.017453292519943295)

int dtn_input_value_count(dtn_input_channel_t channel)
{
    static const int counts[DTN_INPUT_COUNT] = {6, 1, 1, 4, 1, 1};
    const unsigned index = (unsigned)channel; /* enums may be unsigned (ARM EABI) */
    return index < (unsigned)DTN_INPUT_COUNT ? counts[index] : 0;
}

static void set_range(dtn_input_channel_params_t *c, int i, dtn_real_t lo, dtn_real_t hi)
{
    c->min[i] = lo;
    c->max[i] = hi;
}

void dtn_input_monitor_default_params(dtn_input_monitor_params_t *p)
{
    if (p == NULL) {
        return;
    }
    memset(p, 0, sizeof *p);
    /* MRU at 20 Hz: 0.5 s is 10 samples; a real MRU's noise changes the last
     * bits every sample, so 2 s (40 samples) bit-identical is a frozen unit.
     * +-60 deg roll is beyond any ship that is still upright. */
    dtn_input_channel_params_t *c = &p->channel[DTN_INPUT_MRU];
    c->timeout = DTN_R(0.5);
    c->freeze_time = DTN_R(2.0);
    set_range(c, 0, -DTN_R(60.0) * DEG, DTN_R(60.0) * DEG); /* roll */
    set_range(c, 1, -DTN_R(60.0) * DEG, DTN_R(60.0) * DEG); /* pitch */
    set_range(c, 2, -DTN_R(20.0), DTN_R(20.0));             /* heave, m */
    set_range(c, 3, -DTN_R(1.0), DTN_R(1.0));               /* roll rate */
    set_range(c, 4, -DTN_R(1.0), DTN_R(1.0));               /* pitch rate */
    set_range(c, 5, -DTN_R(1.0), DTN_R(1.0));               /* yaw rate */
    /* Gyrocompass at 10 Hz. Heading accepted within +-2 pi (unwrapped or wrapped). */
    c = &p->channel[DTN_INPUT_GYRO];
    c->timeout = DTN_R(1.0);
    c->freeze_time = DTN_R(5.0);
    set_range(c, 0, -DTN_R(2.0) * DTN_PI, DTN_R(2.0) * DTN_PI);
    /* Speed log at 2 Hz: 3 s is 6 samples. Quantised to 0.01 m/s, so allow
     * 20 s of identical readings on a steady ship before calling it frozen. */
    c = &p->channel[DTN_INPUT_SPEEDLOG];
    c->timeout = DTN_R(3.0);
    c->freeze_time = DTN_R(20.0);
    set_range(c, 0, -DTN_R(5.0), DTN_R(25.0));
    /* GNSS at 1 Hz. */
    c = &p->channel[DTN_INPUT_GNSS];
    c->timeout = DTN_R(3.0);
    c->freeze_time = DTN_R(10.0);
    set_range(c, 0, -DTN_R(1.0e7), DTN_R(1.0e7));
    set_range(c, 1, -DTN_R(1.0e7), DTN_R(1.0e7));
    set_range(c, 2, DTN_R(0.0), DTN_R(30.0));
    set_range(c, 3, -DTN_R(2.0) * DTN_PI, DTN_R(2.0) * DTN_PI);
    /* Shaft tachometer at 10 Hz. */
    c = &p->channel[DTN_INPUT_SHAFT];
    c->timeout = DTN_R(1.0);
    c->freeze_time = DTN_R(5.0);
    set_range(c, 0, -DTN_R(5.0), DTN_R(5.0));
    /* Rudder indicator at 10 Hz; freezing not checked (see header). */
    c = &p->channel[DTN_INPUT_RUDDER];
    c->timeout = DTN_R(1.0);
    c->freeze_time = DTN_R(0.0);
    set_range(c, 0, -DTN_R(45.0) * DEG, DTN_R(45.0) * DEG);
}

dtn_status_t dtn_input_monitor_init(dtn_input_monitor_state_t *state, const dtn_input_monitor_params_t *p)
{
    if (state == NULL || p == NULL) {
        return DTN_ERR_NULL;
    }
    for (int ch = 0; ch < DTN_INPUT_COUNT; ++ch) {
        const dtn_input_channel_params_t *c = &p->channel[ch];
        const dtn_real_t t[] = {c->timeout, c->freeze_time};
        dtn_status_t st = dtn_check_finite(t, 2);
        if (st != DTN_OK) {
            return st;
        }
        if (!(c->timeout > DTN_R(0.0)) || c->freeze_time < DTN_R(0.0)) {
            return DTN_ERR_RANGE;
        }
        const int n = dtn_input_value_count((dtn_input_channel_t)ch);
        st = dtn_check_finite(c->min, n);
        if (st == DTN_OK) {
            st = dtn_check_finite(c->max, n);
        }
        if (st != DTN_OK) {
            return st;
        }
        for (int i = 0; i < n; ++i) {
            if (!(c->min[i] < c->max[i])) {
                return DTN_ERR_ORDER;
            }
        }
    }
    memset(state, 0, sizeof *state);
    return DTN_OK;
}

/* The sample of a channel: its header and its values in a fixed order. */
static const dtn_sample_header_t *sample_of(const dtn_bridge_inputs_t *in, int ch, dtn_real_t v[DTN_INPUT_MAX_VALUES])
{
    switch (ch) {
    case DTN_INPUT_MRU:
        v[0] = in->mru.roll;
        v[1] = in->mru.pitch;
        v[2] = in->mru.heave;
        v[3] = in->mru.roll_rate;
        v[4] = in->mru.pitch_rate;
        v[5] = in->mru.yaw_rate;
        return &in->mru.h;
    case DTN_INPUT_GYRO:
        v[0] = in->gyro.heading;
        return &in->gyro.h;
    case DTN_INPUT_SPEEDLOG:
        v[0] = in->speedlog.speed;
        return &in->speedlog.h;
    case DTN_INPUT_GNSS:
        v[0] = in->gnss.north;
        v[1] = in->gnss.east;
        v[2] = in->gnss.sog;
        v[3] = in->gnss.cog;
        return &in->gnss.h;
    case DTN_INPUT_SHAFT:
        v[0] = in->shaft.shaft_speed;
        return &in->shaft.h;
    default:
        v[0] = in->rudder.angle;
        return &in->rudder.h;
    }
}

/* b - a in seconds. The difference is taken in uint64 (it cannot overflow,
 * whatever the timestamps: a fuzzed or corrupt utime may be anything) and
 * converted afterwards: converting each absolute utime first would lose the
 * difference in a float build (epoch microseconds, 1.7e15, are 134 s apart
 * in float). */
static dtn_real_t seconds_between(int64_t a, int64_t b)
{
    const bool forward = b >= a;
    const uint64_t d = forward ? (uint64_t)b - (uint64_t)a : (uint64_t)a - (uint64_t)b;
    const dtn_real_t seconds = (dtn_real_t)d * DTN_R(1.0e-6);
    return forward ? seconds : -seconds;
}

/* Count a condition on its onset only; keep its bit while it lasts. */
static void hold_condition(dtn_input_channel_state_t *s, dtn_fault_kind_t kind, bool on)
{
    const uint32_t bit = 1u << (unsigned)kind;
    if (on && (s->faults & bit) == 0u) {
        s->counts[kind]++;
    }
    s->faults = on ? (s->faults | bit) : (s->faults & ~bit);
}

dtn_status_t dtn_input_monitor_step(dtn_input_monitor_state_t *state, const dtn_input_monitor_params_t *p, int64_t now,
                                    const dtn_bridge_inputs_t *in, dtn_input_monitor_output_t *out)
{
    if (state == NULL || p == NULL || in == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    if (!state->started) {
        state->started = true;
        state->start_utime = now;
    }
    bool refused = false;
    for (int ch = 0; ch < DTN_INPUT_COUNT; ++ch) {
        dtn_input_channel_state_t *s = &state->channel[ch];
        const dtn_input_channel_params_t *c = &p->channel[ch];
        const int n = dtn_input_value_count((dtn_input_channel_t)ch);
        dtn_real_t v[DTN_INPUT_MAX_VALUES] = {0};
        const dtn_sample_header_t *h = sample_of(in, ch, v);
        /* Per-sample faults are cleared each cycle and set by a refused sample. */
        s->faults &= ~((1u << DTN_FAULT_NOT_FINITE) | (1u << DTN_FAULT_RANGE) | (1u << DTN_FAULT_TIME_BACKWARDS));
        bool usable = false;
        if (h->valid && h->fresh) {
            bool finite = true, in_range = true;
            for (int i = 0; i < n; ++i) {
                finite = finite && DTN_ISFINITE(v[i]);
                in_range = in_range && v[i] >= c->min[i] && v[i] <= c->max[i];
            }
            dtn_fault_kind_t why = DTN_FAULT_KINDS;
            if (!finite) {
                why = DTN_FAULT_NOT_FINITE;
            } else if (!in_range) {
                why = DTN_FAULT_RANGE;
            } else if (s->ever_usable && h->utime_us < s->last_usable_utime) {
                why = DTN_FAULT_TIME_BACKWARDS;
            }
            if (why != DTN_FAULT_KINDS) {
                s->counts[why]++;
                s->faults |= 1u << (unsigned)why;
                refused = true;
            } else {
                usable = true;
                const bool same = s->ever_usable && memcmp(v, s->last_values, sizeof(dtn_real_t) * (size_t)n) == 0;
                if (!same) {
                    s->same_since_utime = h->utime_us;
                    memcpy(s->last_values, v, sizeof(dtn_real_t) * (size_t)n);
                }
                s->ever_usable = true;
                s->last_usable_utime = h->utime_us;
            }
        }
        /* Conditions over time: judged against the cycle's clock. */
        const dtn_real_t since_start = seconds_between(state->start_utime, now);
        hold_condition(s, DTN_FAULT_MISSING, !s->ever_usable && since_start > c->timeout);
        hold_condition(s, DTN_FAULT_STALE, s->ever_usable && seconds_between(s->last_usable_utime, now) > c->timeout);
        hold_condition(s, DTN_FAULT_FROZEN,
                       s->ever_usable && c->freeze_time > DTN_R(0.0) &&
                           seconds_between(s->same_since_utime, s->last_usable_utime) > c->freeze_time);
        const uint32_t unhealthy = (1u << DTN_FAULT_STALE) | (1u << DTN_FAULT_FROZEN) | (1u << DTN_FAULT_MISSING);
        const bool frozen = (s->faults & (1u << DTN_FAULT_FROZEN)) != 0u;
        out->usable[ch] = usable && !frozen;
        out->healthy[ch] = s->ever_usable && (s->faults & unhealthy) == 0u;
        out->faults[ch] = s->faults;
    }
    return refused ? DTN_ERR_INPUT : DTN_OK;
}
