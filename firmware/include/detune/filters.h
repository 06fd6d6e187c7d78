/* Detune firmware — linear filters (math/).
 *
 * All three filters are discretised with the bilinear (Tustin) transform with
 * frequency prewarping at the corner frequency omega_c:
 *     s  ->  K (z - 1) / (z + 1),   K = omega_c / tan(omega_c dt / 2).
 * Why Tustin + prewarp: the discrete filter then has exactly the continuous
 * gain and phase at omega_c (so the -3 dB point of the first-order filters
 * and the -6 dB / -90 deg point of the second-order one sit exactly at the
 * design corner), the DC gain is exact (1 for low-pass, 0 for high-pass), and
 * the map is stable for every stable continuous filter. The price is a
 * frequency warping elsewhere that is O((omega dt)^2) for omega << pi/dt.
 *
 * Contract of the math primitives: init checks the params and stores the
 * discrete coefficients in the state, so the step needs only the state.
 * A non-finite input is ignored (state unchanged, the last output returned);
 * finite inputs are clipped to +-1e15 so that any finite input gives a finite
 * output. The filters start at rest (zero state); `_reset` puts them in the
 * steady state for a constant input.
 */
#ifndef DETUNE_FILTERS_H
#define DETUNE_FILTERS_H

#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- first order: omega_c / (s + omega_c) and s / (s + omega_c) ---------- */

typedef struct {
    dtn_real_t dt;      /* s, > 0 */
    dtn_real_t omega_c; /* corner frequency, rad/s, 0 < omega_c < pi/dt */
} dtn_filter1_params_t;

typedef struct {
    dtn_real_t b0, b1, a1; /* y[k] = b0 u[k] + b1 u[k-1] - a1 y[k-1] */
    dtn_real_t u_prev, y_prev;
} dtn_filter1_state_t;

/* dt = 0.1 s, omega_c = 0.1 rad/s. */
void dtn_filter1_default_params(dtn_filter1_params_t *params);

dtn_status_t dtn_lowpass1_init(dtn_filter1_state_t *state, const dtn_filter1_params_t *params);
dtn_status_t dtn_highpass1_init(dtn_filter1_state_t *state, const dtn_filter1_params_t *params);
/* Steady state for the constant input u: the low-pass outputs u, the high-pass 0. */
void dtn_filter1_reset(dtn_filter1_state_t *state, dtn_real_t u);
dtn_real_t dtn_filter1_step(dtn_filter1_state_t *state, dtn_real_t u);

/* ---- second order low-pass: wn^2 / (s^2 + 2 zeta wn s + wn^2) ------------ */

typedef struct {
    dtn_real_t dt;      /* s, > 0 */
    dtn_real_t omega_n; /* natural frequency (prewarp point), rad/s, 0 < omega_n < pi/dt */
    dtn_real_t zeta;    /* damping ratio, 0 < zeta <= 10 */
} dtn_lowpass2_params_t;

typedef struct {
    dtn_real_t b0, b1, b2, a1, a2; /* direct form II transposed */
    dtn_real_t s1, s2;
    dtn_real_t y_prev;
} dtn_lowpass2_state_t;

/* dt = 0.1 s, omega_n = 0.1 rad/s, zeta = 1/sqrt(2) (Butterworth). */
void dtn_lowpass2_default_params(dtn_lowpass2_params_t *params);
dtn_status_t dtn_lowpass2_init(dtn_lowpass2_state_t *state, const dtn_lowpass2_params_t *params);
/* Steady state for the constant input u (output u). */
void dtn_lowpass2_reset(dtn_lowpass2_state_t *state, dtn_real_t u);
dtn_real_t dtn_lowpass2_step(dtn_lowpass2_state_t *state, dtn_real_t u);

#ifdef __cplusplus
}
#endif

#endif
