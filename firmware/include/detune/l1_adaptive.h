/* Detune firmware — L1 adaptive speed and heading controllers (control/).
 *
 * Thesis Section 7.5 (Hovakimyan and Cao 2010, Sections 2.2 and 2.4-2.5).
 *
 * ---- speed, Section 7.5.2 ------------------------------------------------
 * Surge (7.1) with tau_1c = tau_a + tau_m, tau_m = -(a_sp - a_m)/b_sp u,
 * a_sp = x_u/(m - a11), b_sp = 1/(m - a11), theta = x_|u|u |u|, sigma = tau_1e:
 *     u' = a_m u + b_sp (tau_a + theta u + sigma)                         (7.56)
 * state predictor and adaptation with projection (7.58)-(7.61):
 *     uh' = a_m uh + b_sp (tau_a + thetah |u| + sigmah)
 *     thetah' = Gamma Proj(thetah, -ut P b_sp |u|),  sigmah' = Gamma Proj(sigmah, -ut P b_sp)
 *     ut = uh - u,  P = q / (-2 a_m)  (a_m P + P a_m = -q)
 * and the control law (7.62)
 *     tau_a = -k D(s) (eta - k_g u_d),  eta = tau_a + thetah |u| + sigmah,  k_g = -a_m / b_sp,
 *     D(s) = (s + omega_0) / (s^2 + omega_n s),  C(s) = k D / (1 + k D)   (7.63).
 * The effective thrust demand tau_1c,d = tau_a + tau_m is turned into the
 * shaft-speed set-point by inverting the propeller (7.51)-(7.52) on its
 * increasing branch (as in speed_controller.h), clamped to [n_min, n_max].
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
 * tests/firmware/test_limit_cycle_es.cpp, a 2.3 deg/s gear inside D(s) also
 * lets the heading run away (max |psi| 13 rad). Lower Gamma (down to 0.1), tighter omega/theta bounds, measurement
 * pre-filters or the rudder indicator in the predictor did not cure it; a
 * C(s) slow enough for the gear (omega k ~ 0.2 rad/s) breaks (7.74) with the
 * thesis' A_m. The default therefore leaves the gear out.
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

/* ---- speed ----------------------------------------------------------------- */

typedef struct {
    dtn_real_t dt;            /* s, > 0 */
    int32_t substeps;         /* predictor/adaptation substeps per dt, [1, 1000] */
    /* Known model part (7.1), Table 7.1 */
    dtn_real_t mass, added_mass; /* m, a11 (kg); m - a11 > 0 */
    dtn_real_t x_u;           /* known linear damping, kg/s, <= 0 */
    /* Propeller (7.51)-(7.52), for the inversion */
    dtn_real_t rho, thrust_deduction, wake_fraction, prop_diameter, alpha1, alpha2;
    dtn_real_t n_min, n_max;  /* shaft set-point limits, rev/s, 0 <= n_min < n_max */
    /* L1 design */
    dtn_real_t a_m;           /* a_m,sp < 0, 1/s */
    dtn_real_t gamma;         /* Gamma_sp > 0 */
    dtn_real_t q;             /* Q of the Lyapunov equation, > 0 */
    dtn_real_t k;             /* k_sp > 0 */
    dtn_real_t omega_0;       /* omega_0,sp > 0, rad/s */
    dtn_real_t omega_n;       /* omega_n,sp > 0, rad/s */
    dtn_real_t theta_min, theta_max; /* projection bounds of thetah, kg/s */
    dtn_real_t sigma_min, sigma_max; /* projection bounds of sigmah, N */
    dtn_real_t theta0, sigma0;       /* initial estimates (inside the bounds) */
    dtn_real_t proj_eps;      /* boundary layer of Proj, (0, 1) */
    dtn_real_t u_abs_max;     /* measured speed clipped to +-u_abs_max, m/s, > 0 */
    bool use_shaft_feedback;  /* eta and the predictor use the thrust of the measured shaft speed */
} dtn_l1_speed_params_t;

typedef struct {
    dtn_real_t a_sp, b_sp, k_g, tau_m_gain; /* tau_m = tau_m_gain u */
    dtn_real_t t_nn, t_nv;    /* propeller coefficients (7.52) */
    dtn_real_t gpb;           /* Gamma P b_sp */
    dtn_real_t h;             /* substep, s */
    dtn_l1_filter_t d;
    dtn_real_t u_hat, theta_hat, sigma_hat;
    dtn_real_t tau_a;         /* last applied adaptive thrust component, N */
    dtn_real_t n_d;           /* last shaft-speed set-point, rev/s */
    bool primed;              /* predictor initialised at the first measurement */
} dtn_l1_speed_state_t;

typedef struct {
    dtn_real_t shaft_speed_setpoint; /* n_p,d, rev/s */
    dtn_real_t thrust_demand;        /* tau_1c,d = tau_a + tau_m, N (before the shaft limits) */
    dtn_real_t thrust_applied;       /* the thrust the clamped n_p,d gives (7.51), N */
    dtn_real_t u_hat, theta_hat, sigma_hat;
    bool shaft_limited;              /* n_p,d clamped, or the demand below the propeller's minimum */
    bool estimate_at_bound;          /* thetah or sigmah at a projection bound */
} dtn_l1_speed_output_t;

