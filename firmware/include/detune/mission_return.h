/* Detune firmware — the slow return to the mission after detuning (bridge/).
 *
 * The thesis turns detuning on and never off (Chapters 6-7). A ship cannot
 * sail at the detuned speed and heading for ever, so once the roll amplitude
 * has stayed below `roll_quiet` for `quiet_time`, this module moves the speed
 * and heading set-points back towards the mission, at `speed_rate` and
 * `heading_rate` -- but only as far as the encounter frequency (7.16) of the
 * next set-points stays on the side of the resonance the detuning left and
 * at least `ratio_margin` x omega_phi away from 2 omega_phi:
 *     below:  omega_e(u_d, psi_d) <= (2 - ratio_margin) omega_phi,
 *     above:  omega_e(u_d, psi_d) >= (2 + ratio_margin) omega_phi.
 * So it never walks back into the band it left (the mission itself may lie
 * inside it, which is why the ship had to detune). Speed and heading move
 * together when both can. At the margin the heading has priority (the route
 * is the mission's first concern): it keeps turning home while the speed
 * moves, at its rate, to the one that puts omega_e on the margin for the new
 * heading; when even that is too fast, the speed alone moves if it can.
 * Should the roll come back above `roll_abort` while returning, the return
 * stops where it is (latched) and the set-points are held.
 */
#ifndef DETUNE_MISSION_RETURN_H
#define DETUNE_MISSION_RETURN_H

#include "detune/encounter.h"
#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    dtn_real_t dt; /* bridge step, s */
    bool enabled;
    dtn_real_t roll_quiet;   /* rad, > 0: the amplitude counts as quiet below it */
    dtn_real_t quiet_time;   /* s, >= 0: how long it must stay quiet before the return */
    dtn_real_t roll_abort;   /* rad, >= roll_quiet: the return stops above it */
    dtn_real_t speed_rate;   /* m/s^2, > 0 */
    dtn_real_t heading_rate; /* rad/s, > 0 */
    dtn_real_t ratio_margin; /* [0, 1): distance kept from omega_e / omega_phi = 2 */
    dtn_real_t omega_phi;    /* rad/s, > 0 */
} dtn_mission_return_params_t;

typedef enum {
    DTN_RETURN_WAITING = 0,   /* detuning in force; counting quiet time */
    DTN_RETURN_RETURNING = 1, /* moving the set-points back */
    DTN_RETURN_STOPPED = 2    /* the roll came back: set-points held */
} dtn_mission_return_phase_t;

typedef struct {
    dtn_mission_return_phase_t phase;
    int32_t quiet_cycles;      /* cycles the amplitude has been below roll_quiet */
    int32_t quiet_needed;      /* cycles of quiet_time (counted, not summed: no rounding) */
    dtn_real_t speed, heading; /* set-points in force while returning, m/s and rad */
    int32_t side;              /* -1: detuned below the resonance, +1 above */
} dtn_mission_return_state_t;

typedef struct {
    bool in_control;             /* the set-points below replace the detuning law's */
    dtn_real_t speed_setpoint;   /* m/s */
    dtn_real_t heading_setpoint; /* rad */
    bool margin_limited;         /* the margin held the return this step */
    bool home;                   /* both set-points at the mission */
} dtn_mission_return_output_t;

/* Defaults: disabled; quiet below 1 deg for 300 s, abort above 2 deg; 0.005 m/s^2
 * (a quarter of the default set-point rate limit) and 0.1 deg/s; margin 0.25
 * (omega_e / omega_phi kept at or below 1.75: below the lower edges of the
 * Table 6.1 and 7.1 ships' bands, 1.78 and 1.785); omega_phi 0.328 rad/s, dt 0.1 s. */
void dtn_mission_return_default_params(dtn_mission_return_params_t *params);

dtn_status_t dtn_mission_return_init(dtn_mission_return_state_t *state, const dtn_mission_return_params_t *params);

/* One step while the detuning law is active, with the detected roll amplitude
 * (rad), the set-points the law would hand on (u_law, psi_law), the mission
 * (u_mission, psi_mission) and the sea (7.16). While waiting the output
 * repeats the law's set-points (in_control false); from the start of the
 * return on it gives its own. Non-finite input: no change, DTN_ERR_INPUT. */
dtn_status_t dtn_mission_return_step(dtn_mission_return_state_t *state, const dtn_mission_return_params_t *params,
                                     const dtn_sea_t *sea, dtn_real_t amplitude, dtn_real_t u_law, dtn_real_t psi_law,
                                     dtn_real_t u_mission, dtn_real_t psi_mission, dtn_mission_return_output_t *out);

#ifdef __cplusplus
}
#endif

#endif
