/* Detune firmware — L1 adaptive speed controller (control/), thesis Section 7.5.2
 * (the shared filter, projection and discretisation: l1_adaptive.h).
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
 */
#ifndef DETUNE_L1_SPEED_H
#define DETUNE_L1_SPEED_H

#include "detune/l1_adaptive.h"
#include "detune/ship_model.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    dtn_real_t dt;    /* s, > 0 */
    int32_t substeps; /* predictor/adaptation substeps per dt, [1, 1000] */
    /* Known model part: surge mass and linear damping x_u of (7.1), and the
     * propeller (7.51)-(7.52) for the inversion (the ship's quadratic damping
     * is what the law adapts to, theta) */
    dtn_ship_model_t ship;
    dtn_real_t n_min, n_max; /* shaft set-point limits, rev/s, 0 <= n_min < n_max */
    /* L1 design */
    dtn_real_t a_m;                  /* a_m,sp < 0, 1/s */
    dtn_real_t gamma;                /* Gamma_sp > 0 */
    dtn_real_t q;                    /* Q of the Lyapunov equation, > 0 */
    dtn_real_t k;                    /* k_sp > 0 */
    dtn_real_t omega_0;              /* omega_0,sp > 0, rad/s */
    dtn_real_t omega_n;              /* omega_n,sp > 0, rad/s */
    dtn_real_t theta_min, theta_max; /* projection bounds of thetah, kg/s */
    dtn_real_t sigma_min, sigma_max; /* projection bounds of sigmah, N */
    dtn_real_t theta0, sigma0;       /* initial estimates (inside the bounds) */
    dtn_real_t proj_eps;             /* boundary layer of Proj, (0, 1) */
    dtn_real_t u_abs_max;            /* measured speed clipped to +-u_abs_max, m/s, > 0 */
    bool use_shaft_feedback;         /* eta and the predictor use the thrust of the measured shaft speed */
} dtn_l1_speed_params_t;

typedef struct {
    dtn_real_t a_sp, b_sp, k_g, tau_m_gain; /* tau_m = tau_m_gain u */
    dtn_real_t gpb;                         /* Gamma P b_sp */
    dtn_real_t h;                           /* substep, s */
    dtn_l1_filter_t d;
    dtn_real_t u_hat, theta_hat, sigma_hat;
    dtn_real_t tau_a; /* last applied adaptive thrust component, N */
    dtn_real_t n_d;   /* last shaft-speed set-point, rev/s */
    bool primed;      /* predictor initialised at the first measurement */
} dtn_l1_speed_state_t;

typedef struct {
    dtn_real_t shaft_speed_setpoint; /* n_p,d, rev/s */
    dtn_real_t thrust_demand;        /* tau_1c,d = tau_a + tau_m, N (before the shaft limits) */
    dtn_real_t thrust_applied;       /* the thrust the clamped n_p,d gives (7.51), N */
    dtn_real_t u_hat, theta_hat, sigma_hat;
    bool shaft_limited;     /* n_p,d clamped, or the demand below the propeller's minimum */
    bool estimate_at_bound; /* thetah or sigmah at a projection bound */
} dtn_l1_speed_output_t;

/* Defaults: the Table 7.1 ship and Section 7.5.2 propeller (dtn_ship_model_default); the thesis'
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
void dtn_l1_speed_reset(dtn_l1_speed_state_t *state, const dtn_l1_speed_params_t *params, dtn_real_t u,
                        dtn_real_t thrust);

/* One step with the desired speed u_d, the measured speed u (m/s) and the
 * measured shaft speed n_meas (rev/s; used when use_shaft_feedback).
 * Non-finite input: nothing changes, out->shaft_speed_setpoint repeats the
 * last set-point (the other fields are left as they were), DTN_ERR_INPUT. */
dtn_status_t dtn_l1_speed_step(dtn_l1_speed_state_t *state, const dtn_l1_speed_params_t *params, dtn_real_t u_d,
                               dtn_real_t u, dtn_real_t n_meas, dtn_l1_speed_output_t *out);

#ifdef __cplusplus
}
#endif

#endif
