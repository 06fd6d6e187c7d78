/* Detune firmware — Chapter 6 ramp detuning (6.10)-(6.12). */
#include "detune/ramp.h"

#include <stddef.h>

#include "../math/param_check.h"
#include "detune/rate_limiter.h"

void dtn_ramp_default_params(dtn_ramp_params_t *p)
{
    if (p == NULL) {
        return;
    }
    p->dt = DTN_R(0.1);
    p->eps = DTN_R(-1.7889e-4); /* Table 6.2 */
    p->duration = DTN_R(288.0); /* t2 - t1 = 588 - 300 s, Table 6.2 */
    p->u_min = DTN_R(2.0);
    p->u_max = DTN_R(12.0);
    p->min_abs_cos = DTN_R(0.2);
}

dtn_status_t dtn_ramp_init(dtn_ramp_state_t *state, const dtn_ramp_params_t *p)
{
    if (state == NULL || p == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = dtn_check_dt(p->dt);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[] = {p->eps, p->duration, p->u_min, p->u_max, p->min_abs_cos};
    st = dtn_check_finite(v, (int)(sizeof v / sizeof v[0]));
    if (st != DTN_OK) {
        return st;
    }
    /* duration / dt must fit the step counter comfortably. */
    if (p->duration < DTN_R(0.0) || p->duration / p->dt > DTN_R(1.0e15) || !(p->min_abs_cos > DTN_R(0.0)) ||
        p->min_abs_cos > DTN_R(1.0)) {
        return DTN_ERR_RANGE;
    }
    if (p->u_min > p->u_max) {
        return DTN_ERR_ORDER;
    }
    state->started = false;
    state->steps = 0;
    state->steps_duration = (int64_t)(p->duration / p->dt + DTN_R(0.5));
    state->omega_e0 = DTN_R(0.0);
    state->omega_e_d = DTN_R(0.0);
    state->u_d = DTN_R(0.0);
    return DTN_OK;
}

dtn_status_t dtn_ramp_step(dtn_ramp_state_t *state, const dtn_ramp_params_t *p, const dtn_sea_t *sea, bool active,
                           dtn_real_t u_ref, dtn_real_t psi_ref, dtn_ramp_output_t *out)
{
    if (state == NULL || p == NULL || sea == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    out->active = active;
    out->limited = false;
    if (!DTN_ISFINITE(psi_ref) || (!state->started && !DTN_ISFINITE(u_ref))) {
        out->omega_e_desired = state->omega_e_d;
        out->speed_setpoint = state->u_d;
        return DTN_ERR_INPUT;
    }
    if (!active) {
        state->started = false;
        state->steps = 0;
        state->u_d = u_ref;
        state->omega_e_d = dtn_encounter_frequency(sea, u_ref, psi_ref);
        out->omega_e_desired = state->omega_e_d;
        out->speed_setpoint = u_ref;
        return DTN_OK;
    }
    if (!state->started) {
        /* t = t1: omega_e,0 from the current set-points (6.11). */
        state->started = true;
        state->steps = 0;
        state->omega_e0 = dtn_encounter_frequency(sea, u_ref, psi_ref);
        state->u_d = u_ref;
    }
    /* (6.11): t - t1 = steps dt, frozen at t2 - t1. */
    const dtn_real_t elapsed = (dtn_real_t)state->steps * p->dt;
    state->omega_e_d = state->omega_e0 + p->eps * elapsed;
    if (state->steps < state->steps_duration) {
        ++state->steps;
    }
    out->omega_e_desired = state->omega_e_d;

    /* (6.12), generalised by (7.16) to any heading with speed authority. */
    dtn_real_t u = state->u_d;
    const dtn_status_t st = dtn_speed_for_encounter_frequency(sea, state->omega_e_d, psi_ref, p->min_abs_cos, &u);
    if (st != DTN_OK) {
        out->speed_setpoint = state->u_d; /* hold: no authority */
        return st;
    }
    const dtn_real_t u_cl = dtn_saturate(u, p->u_min, p->u_max);
    out->limited = (u_cl != u);
    state->u_d = u_cl;
    out->speed_setpoint = u_cl;
    return DTN_OK;
}
