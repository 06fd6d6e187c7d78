/* Detune firmware — rate limiter and saturation. */
#include "detune/rate_limiter.h"

#include <stddef.h>

#include "param_check.h"

void dtn_rate_limiter_default_params(dtn_rate_limiter_params_t *params)
{
    if (params == NULL) {
        return;
    }
    params->dt = DTN_R(0.1);
    params->rate_max = DTN_R(1.0);
}

dtn_status_t dtn_rate_limiter_init(dtn_rate_limiter_state_t *state, const dtn_rate_limiter_params_t *params)
{
    if (state == NULL || params == NULL) {
        return DTN_ERR_NULL;
    }
    dtn_status_t st = dtn_check_dt(params->dt);
    if (st != DTN_OK) {
        return st;
    }
    if (!DTN_ISFINITE(params->rate_max)) {
        return DTN_ERR_NOT_FINITE;
    }
    if (!(params->rate_max > DTN_R(0.0))) {
        return DTN_ERR_RANGE;
    }
    state->step_max = params->rate_max * params->dt;
    state->inv_dt = DTN_R(1.0) / params->dt;
    state->y = DTN_R(0.0);
    state->rate = DTN_R(0.0);
    state->primed = false;
    return DTN_OK;
}

void dtn_rate_limiter_reset(dtn_rate_limiter_state_t *state, dtn_real_t y)
{
    if (state == NULL || !DTN_ISFINITE(y)) {
        return;
    }
    state->y = dtn_clip_big(y);
    state->rate = DTN_R(0.0);
    state->primed = true;
}

dtn_real_t dtn_rate_limiter_step(dtn_rate_limiter_state_t *state, dtn_real_t u)
{
    if (!DTN_ISFINITE(u)) {
        state->rate = DTN_R(0.0);
        return state->y;
    }
    u = dtn_clip_big(u);
    if (!state->primed) {
        state->y = u;
        state->rate = DTN_R(0.0);
        state->primed = true;
        return u;
    }
    const dtn_real_t delta = dtn_saturate(u - state->y, -state->step_max, state->step_max);
    const dtn_real_t y = state->y + delta;
    state->rate = (y - state->y) * state->inv_dt;
    state->y = y;
    return y;
}

dtn_real_t dtn_saturate(dtn_real_t x, dtn_real_t lo, dtn_real_t hi)
{
    if (x > hi) {
        return hi;
    }
    if (x >= lo) {
        return x;
    }
    return lo; /* x < lo, or x is NaN */
}