/* Defaults: Table 7.1 ship and the Section 7.5.2 propeller; the thesis'
 * design a_m = -0.05 1/s, omega_0 = 0.0167 rad/s, omega_n = 0.05 rad/s,
 * Gamma = 1e8, k = 3 (tools/l1_norm_check.py checks (7.64) for them);
 * q = 1 (the thesis leaves Q "arbitrary"; only Gamma P enters);
 * theta in [-3e5, 3e5] kg/s (the true x_|u|u |u| is -1.0e5 kg/s at 12 m/s),
 * sigma in [-3e6, 3e6] N (the thrust range), both starting at 0;
 * proj_eps = 0.1; n in [0, 2.5] rev/s; substeps = 10; u_abs_max = 20 m/s; dt = 0.1 s. */
void dtn_l1_speed_default_params(dtn_l1_speed_params_t *params);

dtn_status_t dtn_l1_speed_init(dtn_l1_speed_state_t *state, const dtn_l1_speed_params_t *params);

/* Puts the predictor at u, the estimates at theta0/sigma0 and the filter at
 * the steady state that demands tau_1c = thrust (bumpless start at a known
 * operating point, e.g. the thrust that holds the nominal speed). */
void dtn_l1_speed_reset(dtn_l1_speed_state_t *state, const dtn_l1_speed_params_t *params,
                        dtn_real_t u, dtn_real_t thrust);

/* One step with the desired speed u_d, the measured speed u (m/s) and the
 * measured shaft speed n_meas (rev/s; used when use_shaft_feedback).
 * Non-finite input: nothing changes, out->shaft_speed_setpoint repeats the
 * last set-point (the other fields are left as they were), DTN_ERR_INPUT. */
dtn_status_t dtn_l1_speed_step(dtn_l1_speed_state_t *state, const dtn_l1_speed_params_t *params,
                               dtn_real_t u_d, dtn_real_t u, dtn_real_t n_meas,
                               dtn_l1_speed_output_t *out);

/* ---- heading --------------------------------------------------------------- */

typedef struct {
    dtn_real_t dt;            /* s, > 0 */
    int32_t substeps;         /* [1, 1000] */
    dtn_real_t a_m1, a_m2;    /* A_m = [0 1; a_m1 a_m2], Hurwitz: a_m1 < 0, a_m2 < 0 */
    dtn_real_t gamma;         /* Gamma_hd > 0 */
    dtn_real_t q;             /* Q = q I > 0 */
    dtn_real_t k;             /* k_hd > 0 */
    dtn_real_t omega_0;       /* omega_0,hd > 0 */
    dtn_real_t omega_n;       /* omega_n,hd > 0 */
    dtn_real_t theta_min[2], theta_max[2]; /* bounds of thetah */
    dtn_real_t sigma_min, sigma_max;       /* bounds of sigmah, rad/s^2 */
    dtn_real_t omega_min, omega_max;       /* bounds of omegah (input gain k_n/t_n), 1/s^2, 0 <= min < max */
    dtn_real_t theta0[2], sigma0, omega0;  /* initial estimates */
    dtn_real_t proj_eps;      /* (0, 1) */
    dtn_real_t delta_max;     /* rudder limit, rad, (0, pi/2] */
    dtn_real_t delta_rate_max; /* rudder set-point rate limit (the steering gear's), rad/s, > 0 */
    dtn_real_t yaw_rate_max;  /* measured r clipped, rad/s, > 0 */
    bool use_rudder_feedback; /* the predictor and omegah's regressor use the measured rudder angle */
} dtn_l1_heading_params_t;

typedef struct {
    dtn_real_t p[2][2];       /* Lyapunov solution */
    dtn_real_t pb[2];         /* P B */
    dtn_real_t k_g;
    dtn_real_t h;
    dtn_l1_filter_t d;
    dtn_real_t filter_b;      /* -k c^T Gamma: d delta_(k+1) / d e */
    dtn_real_t x_hat[2];
    dtn_real_t theta_hat[2], sigma_hat, omega_hat;
    dtn_real_t delta;         /* last applied rudder set-point */
    dtn_real_t psi_origin;    /* heading of x_1 = 0 */
    bool primed;
} dtn_l1_heading_state_t;

typedef struct {
    dtn_real_t rudder_setpoint;  /* delta_r,d, rad */
    dtn_real_t psi_hat;          /* predictor heading, rad, (-pi, pi] */
    dtn_real_t r_hat;            /* predictor yaw rate, rad/s */
    dtn_real_t theta_hat[2], sigma_hat, omega_hat;
    bool saturated;              /* rudder at +-delta_max, or the filter input clamped (rate or stop) */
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
void dtn_l1_heading_reset(dtn_l1_heading_state_t *state, const dtn_l1_heading_params_t *params,
                          dtn_real_t psi_origin, dtn_real_t psi);

/* One step with the desired heading psi_d, measured heading psi (rad), yaw
 * rate r (rad/s) and rudder angle delta_meas (rad; used when
 * use_rudder_feedback). Without a reset the first step resets with the
 * origin at psi. Non-finite input: nothing changes, out->rudder_setpoint
 * repeats the last set-point, DTN_ERR_INPUT. */
dtn_status_t dtn_l1_heading_step(dtn_l1_heading_state_t *state, const dtn_l1_heading_params_t *params,
                                 dtn_real_t psi_d, dtn_real_t psi, dtn_real_t r,
                                 dtn_real_t delta_meas, dtn_l1_heading_output_t *out);

/* Helpers, exposed for the tests and tools: the scalar projection operator,
 * and the Lyapunov solution of A_m^T P + P A_m = -q I for A_m = [0 1; a1 a2]. */
dtn_real_t dtn_l1_proj(dtn_real_t theta, dtn_real_t y, dtn_real_t lo, dtn_real_t hi, dtn_real_t eps);
void dtn_l1_lyapunov2(dtn_real_t a1, dtn_real_t a2, dtn_real_t q, dtn_real_t p[2][2]);

#ifdef __cplusplus
}
#endif

#endif
