/* Detune firmware — the building blocks both L1 adaptive laws share (control/):
 * the filter D(s), the projection operator and the 2x2 Lyapunov solution.
 * The laws: l1_speed.h (Section 7.5.2) and l1_heading.h (Section 7.5.3).
 *
 * Thesis Section 7.5 (Hovakimyan and Cao 2010, Sections 2.2 and 2.4-2.5).
 *
 * ---- discretisation (both) -----------------------------------------------
 * D(s) is discretised exactly (zero-order hold of its input) with dt; the
 * loop through eta is closed in discrete time (D is strictly proper, so
 * there is no algebraic loop), and init rejects (DTN_ERR_TIME_SCALE) gains
 * for which that discrete loop is unstable over the projection bounds of
 * the input gain. The predictor and the adaptation laws are integrated over
 * each bridge step with `substeps` semi-implicit Euler steps (estimates
 * first, then the predictor with the new estimates), the measurements and
 * the control held (they are sampled every dt); init rejects
 * (DTN_ERR_TIME_SCALE) a Gamma P so large that this integration is unstable
 * (estimate of the adaptation frequency times the substep above 1).
 * Proj is the scalar projection operator of Hovakimyan and Cao (Definition
 * B.3) on [lo, hi] with a boundary layer of relative width proj_eps:
 * Proj(th, y) = y (1 - f(th)) when f > 0 and y points outwards, y otherwise,
 * f = ((th - c)^2 - h_in^2) / (h^2 - h_in^2), c the centre, h the half width,
 * h_in = (1 - proj_eps) h; after each substep the estimate is clamped to
 * [lo, hi] (the exact projection of the Euler step), so it never leaves it.
 * Control saturation (shaft or rudder limits) is fed back: eta and the
 * predictor use the applied (clamped) control, which is the anti-windup.
 *
 */
#ifndef DETUNE_L1_ADAPTIVE_H
#define DETUNE_L1_ADAPTIVE_H

#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Exact ZOH discretisation of D(s) = (s + omega_0) / (s^2 + omega_n s):
 * x' = [0 1; 0 -omega_n] x + [0 1]^T e, y = omega_0 x_1 + x_2. */
typedef struct {
    dtn_real_t phi[2][2];
    dtn_real_t gam[2];
    dtn_real_t c[2];
    dtn_real_t x[2];
} dtn_l1_filter_t;

/* D(s) with corner omega_0 = w0 and omega_n = wn, ZOH-discretised with dt, state zero. */
void dtn_l1_filter_init(dtn_l1_filter_t *f, dtn_real_t w0, dtn_real_t wn, dtn_real_t dt);
/* Its output y = C x. */
dtn_real_t dtn_l1_filter_out(const dtn_l1_filter_t *f);
/* The state after one step with input e (the filter itself unchanged). */
void dtn_l1_filter_next(const dtn_l1_filter_t *f, dtn_real_t e, dtn_real_t x[2]);
/* One step with input e. */
void dtn_l1_filter_step(dtn_l1_filter_t *f, dtn_real_t e);
/* Is the discrete loop x+ = (Phi - gk Gamma C) x stable (Jury, 2x2)? */
bool dtn_l1_loop_stable(const dtn_l1_filter_t *f, dtn_real_t gk);
/* x clamped to [lo, hi]; *at set when it is at a bound. */
dtn_real_t dtn_l1_clamp_estimate(dtn_real_t x, dtn_real_t lo, dtn_real_t hi, bool *at);

/* Helpers, exposed for the tests and tools: the scalar projection operator,
 * and the Lyapunov solution of A_m^T P + P A_m = -q I for A_m = [0 1; a1 a2]. */
dtn_real_t dtn_l1_proj(dtn_real_t theta, dtn_real_t y, dtn_real_t lo, dtn_real_t hi, dtn_real_t eps);
void dtn_l1_lyapunov2(dtn_real_t a1, dtn_real_t a2, dtn_real_t q, dtn_real_t p[2][2]);

#ifdef __cplusplus
}
#endif

#endif
