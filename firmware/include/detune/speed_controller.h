/* Detune firmware — feedback-linearising speed controller (control/).
 *
 * On the surge model (7.1) of the bridge's ship model (ship_model.h), the
 * control law (7.41)-(7.42), with the feed-forward of the rate-limited
 * speed set-point (why: with it a ramp in u_d is tracked without a
 * steady-state lag, (7.42) alone would lag by u_d'/k_up):
 *     tau_1c = (m - a11) (u_d' - k_up (u - u_d) - k_ui z) - (x_u + x_|u|u |u|) u,
 *     z' = u - u_d.
 * The integral z is not the thesis' (k_ui = 0 is (7.41)-(7.42)): it takes out
 * what the model leaves out, the added resistance in waves above all (the
 * 6-DOF ship runs 0.8 m/s below its set-point without it). Anti-windup by
 * conditional integration: z holds while the shaft set-point is held at
 * n_min/n_max, below the propeller's minimum thrust or at its rate limit, in
 * the direction the integration would push it further; and its thrust
 * (m - a11) k_ui |z| is bounded by integral_thrust_max.
 * The effective thrust demand is turned into a shaft-speed set-point by
 * inverting the propeller model (7.51)-(7.52) on its increasing branch
 * (dtn_ship_model_shaft_speed_for_thrust); a demand below the propeller's
 * minimum gets the vertex n*; the result is clamped to [n_min, n_max] and rate
 * limited. Ahead operation only: n_min >= 0.
 */
#ifndef DETUNE_SPEED_CONTROLLER_H
#define DETUNE_SPEED_CONTROLLER_H

#include "detune/rate_limiter.h"
#include "detune/ship_model.h"
#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    dtn_real_t dt;         /* s */
    dtn_ship_model_t ship; /* (7.1), (7.51)-(7.53); its shaft lag T_p,n bounds k_up */
    /* Control. */
    dtn_real_t k_up;                /* speed error gain of (7.42), 1/s, 0 < k_up <= 1/T_p,n */
    dtn_real_t k_ui;                /* integral gain, 1/s^2, 0 (off, the thesis') <= k_ui < k_up / T_p,n */
    dtn_real_t integral_thrust_max; /* bound of the integral's thrust (m - a11) k_ui |z|, N, > 0 */
    dtn_real_t u_dot_max;           /* speed set-point rate limit, m/s^2, > 0 */
    dtn_real_t u_d_min, u_d_max;    /* speed set-point limits, m/s */
    dtn_real_t n_min, n_max;        /* shaft set-point limits, rev/s, 0 <= n_min < n_max */
    dtn_real_t n_dot_max;           /* shaft set-point rate limit, rev/s^2, > 0 */
    dtn_real_t u_abs_max;           /* measured speed is clipped to +-u_abs_max, m/s, > 0 */
} dtn_speed_controller_params_t;

typedef struct {
    dtn_real_t integral; /* z, the integral of u - u_d, m */
    dtn_rate_limiter_state_t u_d_limiter;
    dtn_rate_limiter_state_t n_limiter;
} dtn_speed_controller_state_t;

typedef struct {
    dtn_real_t speed_setpoint;       /* rate-limited u_d, m/s */
    dtn_real_t speed_setpoint_rate;  /* its rate u_d', the feed-forward, m/s^2 */
    dtn_real_t thrust_demand;        /* tau_1c, N (effective thrust, before the shaft limits) */
    dtn_real_t integral_thrust;      /* its integral part -(m - a11) k_ui z, N */
    dtn_real_t shaft_speed_setpoint; /* n_d, rev/s */
    bool shaft_limited;              /* n_d clamped to a limit or demand below the minimum thrust */
} dtn_speed_controller_output_t;

/* Defaults: the Table 7.1 ship (dtn_ship_model_default);
 * k_up = 0.02 1/s: with the shaft lag the loop is s^2 T_p,n + s + k_up = 0,
 *   omega = sqrt(k_up/T_p,n) = 0.032 rad/s, zeta = 1/(2 sqrt(k_up T_p,n)) = 0.79;
 * k_ui = 0 (the thesis' law; the bridge's scenarios set it: bridge.speed.k_ui);
 * integral_thrust_max = 3 MN (the thrust range of the Section 7.5.2 propeller at
 *   cruise speed, the MPC's tau_max; the 6-DOF ship's added resistance in waves is 1.1-1.4 MN);
 * u_dot_max = 0.02 m/s^2 (2.5x the 0.008 m/s^2 of the Chapter 6 ramp);
 * u_d in [0, 12] m/s; n in [0, 2.5] rev/s; n_dot_max = 0.05 rev/s^2;
 * u_abs_max = 20 m/s; dt = 0.1 s. */
void dtn_speed_controller_default_params(dtn_speed_controller_params_t *params);

/* Checks params (DTN_ERR_TIME_SCALE if k_up T_p,n > 1, i.e. the loop damping
 * with the shaft lag would fall below 0.5, or if k_ui T_p,n >= k_up, where the loop
 * with the shaft lag and the integral, T s^3 + s^2 + k_up s + k_ui, is unstable) and resets the state (the first
 * step then passes u_d and n_d through its rate limiters unchanged). */
dtn_status_t dtn_speed_controller_init(dtn_speed_controller_state_t *state,
                                       const dtn_speed_controller_params_t *params);

/* Puts the rate limiters at u_d and n_d and the integral at 0 (bumpless start
 * from a known condition). */
void dtn_speed_controller_reset(dtn_speed_controller_state_t *state, dtn_real_t u_d, dtn_real_t n_d);

/* One step with the desired speed u_d and the measured speed u (m/s).
 * Non-finite u_d or u: nothing changes, *out repeats the last set-points with
 * zero rate, returns DTN_ERR_INPUT. */
dtn_status_t dtn_speed_controller_step(dtn_speed_controller_state_t *state, const dtn_speed_controller_params_t *params,
                                       dtn_real_t u_d, dtn_real_t u, dtn_speed_controller_output_t *out);

/* The integral's bound z_max, m: |(m - a11) k_ui z| <= integral_thrust_max, so
 * z_max = integral_thrust_max / ((m - a11) k_ui); 0 when k_ui = 0 (z stays 0). */
dtn_real_t dtn_speed_controller_integral_bound(const dtn_speed_controller_params_t *params);

/* The integral's part of the thrust demand, -(m - a11) k_ui z, N, for the state's z:
 * the term of (7.41) the step adds, and the bridge's starting demand's (bridge_start.c);
 * 0 for a NULL argument. */
dtn_real_t dtn_speed_controller_integral_thrust(const dtn_speed_controller_params_t *params,
                                                const dtn_speed_controller_state_t *state);

/* Steady-state shaft speed at speed u (clipped to +-u_abs_max): the ship
 * model's calm-water shaft speed (dtn_ship_model_steady_shaft_speed) clamped to
 * [n_min, n_max]. */
dtn_real_t dtn_speed_controller_steady_shaft_speed(const dtn_speed_controller_params_t *params, dtn_real_t u);

#ifdef __cplusplus
}
#endif

#endif
