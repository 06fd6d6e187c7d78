/* Detune firmware — rate limiter and saturation (math/).
 *
 * The rate limiter is exact in discrete time: each step the output moves
 * towards the input by at most rate_max * dt. Its first step after init (or
 * after `_reset` with no value) passes the input through unchanged, so a
 * limiter never starts by ramping from an arbitrary zero. A non-finite input
 * is ignored (output held).
 */
#ifndef DETUNE_RATE_LIMITER_H
#define DETUNE_RATE_LIMITER_H

#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    dtn_real_t dt;       /* s, > 0 */
    dtn_real_t rate_max; /* units/s, > 0 */
} dtn_rate_limiter_params_t;

typedef struct {
    dtn_real_t step_max; /* rate_max * dt */
    dtn_real_t y;        /* current output */
    dtn_real_t rate;     /* (y[k] - y[k-1]) / dt of the last step, units/s */
    dtn_real_t inv_dt;
    bool primed; /* false until the first input (or a reset with value) */
} dtn_rate_limiter_state_t;

/* dt = 0.1 s, rate_max = 1 unit/s. */
void dtn_rate_limiter_default_params(dtn_rate_limiter_params_t *params);
dtn_status_t dtn_rate_limiter_init(dtn_rate_limiter_state_t *state, const dtn_rate_limiter_params_t *params);
/* Sets the output to y (rate 0); the next step is rate limited from y. */
void dtn_rate_limiter_reset(dtn_rate_limiter_state_t *state, dtn_real_t y);
dtn_real_t dtn_rate_limiter_step(dtn_rate_limiter_state_t *state, dtn_real_t u);

/* min(max(x, lo), hi); NaN x gives lo (a defined, finite answer). Requires lo <= hi. */
dtn_real_t dtn_saturate(dtn_real_t x, dtn_real_t lo, dtn_real_t hi);

#ifdef __cplusplus
}
#endif

#endif
