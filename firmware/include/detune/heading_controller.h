/* Detune firmware — PD heading autopilot with a third-order reference model (control/).
 *
 * Reference model (Fossen): a first-order low-pass cascaded with a
 * mass-spring-damper, psi_r / psi_d = w^3 / ((s + w)(s^2 + 2 zeta w s + w^2)),
 * w = omega_ref, zeta = zeta_ref. It is discretised exactly (zero-order hold
 * of psi_d, matrix exponential computed at init), and works on the wrapped
 * heading error so a set-point across +-pi turns the short way.
 *
 * Control law (7.43), on the reference-model output:
 *     delta = -k_p wrap(psi - psi_r) - k_d (r - psi_r'),  |delta| <= delta_max.
 * With the Nomoto model (7.6) t_n r' + r = k_n delta the closed loop is (7.44)
 *     t_n psi'' + (1 + k_n k_d) psi' + k_n k_p psi = k_n k_p psi_r + k_n k_d psi_r'
 * which is stable iff t_n, 1 + k_n k_d and k_n k_p are nonzero with one sign.
 * For the course-unstable Table 7.1 ship (t_n = -160.15 s, k_n = -0.1986 1/s)
 * that means k_p > 0 and k_d > 1/|k_n| = 5.04 s.
 */
#ifndef DETUNE_HEADING_CONTROLLER_H
#define DETUNE_HEADING_CONTROLLER_H

#include "detune/ship_model.h"
#include "detune/types.h"
#include "detune/filters.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    dtn_real_t dt;              /* s */
    dtn_real_t k_p;             /* rad/rad */
    dtn_real_t k_d;             /* rad/(rad/s) = s */
    dtn_real_t omega_ref;       /* reference-model natural frequency, rad/s, (0, pi/dt) */
    dtn_real_t zeta_ref;        /* reference-model damping, (0, 10] */
    dtn_real_t delta_max;       /* rudder limit, rad, (0, pi/2] */
    dtn_ship_model_t ship;      /* its Nomoto model (7.6) t_n, k_n: the gains are placed on it */
    dtn_real_t yaw_rate_max;    /* measured yaw rate is clipped to +-yaw_rate_max, rad/s, > 0 */
    dtn_real_t yaw_rate_cutoff; /* first-order low-pass on the measured yaw rate, rad/s,
                                   (0, pi/dt); it keeps MRU rate noise (x k_d = 63 s) off the rudder */
} dtn_heading_controller_params_t;

typedef struct {
    dtn_real_t phi[3][3]; /* exact discretisation of the reference model */
    dtn_real_t gam[3];
    dtn_real_t x[3];                 /* [low-pass state, psi_r, psi_r'] */
    dtn_filter1_state_t yaw_rate_lp; /* low-pass of the measured yaw rate */
    dtn_real_t rudder;               /* last rudder set-point, rad */
    bool saturated;                  /* last rudder set-point was at its limit */
    bool primed;                     /* false until the first step (or a reset) */
} dtn_heading_controller_state_t;

typedef struct {
    dtn_real_t rudder_setpoint; /* rad */
    dtn_real_t psi_r;           /* rad, (-pi, pi] */
    dtn_real_t psi_r_dot;       /* rad/s */
    dtn_real_t psi_r_ddot;      /* rad/s^2 */
    bool saturated;             /* rudder held at +-delta_max */
} dtn_heading_controller_output_t;

/* Gains from pole placement of (7.44): divide by t_n and match
 * s^2 + 2 zeta w s + w^2, giving
 *     k_p = t_n w^2 / k_n,   k_d = (2 zeta w t_n - 1) / k_n.
 * For Table 7.1 (t_n = -160.15, k_n = -0.1986) this is
 *     k_p = |t_n| w^2 / |k_n|,   k_d = (2 zeta w |t_n| + 1) / |k_n|  (both > 0);
 * for a course-stable ship whose positive rudder turns to port (t_n > 0 > k_n,
 * the 6-DOF plant) k_p < 0, and k_d < 0 once 2 zeta w t_n > 1.
 * Returns DTN_ERR_RANGE if w or zeta is not > 0 or the result is not finite
 * or k_p = 0. */
dtn_status_t dtn_heading_controller_place_poles(dtn_heading_controller_params_t *params, dtn_real_t omega_n,
                                                dtn_real_t zeta);

/* Defaults: Table 7.1 Nomoto model, closed loop omega_n = 0.04 rad/s and
 * zeta = 0.9 (k_p = 1.290, k_d = 63.1 s): 0.04 rad/s keeps the loop a factor
 * 5 below the 5 s rudder servo (0.2 rad/s) and gives a 10 deg step
 * 12.9 deg of rudder, well inside +-35 deg; zeta = 0.9 because the servo lag
 * the design ignores lowers the damping a little;
 * reference model omega_ref = 0.03 rad/s < omega_n (the autopilot can follow
 * it), zeta_ref = 1 (no overshoot); delta_max = 35 deg = 0.6109 rad;
 * yaw_rate_max = 1 rad/s; yaw_rate_cutoff = 0.5 rad/s: white yaw-rate noise of
 * 0.01 deg/s (1 sigma) times k_d = 63 s is 0.63 deg of rudder noise; the
 * low-pass divides a white sequence's sigma by about sqrt(omega_c dt / 2) = 0.16
 * (omega_c dt << 1), leaving 0.1 deg, while its lag at the 0.04 rad/s loop
 * bandwidth is atan(0.04/0.5) = 4.6 deg; dt = 0.1 s. */
void dtn_heading_controller_default_params(dtn_heading_controller_params_t *params);

/* Rejects (DTN_ERR_RANGE) gains that make (7.44) unstable for the params'
 * Nomoto model, and (DTN_ERR_TIME_SCALE) a reference model faster than the
 * closed loop (omega_ref > sqrt(k_n k_p / t_n)). */
dtn_status_t dtn_heading_controller_init(dtn_heading_controller_state_t *state,
                                         const dtn_heading_controller_params_t *params);

/* Puts the reference model at rest at heading psi_r. Without a reset the
 * first step starts it at rest at the measured heading (no initial jump). */
void dtn_heading_controller_reset(dtn_heading_controller_state_t *state, dtn_real_t psi_r);

/* One step with the desired heading psi_d, measured heading psi (rad) and
 * yaw rate r (rad/s). Non-finite input: state unchanged, *out repeats the
 * last rudder set-point and the current reference, returns DTN_ERR_INPUT. */
dtn_status_t dtn_heading_controller_step(dtn_heading_controller_state_t *state,
                                         const dtn_heading_controller_params_t *params, dtn_real_t psi_d,
                                         dtn_real_t psi, dtn_real_t r, dtn_heading_controller_output_t *out);

#ifdef __cplusplus
}
#endif

#endif
