/* Detune firmware — MONITOR -> ACTIVE supervisor. */
#include "detune/supervisor.h"

#include <stddef.h>

#include "../math/param_check.h"

void dtn_supervisor_default_params(dtn_supervisor_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->kind = DTN_ACTIVATION_ROLL;
    p->activate_roll = DTN_R(0.05235987755982988); /* 3 deg, Sections 7.3.5, 7.5.5 */
    p->activate_time = DTN_R(300.0);               /* t1 of Table 6.2 */
}

dtn_status_t dtn_supervisor_init(dtn_supervisor_state_t *state, const dtn_supervisor_params_t *p)
{
    if (state == NULL || p == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(p->activate_roll) || !DTN_ISFINITE(p->activate_time)) {
        return DTN_ERR_NOT_FINITE;
    }
    if ((p->kind != DTN_ACTIVATION_ROLL && p->kind != DTN_ACTIVATION_TIME) || !(p->activate_roll > DTN_R(0.0)) ||
        p->activate_time < DTN_R(0.0)) {
        return DTN_ERR_RANGE;
    }
    state->active = false;
    state->activation_time = DTN_R(-1.0);
    return DTN_OK;
}

dtn_status_t dtn_supervisor_step(dtn_supervisor_state_t *state, const dtn_supervisor_params_t *p, bool detuning_enabled,
                                 dtn_real_t t, dtn_real_t amplitude, dtn_supervisor_output_t *out)
{
    if (state == NULL || p == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    const bool t_ok = DTN_ISFINITE(t);
    const bool a_ok = DTN_ISFINITE(amplitude);
    const bool alarm = a_ok && amplitude > p->activate_roll;
    bool trigger = false;
    if (p->kind == DTN_ACTIVATION_ROLL) {
        trigger = alarm && t_ok;
    } else {
        trigger = t_ok && t >= p->activate_time;
    }
    out->just_activated = false;
    if (detuning_enabled && !state->active && trigger) {
        state->active = true;
        state->activation_time = t;
        out->just_activated = true;
    }
    out->active = state->active;
    out->parametric_roll_alarm = alarm;
    out->activation_time = state->activation_time;
    return (t_ok && a_ok) ? DTN_OK : DTN_ERR_INPUT;
}
