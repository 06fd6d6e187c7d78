/* Detune firmware — bridge stage 6: the command (with the generalised force
 * of (3.15) when asked) and the status record. */
#include "bridge_cycle.h"

/* Last line of defence: a command is never non-finite. Then no set-point jump,
 * whatever the cause (an input returning, a fallback, a law whose own
 * controller has no rate limit, as the L1 speed loop). For the feedback-
 * linearising speed controller, limited at the same rate inside, the shaft
 * limiter changes nothing. */
static void limit_setpoints(dtn_bridge_state_t *state, dtn_bridge_cycle_t *cycle)
{
    if (!DTN_ISFINITE(cycle->shaft)) {
        cycle->shaft = state->last_command.shaft_speed_setpoint;
    }
    if (!DTN_ISFINITE(cycle->rudder)) {
        cycle->rudder = state->last_command.rudder_angle_setpoint;
    }
    cycle->rudder = dtn_rate_limiter_step(&state->rudder_limiter, cycle->rudder);
    cycle->shaft = dtn_rate_limiter_step(&state->shaft_limiter, cycle->shaft);
}

/* (3.15) on the same set-points; without speed or heading the last forces are held. */
static void generalised_force(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle,
                              dtn_bridge_command_t *command)
{
    dtn_generalised_force_output_t gf = {state->last_command.surge_force, state->last_command.yaw_moment};
    if (cycle->speed_ok && cycle->heading_ok && state->have_speed && state->have_heading && state->have_yaw_rate) {
        (void)dtn_generalised_force_step(&state->generalised_force, &params->generalised_force, state->measured_speed,
                                         cycle->u_d, state->measured_heading, cycle->psi_d, state->measured_yaw_rate,
                                         DTN_R(0.0), &gf);
    }
    command->surge_force = gf.surge_force;
    command->yaw_moment = gf.yaw_moment;
    cycle->thrust = gf.surge_force; /* what the ship is asked to push: the EKF's tau_1c, the status's thrust */
}

void dtn_bridge_command_out(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle,
                            dtn_bridge_command_t *command)
{
    limit_setpoints(state, cycle);
    state->mpc_in_control = cycle->mpc_ran;
    command->shaft_speed_setpoint = cycle->shaft;
    command->rudder_angle_setpoint = cycle->rudder;
    command->mode = cycle->sup.active ? DTN_MODE_ACTIVE : DTN_MODE_MONITOR;
    command->command_mode = params->command_mode;
    command->surge_force = DTN_R(0.0);
    command->yaw_moment = DTN_R(0.0);
    if (params->command_mode == DTN_COMMAND_GENERALISED_FORCE) {
        generalised_force(state, params, cycle, command);
    }
    state->last_thrust = cycle->thrust;
    state->last_command = *command;
    state->cycles++;
}

/* Current fault bits and fault onsets so far, per input channel. */
static void input_faults_out(const dtn_bridge_state_t *state, const dtn_bridge_cycle_t *cycle,
                             dtn_bridge_status_t *status)
{
    for (int ch = 0; ch < DTN_INPUT_COUNT; ++ch) {
        status->input_faults[ch] = cycle->mon.faults[ch];
        uint32_t n = 0u;
        for (int k = 0; k < DTN_FAULT_KINDS; ++k) {
            n += state->inputs.channel[ch].counts[k];
        }
        status->input_fault_count[ch] = n;
    }
}

void dtn_bridge_status_out(const dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                           const dtn_bridge_cycle_t *cycle, dtn_bridge_status_t *status)
{
    status->mode = cycle->sup.active ? DTN_MODE_ACTIVE : DTN_MODE_MONITOR;
    status->alarms = cycle->alarms;
    status->roll_amplitude = cycle->amplitude;
    status->omega_e_estimate = cycle->omega_e;
    status->omega_e_desired = cycle->omega_e_d;
    status->omega_0 = cycle->sea.omega_0;
    status->estimate_source = cycle->source;
    status->omega_e_ekf = cycle->ekf_out.x[DTN_EKF_OMEGA_E];
    status->omega_e_ekf_bound = cycle->ekf_out.bound[DTN_EKF_OMEGA_E];
    status->omega_0_ekf = cycle->ekf_out.x[DTN_EKF_OMEGA_0];
    status->omega_0_ekf_bound = cycle->ekf_out.bound[DTN_EKF_OMEGA_0];
    status->omega_e_aranovskii = cycle->ara_out.omega_e;
    status->aranovskii_parametric = cycle->ara_out.assumed == DTN_ARANOVSKII_ASSUMED_PARAMETRIC;
    status->freq_ratio_estimate = cycle->omega_e / params->omega_phi;
    status->speed_setpoint = cycle->speed_sp;
    status->heading_setpoint = cycle->psi_sp;
    status->thrust_demand = cycle->thrust;
    status->activation_time = cycle->sup.activation_time;
    status->detuning_cost = cycle->cost;
    input_faults_out(state, cycle, status);
}
