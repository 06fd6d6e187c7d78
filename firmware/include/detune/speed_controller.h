/* Detune firmware — feedback-linearising speed controller (control/).
 *
 * Surge model (7.1):  (m - a11) u' - (x_u + x_|u|u |u|) u = tau_1e + tau_1c,
 * with the ITTC resistance line (thesis Section 7.1)
 *     x_|u|u = -1/2 rho S (1 + k_f) 0.075 / (log10 Rn - 2)^2,  Rn = |u| Lpp / nu.
 * Control law (7.41)-(7.42), with the feed-forward of the rate-limited
 * speed set-point (why: with it a ramp in u_d is tracked without a
 * steady-state lag, (7.42) alone would lag by u_d'/k_up):
 *     tau_1c = (m - a11) (u_d' - k_up (u - u_d)) - (x_u + x_|u|u |u|) u.
 * The effective thrust demand is turned into a shaft-speed set-point by
 * inverting the propeller model (7.51)-(7.52):
 *     tau = (1 - t_p) (T_nn |n| n + T_nv |n| v_a),  v_a = (1 - w_f) u,
 *     T_nn = rho D^4 alpha1 > 0,  T_nv = rho D^3 alpha2 < 0,
 * on its increasing branch n >= n* = -T_nv v_a / (2 T_nn) (for n >= 0 the
 * thrust is a parabola in n with its minimum at n*). A demand below that
 * minimum gets n*; the result is clamped to [n_min, n_max] and rate limited.
 * Ahead operation only: n_min >= 0.
 */
#ifndef DETUNE_SPEED_CONTROLLER_H
#define DETUNE_SPEED_CONTROLLER_H

#include "detune/rate_limiter.h"
#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    dtn_real_t dt; /* s */
    /* Surge model (7.1), Table 7.1. */
    dtn_real_t mass;           /* m, kg, > 0 */
    dtn_real_t added_mass;     /* a11(0), kg (negative by the thesis' sign convention); m - a11 > 0 */
    dtn_real_t x_u;            /* linear surge damping, kg/s, <= 0 */
    dtn_real_t rho;            /* water density, kg/m^3, > 0 */
    dtn_real_t wetted_surface; /* S, m^2, >= 0 */
    dtn_real_t form_factor;    /* k_f, > -1 */
    dtn_real_t lpp;            /* m, > 0 */
    dtn_real_t nu;             /* kinematic viscosity, m^2/s, > 0 */
    dtn_real_t reynolds_min;   /* floor of Rn in the ITTC line, >= 1e3 */
    /* Propeller (7.51)-(7.52), thesis Section 7.5.2. */
    dtn_real_t thrust_deduction; /* t_p in [0, 1) */
    dtn_real_t wake_fraction;    /* w_f in [0, 1) */
    dtn_real_t prop_diameter;    /* D_p, m, > 0 */
    dtn_real_t alpha1;           /* > 0 */
    dtn_real_t alpha2;           /* <= 0 */
    dtn_real_t shaft_time_constant; /* T_p,n of (7.53), s, > 0: used only to check k_up */
    /* Control. */
    dtn_real_t k_up;       /* speed error gain of (7.42), 1/s, 0 < k_up <= 1/T_p,n */
    dtn_real_t u_dot_max;  /* speed set-point rate limit, m/s^2, > 0 */
    dtn_real_t u_d_min, u_d_max; /* speed set-point limits, m/s */
    dtn_real_t n_min, n_max;     /* shaft set-point limits, rev/s, 0 <= n_min < n_max */
    dtn_real_t n_dot_max;  /* shaft set-point rate limit, rev/s^2, > 0 */
    dtn_real_t u_abs_max;  /* measured speed is clipped to +-u_abs_max, m/s, > 0 */
} dtn_speed_controller_params_t;

typedef struct {
    dtn_real_t mass_total; /* m - a11 */
    dtn_real_t t_nn;       /* rho D^4 alpha1 */
    dtn_real_t t_nv;       /* rho D^3 alpha2 */
    dtn_rate_limiter_state_t u_d_limiter;
    dtn_rate_limiter_state_t n_limiter;
} dtn_speed_controller_state_t;

