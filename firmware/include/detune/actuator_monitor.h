/* Detune firmware — actuator monitor: does the steering gear and the shaft do
 * what the bridge commanded? A first-order model of each actuator (the rudder
 * (7.54) with its rate and angle limits, the shaft (7.53)) runs on the bridge's
 * own commands; a residual against the rudder indicator or the tachometer that
 * stays above its tolerance for longer than its time is a fault (a stuck
 * rudder, a limited or failed shaft). */
#ifndef DETUNE_ACTUATOR_MONITOR_H
#define DETUNE_ACTUATOR_MONITOR_H

#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    dtn_real_t dt;                   /* s, > 0 */
    dtn_real_t rudder_time_constant; /* t_delta of (7.54), s, > 0 */
    dtn_real_t rudder_rate_max;      /* rad/s, > 0 */
    dtn_real_t rudder_angle_max;     /* rad, > 0 */
    dtn_real_t rudder_tolerance;     /* rad, > 0 */
    dtn_real_t rudder_time;          /* s, > 0 */
    dtn_real_t shaft_time_constant;  /* T_p,n of (7.53), s, > 0 */
    dtn_real_t shaft_tolerance;      /* rev/s, > 0 */
    dtn_real_t shaft_time;           /* s, > 0 */
} dtn_actuator_monitor_params_t;

typedef struct {
    bool primed;
    dtn_real_t rudder_model, shaft_model;                 /* expected rudder angle (rad), shaft speed (rev/s) */
    dtn_real_t rudder_mismatch_time, shaft_mismatch_time; /* s the residual has been too large */
    bool rudder_fault, shaft_fault;
} dtn_actuator_monitor_state_t;

/* Defaults: the thesis' actuators (t_delta 5 s, 2.3 deg/s, 35 deg; T_p,n 20 s); a fault
 * when the rudder is more than 3 deg from where it should be for 10 s (30 indicator
 * resolutions; 10 s is two rudder time constants, so a sluggish gear is not yet a fault),
 * or the shaft more than 0.15 rev/s off for 30 s (30 tachometer noise sigmas; 1.5 shaft
 * time constants). */
void dtn_actuator_monitor_default_params(dtn_actuator_monitor_params_t *params);

dtn_status_t dtn_actuator_monitor_init(dtn_actuator_monitor_state_t *state,
                                       const dtn_actuator_monitor_params_t *params);

/* One step: the commands the actuators executed over the last cycle, and the
 * indicator readings with their validity (an invalid reading holds the timer). */
dtn_status_t dtn_actuator_monitor_step(dtn_actuator_monitor_state_t *state, const dtn_actuator_monitor_params_t *params,
                                       dtn_real_t rudder_command, dtn_real_t shaft_command, dtn_real_t rudder_measured,
                                       bool rudder_valid, dtn_real_t shaft_measured, bool shaft_valid);

#ifdef __cplusplus
}
#endif

#endif
