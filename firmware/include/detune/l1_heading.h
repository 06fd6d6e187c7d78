/* Detune firmware — L1 adaptive heading controller (control/), thesis Section 7.5.3
 * (the shared filter, projection and discretisation: l1_adaptive.h).
 *
 * ---- heading, Section 7.5.3 ----------------------------------------------
 * x = [psi, r], Nomoto (7.6) with the rudder as input:
 *     x' = A_m x + B (omega delta + theta^T x + sigma),                    (7.65)
 *     A_m = [0 1; a_m1 a_m2], B = [0 1]^T, omega = k_n/t_n, theta = [-a_m1, -a_m2 - 1/t_n]
 * predictor and adaptation (7.67)-(7.71) with xt = xh - x, P from
 *     A_m^T P + P A_m = -q I,
 *     thetah' = Gamma Proj(thetah, -xt^T P B x), sigmah' = Gamma Proj(sigmah, -xt^T P B),
 *     omegah' = Gamma Proj(omegah, -xt^T P B delta),
 * control (7.72): delta = -k D(s) (eta - k_g psi_d), eta = omegah delta + thetah^T x + sigmah,
 *     k_g = -1/(C^T A_m^-1 B) = -a_m1,  D(s) = (s + omega_0)/(s^2 + omega_n s).
 * The heading enters as its deviation from an origin set at reset (the
 * mission heading): the model is not periodic in psi (theta_1 psi), so x_1
 * must be a continuous angle; detuning stays within +-pi of the origin.
 *
 * ---- the steering gear inside D(s) (heading) -----------------------------
 * The rudder set-point is rate limited (delta_rate_max, the gear's 2.3 deg/s)
 * and saturated (delta_max) inside the filter: delta_(k+1) = a + b e_k is
 * affine in the filter input (b = -k c^T Gamma of the ZOH filter), and e_k is
 * clamped to the interval that keeps delta_(k+1) within delta_max and within
 * delta_rate_max dt of delta_k. The law then never asks for a rudder the gear
 * cannot give, and eta and the predictor carry the rudder it can. Without it
 * (a bridge rate limiter after the law, unknown to it) the filter integrates
 * the difference, the estimates wind up and the course-unstable Table 7.1
 * ship turns in circles (tests/firmware/test_l1_adaptive.cpp). Limitation,
 * measured, why the bridge does not use this loop yet (issue 5): with
 * k = 2500 the loop C(s) has omega k = 3.1 rad/s, and heading and yaw-rate
 * noise reach the command amplified by k dt = 250 rad per rad/s^2 of eta
 * (sigmah moves Gamma P B x~ dt per step); the SIL's sensors (0.1 deg,
 * 0.01 deg/s) give an RMS command rate of ~190 deg/s, 80 times the gear's
 * (0.7 deg/s without noise), and with the gear in the loop the ship is lost
 * again; without noise, in the closed limit-cycle ES loop of
 * tests/firmware/test_lces.cpp, a 2.3 deg/s gear inside D(s) also
 * lets the heading run away (max |psi| 13 rad). Lower Gamma (down to 0.1), tighter omega/theta bounds, measurement
 * pre-filters or the rudder indicator in the predictor did not cure it; a
 * C(s) slow enough for the gear (omega k ~ 0.2 rad/s) breaks (7.74) with the
 * thesis' A_m. The default therefore leaves the gear out.
 */
#ifndef DETUNE_L1_HEADING_H
#define DETUNE_L1_HEADING_H

#include "detune/l1_adaptive.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    dtn_real_t dt;                         /* s, > 0 */
    int32_t substeps;                      /* [1, 1000] */
    dtn_real_t a_m1, a_m2;                 /* A_m = [0 1; a_m1 a_m2], Hurwitz: a_m1 < 0, a_m2 < 0 */
    dtn_real_t gamma;                      /* Gamma_hd > 0 */
    dtn_real_t q;                          /* Q = q I > 0 */
    dtn_real_t k;                          /* k_hd > 0 */
    dtn_real_t omega_0;                    /* omega_0,hd > 0 */
    dtn_real_t omega_n;                    /* omega_n,hd > 0 */
    dtn_real_t theta_min[2], theta_max[2]; /* bounds of thetah */
    dtn_real_t sigma_min, sigma_max;       /* bounds of sigmah, rad/s^2 */
    dtn_real_t omega_min, omega_max;       /* bounds of omegah (input gain k_n/t_n), 1/s^2, 0 <= min < max */
    dtn_real_t theta0[2], sigma0, omega0;  /* initial estimates */
    dtn_real_t proj_eps;                   /* (0, 1) */
    dtn_real_t delta_max;                  /* rudder limit, rad, (0, pi/2] */
    dtn_real_t delta_rate_max;             /* rudder set-point rate limit (the steering gear's), rad/s, > 0 */
    dtn_real_t yaw_rate_max;               /* measured r clipped, rad/s, > 0 */
    bool use_rudder_feedback;              /* the predictor and omegah's regressor use the measured rudder angle */
} dtn_l1_heading_params_t;