typedef struct {
    dtn_real_t speed_setpoint;       /* rate-limited u_d, m/s */
    dtn_real_t speed_setpoint_rate;  /* its rate u_d', the feed-forward, m/s^2 */
    dtn_real_t thrust_demand;        /* tau_1c, N (effective thrust, before the shaft limits) */
    dtn_real_t shaft_speed_setpoint; /* n_d, rev/s */
    bool shaft_limited;              /* n_d clamped to a limit or demand below the minimum thrust */
} dtn_speed_controller_output_t;

/* Defaults: Table 7.1 ship (m = 7.6654e7 kg, a11 = -7.746e6 kg, x_u = 0,
 * S = 11800 m^2, k_f = 0.1, Lpp = 281 m, nu = 1.519e-6 m^2/s, rho = 1025),
 * Section 7.5.2 propeller (t_p = 0.1, w_f = 0.1, D_p = 8 m, alpha1 = 0.4243,
 * alpha2 = -0.9435, T_p,n = 20 s), Rn floor 1e6 (u = 5e-3 m/s: below it the
 * ITTC line is meaningless and the drag negligible anyway, the floor only
 * keeps log10 Rn - 2 away from 0);
 * k_up = 0.02 1/s: with the shaft lag the loop is s^2 T_p,n + s + k_up = 0,
 *   omega = sqrt(k_up/T_p,n) = 0.032 rad/s, zeta = 1/(2 sqrt(k_up T_p,n)) = 0.79;
 * u_dot_max = 0.02 m/s^2 (2.5x the 0.008 m/s^2 of the Chapter 6 ramp);
 * u_d in [0, 12] m/s; n in [0, 2.5] rev/s; n_dot_max = 0.05 rev/s^2;
 * u_abs_max = 20 m/s; dt = 0.1 s. */
void dtn_speed_controller_default_params(dtn_speed_controller_params_t *params);

/* Checks params (DTN_ERR_TIME_SCALE if k_up T_p,n > 1, i.e. the loop damping
 * with the shaft lag would fall below 0.5) and resets the state (the first
 * step then passes u_d and n_d through its rate limiters unchanged). */
dtn_status_t dtn_speed_controller_init(dtn_speed_controller_state_t *state,
                                       const dtn_speed_controller_params_t *params);

/* Puts the rate limiters at u_d and n_d (bumpless start from a known condition). */
void dtn_speed_controller_reset(dtn_speed_controller_state_t *state, dtn_real_t u_d, dtn_real_t n_d);

/* One step with the desired speed u_d and the measured speed u (m/s).
 * Non-finite u_d or u: nothing changes, *out repeats the last set-points with
 * zero rate, returns DTN_ERR_INPUT. */
dtn_status_t dtn_speed_controller_step(dtn_speed_controller_state_t *state,
                                       const dtn_speed_controller_params_t *params,
                                       dtn_real_t u_d, dtn_real_t u,
                                       dtn_speed_controller_output_t *out);

/* ITTC quadratic surge damping x_|u|u at speed u, kg/m (< 0). */
dtn_real_t dtn_surge_quadratic_damping(const dtn_speed_controller_params_t *params, dtn_real_t u);

/* Effective thrust (7.51) at shaft speed n (rev/s) and ship speed u (m/s), N. */
dtn_real_t dtn_propeller_effective_thrust(const dtn_speed_controller_state_t *state,
                                          const dtn_speed_controller_params_t *params,
                                          dtn_real_t n, dtn_real_t u);

/* Inverse of (7.51) on the increasing branch: the n >= n* that gives tau at
 * speed u (not clamped to the shaft limits). Returns true if tau was below
 * the minimum achievable thrust (then *n = n*). */
bool dtn_propeller_shaft_speed_for_thrust(const dtn_speed_controller_state_t *state,
                                          const dtn_speed_controller_params_t *params,
                                          dtn_real_t tau, dtn_real_t u, dtn_real_t *n);

/* Steady-state thrust at speed u, (7.41) with u' = 0: the drag
 * -(x_u + x_|u|u |u|) u. */
dtn_real_t dtn_speed_controller_steady_thrust(const dtn_speed_controller_params_t *params, dtn_real_t u);

/* Steady-state shaft speed at speed u (|u| <= u_abs_max): the thrust of
 * dtn_speed_controller_steady_thrust through (7.51) inverted, clamped to
 * [n_min, n_max]. */
dtn_real_t dtn_speed_controller_steady_shaft_speed(const dtn_speed_controller_state_t *state,
                                                   const dtn_speed_controller_params_t *params,
                                                   dtn_real_t u);

#ifdef __cplusplus
}
#endif

#endif
