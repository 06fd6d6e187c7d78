/* Detune firmware — extremum seeking with limit-cycle minimisation (Figures 7.15-7.18). */
#include "detune/lces.h"

#include <stddef.h>

#include "../math/param_check.h"

void dtn_lces_default_params(dtn_lces_params_t *p)
{
    if (p == NULL) {
        return;
    }
    dtn_amplitude_detector_default_params(&p->detector);
    dtn_es_default_params(&p->es);
    p->es.omega = DTN_R(0.02);
    p->es.omega_h = DTN_R(0.008);
    p->es.omega_l = DTN_R(0.008);
    p->es.amplitude = DTN_R(0.008);
    p->es.gain = DTN_R(2.0e-4);
    p->es.inner_bandwidth = DTN_R(0.03);
    p->es.time_scale_ratio = DTN_R(1.5);
    p->es.theta_rate_max = DTN_R(2.0e-4);
    p->amplitude_scale = DTN_R(0.017453292519943295);
    p->omega_phi_min = DTN_R(0.25);
    p->hold_amplitude = DTN_R(0.0);
}

dtn_status_t dtn_lces_init(dtn_lces_state_t *state, const dtn_lces_params_t *p)
{
    if (state == NULL || p == NULL) {
        return DTN_ERR_NULL;
    }
    if (p->detector.dt != p->es.dt) {
        return DTN_ERR_DT;
    }
    dtn_status_t st = dtn_es_init(&state->es, &p->es);
    if (st == DTN_OK) {
        st = dtn_amplitude_detector_init(&state->detector, &p->detector);
    }
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[3] = {p->amplitude_scale, p->omega_phi_min, p->hold_amplitude};
    st = dtn_check_finite(v, 3);
    if (st != DTN_OK) {
        return st;
    }
    if (!(p->amplitude_scale > DTN_R(0.0)) || !(p->omega_phi_min > DTN_R(0.0)) || p->hold_amplitude < DTN_R(0.0)) {
        return DTN_ERR_RANGE;
    }
    /* The detector is part of the ES loop's plant: it must follow the
     * perturbation, and it must sit below the roll frequency. */
    if (p->es.omega * p->es.time_scale_ratio > p->detector.omega_l || !(p->detector.omega_h < p->omega_phi_min) ||
        !(p->detector.omega_l < p->omega_phi_min)) {
        return DTN_ERR_TIME_SCALE;
    }
    return DTN_OK;
}

void dtn_lces_reset(dtn_lces_state_t *state, const dtn_lces_params_t *p, dtn_real_t theta0)
{
    if (state == NULL || p == NULL) {
        return;
    }
    dtn_es_reset(&state->es, &p->es, theta0, DTN_R(0.0));
}

dtn_real_t dtn_lces_observe(dtn_lces_state_t *state, const dtn_lces_params_t *p, dtn_real_t phi, dtn_status_t *status)
{
    return dtn_amplitude_detector_step(&state->detector, &p->detector, phi, status);
}

dtn_status_t dtn_lces_step(dtn_lces_state_t *state, const dtn_lces_params_t *p, dtn_real_t phi, dtn_lces_output_t *out)
{
    if (state == NULL || p == NULL || out == NULL) {
        return DTN_ERR_NULL;
    }
    if (!DTN_ISFINITE(phi)) {
        out->omega_e_desired = state->es.setpoint;
        out->theta = state->es.theta;
        out->amplitude = state->detector.amplitude;
        return DTN_ERR_INPUT;
    }
    dtn_status_t st = DTN_OK;
    const dtn_real_t a = dtn_amplitude_detector_step(&state->detector, &p->detector, phi, &st);
    dtn_es_output_t eo;
    st = dtn_es_step_cost(&state->es, &p->es, a / p->amplitude_scale, a < p->hold_amplitude, &eo);
    out->omega_e_desired = eo.omega_e_desired;
    out->theta = eo.theta;
    out->amplitude = a;
    out->gradient = eo.gradient;
    out->limited = eo.limited;
    return st;
}
