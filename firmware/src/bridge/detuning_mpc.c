/* Detune firmware — detuning law: Section 7.3, the nonlinear MPC (7.20)-(7.27),
 * which commands thrust and rudder itself (the inner loops stand by). */
#include "bridge_cycle.h"

#include "detune/encounter.h"

/* The MPC gives thrust and rudder back to the speed and heading loops: the
 * speed loop takes over at the set-point u_d from the shaft in force, the
 * heading loop's reference from the heading the ship is on. */
void dtn_bridge_hand_over_from_mpc(dtn_bridge_state_t *state, dtn_real_t u_d)
{
    dtn_speed_controller_reset(&state->speed, u_d, state->last_command.shaft_speed_setpoint);
    dtn_heading_controller_reset(&state->heading, state->measured_heading);
}

/* Its prediction starts from the measured speed, heading and yaw rate, the
 * actual thrust (the tachometer through the propeller model (7.51)) and the
 * rudder angle; the roll enters only through inputs_ok (as every law, it stops
 * without the MRU). Returns false (nothing run) when one of its inputs is missing. */
static bool mpc_step(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle)
{
    const bool inputs_ok = cycle->mru_ok && cycle->speed_ok && state->have_speed && cycle->heading_ok &&
                           state->have_heading && cycle->yaw_rate_ok && state->have_yaw_rate;
    if (!inputs_ok) {
        return false;
    }
    const dtn_real_t u = cycle->u_meas;
    const dtn_real_t delta = cycle->delta_meas;
    const dtn_real_t thrust = dtn_ship_model_effective_thrust(&params->ship, cycle->n_meas, u);
    if (cycle->sup.just_activated || !state->mpc.primed) {
        /* omega_e,0 of (7.22): the encounter frequency of the cruise the ship
         * was on when the roll set in, at the speed it made (a speed loop that
         * falls short of the nominal speed would otherwise shift the objective). */
        const dtn_real_t omega_e0 = dtn_encounter_frequency(&cycle->sea, u, params->nominal_heading);
        dtn_mpc_reset(&state->mpc, &params->mpc, params->nominal_heading, omega_e0, thrust, delta);
    } else if (!state->mpc_in_control) {
        /* Back after a hold: from the actuators as they are now, same objective. */
        dtn_mpc_reset(&state->mpc, &params->mpc, params->nominal_heading, state->mpc.omega_e0, thrust, delta);
    }
    return dtn_mpc_step(&state->mpc, &params->mpc, &cycle->sea, u, state->measured_heading, state->measured_yaw_rate,
                        thrust, delta, &cycle->mpc_out) == DTN_OK;
}

/* u_d, psi_d and omega_e,d are what the plan predicts for the end of this
 * sample and of the horizon (for the status and a fallback). */
void dtn_detuning_mpc(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle)
{
    cycle->mpc_ran = mpc_step(state, params, cycle);
    if (cycle->mpc_ran) {
        const dtn_mpc_output_t *out = &cycle->mpc_out;
        cycle->u_d = out->speed_predicted;
        cycle->psi_d = out->heading_predicted;
        cycle->omega_e_d = out->omega_e_final;
        cycle->cost = out->cost;
        if (out->plan_stale || out->no_plan) {
            cycle->alarms |= DTN_ALARM_MPC_NO_FRESH_PLAN;
        }
    } else {
        /* Without one of its inputs (the roll among them, as for every law)
         * the MPC stops and the speed and heading loops hold the speed and
         * heading it last predicted, taking over from the shaft in force and
         * the heading the ship is on; the MPC restarts from the actuators as
         * they are when its inputs return. */
        dtn_detuning_hold(state, cycle);
        if (state->mpc_in_control) {
            dtn_bridge_hand_over_from_mpc(state, cycle->u_d);
        }
    }
    state->heading_setpoint = cycle->psi_d;
}
