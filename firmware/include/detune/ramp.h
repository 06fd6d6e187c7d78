/* Detune firmware — Chapter 6 ramp detuning (control/).
 *
 * On activation at t1 the desired encounter frequency starts at
 * omega_e,0 = (7.16) at the current speed and heading set-points and then
 * follows (6.10)-(6.11):
 *     omega_e,d(t) = omega_e,0 + eps (t - t1)   for t1 <= t < t1 + duration,
 *     omega_e,d(t) = omega_e,1 = omega_e,0 + eps duration  afterwards.
 * The speed set-point is (7.16) solved for u at the heading set-point, which
 * for head seas is (6.12), u_d = (omega_e,d - omega_0) / k_w, clamped to
 * [u_min, u_max]. The ramp never turns the ship. Time is counted in steps
 * of dt since activation, so the law is exactly repeatable.
 */
#ifndef DETUNE_RAMP_DETUNING_H
#define DETUNE_RAMP_DETUNING_H

#include "detune/encounter.h"
#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    dtn_real_t dt;           /* s */
    dtn_real_t eps;          /* ramp rate of omega_e, rad/s^2 (negative: slow down, the safe way, Section 6.2.2) */
    dtn_real_t duration;     /* t2 - t1, s, >= 0 */
    dtn_real_t u_min, u_max; /* speed set-point limits, m/s */
    dtn_real_t min_abs_cos;  /* below this |cos(beta_w - psi)| speed has no authority, (0, 1] */
} dtn_ramp_params_t;

typedef struct {
    bool started;           /* activation latched */
    int64_t steps;          /* steps since activation (saturates at the end of the ramp) */
    int64_t steps_duration; /* duration / dt, rounded */
    dtn_real_t omega_e0;    /* omega_e,0, rad/s */
    dtn_real_t omega_e_d;   /* last desired encounter frequency, rad/s */
    dtn_real_t u_d;         /* last speed set-point, m/s */
} dtn_ramp_state_t;

typedef struct {
    dtn_real_t omega_e_desired; /* rad/s */
    dtn_real_t speed_setpoint;  /* u_d, m/s */
    bool limited;               /* u_d clamped to [u_min, u_max] */
    bool active;
} dtn_ramp_output_t;

/* Defaults: Scenario 1 of Table 6.2: eps = -1.7889e-4 rad/s^2 for 288 s
 * (7.44 -> 5.14 m/s in head seas with omega_0 = 0.4684 rad/s, i.e. a
 * deceleration of eps/k_w = 0.008 m/s^2); u in [2, 12] m/s (2 m/s keeps
 * steerage way); min_abs_cos = 0.2 (within 78 deg of head or following seas);
 * dt = 0.1 s. */
void dtn_ramp_default_params(dtn_ramp_params_t *params);

dtn_status_t dtn_ramp_init(dtn_ramp_state_t *state, const dtn_ramp_params_t *params);

/* One step. While `active` is false the output is u_d = u_ref and the
 * encounter frequency at (u_ref, psi_ref), and the ramp is disarmed. On the
 * first active step omega_e,0 is taken from (u_ref, psi_ref) (t = t1); from
 * then on u_ref is ignored. Returns DTN_ERR_GEOMETRY when the heading gives
 * speed no authority (u_d held), DTN_ERR_INPUT on non-finite input (output
 * held), DTN_OK otherwise. */
dtn_status_t dtn_ramp_step(dtn_ramp_state_t *state, const dtn_ramp_params_t *params, const dtn_sea_t *sea, bool active,
                           dtn_real_t u_ref, dtn_real_t psi_ref, dtn_ramp_output_t *out);

#ifdef __cplusplus
}
#endif

#endif
