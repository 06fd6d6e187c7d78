/* Detune firmware — detuning supervisor (bridge/).
 *
 * MONITOR -> ACTIVE, latched (the thesis turns the detuning law on once and
 * never off again, Chapters 6-7), when
 *   - kind DTN_ACTIVATION_ROLL: the detected roll amplitude exceeds
 *     activate_roll (Sections 7.3.5 and 7.5.5 use 3 deg);
 *   - kind DTN_ACTIVATION_TIME: the bridge time reaches activate_time
 *     (Chapter 6 scenarios: t1 = 300, 93, 55 s).
 * It never activates when the detuning law is NONE. Independently of the
 * kind and of the detuning law, the parametric-roll alarm is raised while the
 * amplitude exceeds activate_roll.
 */
#ifndef DETUNE_SUPERVISOR_H
#define DETUNE_SUPERVISOR_H

#include "detune/types.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    DTN_ACTIVATION_ROLL = 0, /* on roll amplitude */
    DTN_ACTIVATION_TIME = 1  /* at a given time */
} dtn_activation_kind_t;

typedef struct {
    dtn_activation_kind_t kind;
    dtn_real_t activate_roll; /* rad, > 0: activation level (kind ROLL) and alarm level */
    dtn_real_t activate_time; /* s since the bridge started, >= 0 (kind TIME) */
} dtn_supervisor_params_t;

typedef struct {
    bool active;
    dtn_real_t activation_time; /* s; negative while not active */
} dtn_supervisor_state_t;

typedef struct {
    bool active;
    bool just_activated;        /* true only in the step of the transition */
    bool parametric_roll_alarm; /* amplitude > activate_roll */
    dtn_real_t activation_time; /* s; negative while not active */
} dtn_supervisor_output_t;

/* Defaults: kind ROLL, activate_roll = 3 deg = 0.05236 rad, activate_time = 300 s. */
void dtn_supervisor_default_params(dtn_supervisor_params_t *params);

dtn_status_t dtn_supervisor_init(dtn_supervisor_state_t *state, const dtn_supervisor_params_t *params);

/* One step at time t (s since the bridge started) with the roll amplitude
 * (rad). `detuning_enabled` false (detuning NONE) forbids activation.
 * Non-finite t or amplitude: no transition and no change of the alarm
 * decision for that input (a NaN amplitude raises no alarm), DTN_ERR_INPUT. */
dtn_status_t dtn_supervisor_step(dtn_supervisor_state_t *state, const dtn_supervisor_params_t *params,
                                 bool detuning_enabled, dtn_real_t t, dtn_real_t amplitude,
                                 dtn_supervisor_output_t *out);

#ifdef __cplusplus
}
#endif

#endif