typedef struct {
    dtn_real_t p[2][2]; /* Lyapunov solution */
    dtn_real_t pb[2];   /* P B */
    dtn_real_t k_g;
    dtn_real_t h;
    dtn_l1_filter_t d;
    dtn_real_t filter_b; /* -k c^T Gamma: d delta_(k+1) / d e */
    dtn_real_t x_hat[2];
    dtn_real_t theta_hat[2], sigma_hat, omega_hat;
    dtn_real_t delta;      /* last applied rudder set-point */
    dtn_real_t psi_origin; /* heading of x_1 = 0 */
    bool primed;
} dtn_l1_heading_state_t;

typedef struct {
    dtn_real_t rudder_setpoint; /* delta_r,d, rad */
    dtn_real_t psi_hat;         /* predictor heading, rad, (-pi, pi] */
    dtn_real_t r_hat;           /* predictor yaw rate, rad/s */
    dtn_real_t theta_hat[2], sigma_hat, omega_hat;
    bool saturated; /* rudder at +-delta_max, or the filter input clamped (rate or stop) */
    bool estimate_at_bound;
} dtn_l1_heading_output_t;

/* Defaults: the thesis' a_m1 = -0.01, a_m2 = -0.14 (A_m: omega = 0.1 rad/s,
 * zeta = 0.7), k = 2500, Gamma = 100, omega_0 = 0.0667, omega_n = 0.2 rad/s;
 * q = 1e-3 (Q arbitrary in the thesis; with q = 1 the sigma adaptation
 * rings at sqrt(Gamma P_22) = 190 rad/s, which a 10 Hz bridge cannot
 * integrate; 1e-3 puts it at 6 rad/s, above the 3 rad/s of C(s)); true
 * values for Table 7.1: omega = k_n/t_n = 1.240e-3, theta = [0.01, 0.1462];
 * bounds theta_1 in [-0.1, 0.1], theta_2 in [-0.5, 0.5], sigma in
 * [-0.01, 0.01] rad/s^2, omega in [0, 5e-3] (4x the true gain); initial
 * estimates 0 (the thesis' Figure 7.14); proj_eps = 0.1; delta_max = 35 deg;
 * delta_rate_max = 1 rad/s (no gear limit: the loop of Section 7.5.3 and
 * Figure 7.14; the bridge's and the plant's gear is 2.3 deg/s, see above for
 * what setting it does and does not do); use_rudder_feedback = false;
 * substeps = 10; yaw_rate_max = 1 rad/s; dt = 0.1 s. */
void dtn_l1_heading_default_params(dtn_l1_heading_params_t *params);

dtn_status_t dtn_l1_heading_init(dtn_l1_heading_state_t *state, const dtn_l1_heading_params_t *params);

/* Sets the heading origin (x_1 = psi - psi_origin), puts the predictor at
 * (psi, r = 0), the estimates at their initial values and the filter at rest. */
void dtn_l1_heading_reset(dtn_l1_heading_state_t *state, const dtn_l1_heading_params_t *params, dtn_real_t psi_origin,
                          dtn_real_t psi);

/* One step with the desired heading psi_d, measured heading psi (rad), yaw
 * rate r (rad/s) and rudder angle delta_meas (rad; used when
 * use_rudder_feedback). Without a reset the first step resets with the
 * origin at psi. Non-finite input: nothing changes, out->rudder_setpoint
 * repeats the last set-point, DTN_ERR_INPUT. */
dtn_status_t dtn_l1_heading_step(dtn_l1_heading_state_t *state, const dtn_l1_heading_params_t *params, dtn_real_t psi_d,
                                 dtn_real_t psi, dtn_real_t r, dtn_real_t delta_meas, dtn_l1_heading_output_t *out);

#ifdef __cplusplus
}
#endif

#endif
