/* Detune firmware — bridge stage 3: supervise. MONITOR -> ACTIVE on the roll
 * (or the time), the mission speed in force, and after the detuning law the
 * return to the mission once the roll has stayed quiet. */
#include "bridge_cycle.h"

#include "detune/encounter.h"

/* The mission speed at bridge time t (the nominal speed with its planned change). */
dtn_real_t dtn_bridge_mission_speed(const dtn_bridge_params_t *params, dtn_real_t t)
{
    dtn_real_t f = DTN_R(0.0);
    if (t >= params->mission_change_start) {
        f = params->mission_change_duration > DTN_R(0.0)
                ? (t - params->mission_change_start) / params->mission_change_duration
                : DTN_R(1.0);
    }
    return params->nominal_speed + params->mission_speed_change * dtn_saturate(f, DTN_R(0.0), DTN_R(1.0));
}

void dtn_bridge_supervise(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle)
{
    /* Without a healthy MRU the roll is unknown: no activation on it. */
    const bool may_activate = params->detuning != DTN_DETUNING_NONE && cycle->mru_ok;
    (void)dtn_supervisor_step(&state->supervisor, &params->supervisor, may_activate, cycle->t, cycle->amplitude,
                              &cycle->sup);
    if (cycle->sup.parametric_roll_alarm) {
        cycle->alarms |= DTN_ALARM_PARAMETRIC_ROLL;
    }
    cycle->u_mission = dtn_bridge_mission_speed(params, cycle->t);
}

/* Once the roll has stayed quiet, the set-points go back towards the mission
 * as far as they stay clear of the band the law left (only with a healthy
 * MRU: the return watches the roll). Whatever the law: the MPC, too, gives
 * thrust and rudder back to the speed and heading loops. */
void dtn_bridge_return_to_mission(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                                  dtn_bridge_cycle_t *cycle)
{
    if (!cycle->sup.active || !params->mission_return.enabled || !cycle->mru_ok) {
        return;
    }
    dtn_mission_return_output_t ret;
    if (dtn_mission_return_step(&state->mission_return, &params->mission_return, &cycle->sea, cycle->amplitude,
                                cycle->u_d, cycle->psi_d, cycle->u_mission, params->nominal_heading, &ret) != DTN_OK ||
        !ret.in_control) {
        return;
    }
    if (cycle->mpc_ran || state->mpc_in_control) {
        cycle->mpc_ran = false;
        dtn_bridge_hand_over_from_mpc(state, ret.speed_setpoint);
    }
    cycle->u_d = ret.speed_setpoint;
    cycle->psi_d = ret.heading_setpoint;
    cycle->omega_e_d = dtn_encounter_frequency(&cycle->sea, cycle->u_d, cycle->psi_d);
    state->heading_setpoint = cycle->psi_d;
    cycle->alarms |=
        (state->mission_return.phase == DTN_RETURN_STOPPED) ? DTN_ALARM_DETUNING_HELD : DTN_ALARM_RETURNING;
}
