/* Detune firmware — first- and second-order Tustin filters with prewarping. */
#include "detune/filters.h"

#include <stddef.h>

#include "param_check.h"

void dtn_filter1_default_params(dtn_filter1_params_t *params)
{
    if (params == NULL) {
        return;
    }
    params->dt = DTN_R(0.1);
    params->omega_c = DTN_R(0.1);
}

/* Prewarped Tustin constant K = omega / tan(omega dt / 2): with it the
 * discrete response equals the continuous one exactly at omega. */
static dtn_real_t prewarp(dtn_real_t omega, dtn_real_t dt)
{
    return omega / DTN_TAN(DTN_R(0.5) * omega * dt);
}

static dtn_status_t filter1_check(const dtn_filter1_state_t *state, const dtn_filter1_params_t *params)
{
    if (state == NULL || params == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = dtn_check_dt(params->dt);
    if (st != DTN_OK) {
        return st;
    }
    if (!DTN_ISFINITE(params->omega_c)) {
        return DTN_ERR_NOT_FINITE;
    }
    return dtn_check_corner(params->omega_c, params->dt);
}

dtn_status_t dtn_lowpass1_init(dtn_filter1_state_t *state, const dtn_filter1_params_t *params)
{
    dtn_status_t st = filter1_check(state, params);
    if (st != DTN_OK) {
        return st;
    }
    /* omega_c / (s + omega_c) with s = K (z-1)/(z+1):
     *   H(z) = omega_c (z + 1) / ((K + omega_c) z + (omega_c - K)). */
    const dtn_real_t w = params->omega_c;
    const dtn_real_t k = prewarp(w, params->dt);
    state->b0 = w / (k + w);
    state->b1 = state->b0;
    state->a1 = (w - k) / (k + w);
    state->u_prev = DTN_R(0.0);
    state->y_prev = DTN_R(0.0);
    return DTN_OK;
}

dtn_status_t dtn_highpass1_init(dtn_filter1_state_t *state, const dtn_filter1_params_t *params)
{
    dtn_status_t st = filter1_check(state, params);
    if (st != DTN_OK) {
        return st;
    }
    /* s / (s + omega_c):  H(z) = K (z - 1) / ((K + omega_c) z + (omega_c - K)). */
    const dtn_real_t w = params->omega_c;
    const dtn_real_t k = prewarp(w, params->dt);
    state->b0 = k / (k + w);
    state->b1 = -state->b0;
    state->a1 = (w - k) / (k + w);
    state->u_prev = DTN_R(0.0);
    state->y_prev = DTN_R(0.0);
    return DTN_OK;
}

void dtn_filter1_reset(dtn_filter1_state_t *state, dtn_real_t u)
{
    if (state == NULL || !DTN_ISFINITE(u)) {
        return;
    }
    u = dtn_clip_big(u);
    state->u_prev = u;
    /* DC gain (b0 + b1) / (1 + a1): 1 for the low-pass, 0 for the high-pass. */
    state->y_prev = (state->b1 == state->b0) ? u : DTN_R(0.0);
}

dtn_real_t dtn_filter1_step(dtn_filter1_state_t *state, dtn_real_t u)
{
    if (!DTN_ISFINITE(u)) {
        return state->y_prev;
    }
    u = dtn_clip_big(u);
    const dtn_real_t y = state->b0 * u + state->b1 * state->u_prev - state->a1 * state->y_prev;
    state->u_prev = u;
    state->y_prev = y;
    return y;
}

void dtn_lowpass2_default_params(dtn_lowpass2_params_t *params)
{
    if (params == NULL) {
        return;
    }
    params->dt = DTN_R(0.1);
    params->omega_n = DTN_R(0.1);
    params->zeta = DTN_R(0.70710678118654752);
}

dtn_status_t dtn_lowpass2_init(dtn_lowpass2_state_t *state, const dtn_lowpass2_params_t *params)
{
    if (state == NULL || params == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = dtn_check_dt(params->dt);
    if (st != DTN_OK) {
        return st;
    }
    const dtn_real_t v[2] = {params->omega_n, params->zeta};
    st = dtn_check_finite(v, 2);
    if (st != DTN_OK) {
        return st;
    }
    st = dtn_check_corner(params->omega_n, params->dt);
    if (st != DTN_OK) {
        return st;
    }
    if (!(params->zeta > DTN_R(0.0) && params->zeta <= DTN_R(10.0))) {
        return DTN_ERR_RANGE;
    }
    /* wn^2 / (s^2 + 2 zeta wn s + wn^2) with s = K (z-1)/(z+1):
     *   num = wn^2 (z + 1)^2
     *   den = (K^2 + 2 zeta wn K + wn^2) z^2 + 2 (wn^2 - K^2) z + (K^2 - 2 zeta wn K + wn^2). */
    const dtn_real_t w = params->omega_n;
    const dtn_real_t k = prewarp(w, params->dt);
    const dtn_real_t w2 = w * w;
    const dtn_real_t k2 = k * k;
    const dtn_real_t c = DTN_R(2.0) * params->zeta * w * k;
    const dtn_real_t d0 = k2 + c + w2;
    state->b0 = w2 / d0;
    state->b1 = DTN_R(2.0) * w2 / d0;
    state->b2 = w2 / d0;
    state->a1 = DTN_R(2.0) * (w2 - k2) / d0;
    state->a2 = (k2 - c + w2) / d0;
    state->s1 = DTN_R(0.0);
    state->s2 = DTN_R(0.0);
    state->y_prev = DTN_R(0.0);
    return DTN_OK;
}

void dtn_lowpass2_reset(dtn_lowpass2_state_t *state, dtn_real_t u)
{
    if (state == NULL || !DTN_ISFINITE(u)) {
        return;
    }
    u = dtn_clip_big(u);
    /* Steady state of the transposed direct form II with y = u:
     *   s2 = b2 u - a2 y,  s1 = b1 u - a1 y + s2. */
    state->y_prev = u;
    state->s2 = state->b2 * u - state->a2 * u;
    state->s1 = state->b1 * u - state->a1 * u + state->s2;
}

dtn_real_t dtn_lowpass2_step(dtn_lowpass2_state_t *state, dtn_real_t u)
{
    if (!DTN_ISFINITE(u)) {
        return state->y_prev;
    }
    u = dtn_clip_big(u);
    /* Transposed direct form II. */
    const dtn_real_t y = state->b0 * u + state->s1;
    state->s1 = state->b1 * u - state->a1 * y + state->s2;
    state->s2 = state->b2 * u - state->a2 * y;
    state->y_prev = y;
    return y;
}
