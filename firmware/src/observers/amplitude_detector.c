/* Detune firmware — limit-cycle amplitude detector (thesis Figure 7.18). */
#include "detune/amplitude_detector.h"

#include <stddef.h>

#include "../math/param_check.h"
#include "detune/rate_limiter.h"

void dtn_amplitude_detector_default_params(dtn_amplitude_detector_params_t *params)
{
    if (params == NULL) {
        return;
    }
    params->dt = DTN_R(0.1);
    params->omega_h = DTN_R(0.02);
    params->omega_l = DTN_R(0.08);
    params->zeta_l = DTN_R(0.70710678118654752);
    params->input_max = DTN_R(1.5707963267948966);
}

dtn_status_t dtn_amplitude_detector_init(dtn_amplitude_detector_state_t *state,
                                         const dtn_amplitude_detector_params_t *params)
{
    if (state == NULL || params == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = dtn_check_dt(params->dt);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[4] = {params->omega_h, params->omega_l, params->zeta_l, params->input_max};
    st = dtn_check_finite(v, 4);
    if (st != DTN_OK) {
        return st;
    }
    if (!(params->input_max > DTN_R(0.0))) {
        return DTN_ERR_RANGE;
    }
    const dtn_filter1_params_t hp = {params->dt, params->omega_h};
    st = dtn_highpass1_init(&state->hp, &hp);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_lowpass2_params_t lp = {params->dt, params->omega_l, params->zeta_l};
    st = dtn_lowpass2_init(&state->lp, &lp);
    if (st != DTN_OK) {
        return st;
    }
    state->amplitude = DTN_R(0.0);
    return DTN_OK;
}

dtn_real_t dtn_amplitude_detector_step(dtn_amplitude_detector_state_t *state,
                                       const dtn_amplitude_detector_params_t *params, dtn_real_t phi,
                                       dtn_status_t *status)
{
    if (!DTN_ISFINITE(phi)) {
        if (status != NULL) {
            *status = DTN_ERR_INPUT;
        }
        return state->amplitude;
    }
    phi = dtn_saturate(phi, -params->input_max, params->input_max);
    /* The HP output is bounded by 2 input_max (its gain never exceeds 1 and
     * the Tustin HP overshoots a step by at most 2x), so its square is finite. */
    const dtn_real_t x = dtn_filter1_step(&state->hp, phi);
    const dtn_real_t m = dtn_lowpass2_step(&state->lp, x * x);
    /* The second-order LP can undershoot zero during transients: clamp. */
    state->amplitude = DTN_SQRT(DTN_R(2.0) * (m > DTN_R(0.0) ? m : DTN_R(0.0)));
    if (status != NULL) {
        *status = DTN_OK;
    }
    return state->amplitude;
}
