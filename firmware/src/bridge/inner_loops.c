/* Detune firmware — bridge stage 5: the inner loops. The speed loop of
 * params->speed_law turns u_d into a shaft-speed set-point, the heading loop
 * of params->heading_law turns psi_d into a rudder set-point; each has its own
 * dispatch, independent of the detuning law. While the MPC runs it
 * commands thrust and rudder itself and both loops stand by. */
#include "bridge_cycle.h"

#include "detune/angle.h"

/* (7.41)-(7.42): feedback linearisation of the surge model, rate-limited set-point. */
static void feedback_linearising_speed(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                                       dtn_bridge_cycle_t *cycle)
{
    dtn_speed_controller_output_t so;
    if (dtn_speed_controller_step(&state->speed, &params->speed, cycle->u_d, state->measured_speed, &so) != DTN_OK) {
        return;
    }
    cycle->shaft = so.shaft_speed_setpoint;
    cycle->thrust = so.thrust_demand;
    cycle->speed_sp = so.speed_setpoint;
    if (so.shaft_limited) {
        cycle->alarms |= DTN_ALARM_SETPOINT_LIMIT;
    }
}

/* Section 7.5: the L1 adaptive speed law (no set-point rate limit of its own:
 * the bridge's shaft limiter bounds it). */
static void l1_speed(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle)
{
    dtn_l1_speed_output_t lo;
    if (dtn_l1_speed_step(&state->l1_speed, &params->l1_speed, cycle->u_d, state->measured_speed, cycle->n_meas, &lo) !=
        DTN_OK) {
        return;
    }
    cycle->shaft = lo.shaft_speed_setpoint;
    cycle->thrust = lo.thrust_demand;
    cycle->speed_sp = cycle->u_d;
    if (lo.shaft_limited) {
        cycle->alarms |= DTN_ALARM_SETPOINT_LIMIT;
    }
}

/* (7.43): the PD behind the heading reference model. */
static void pd_heading(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle)
{
    dtn_heading_controller_output_t ho;
    if (dtn_heading_controller_step(&state->heading, &params->heading, cycle->psi_d, state->measured_heading,
                                    state->measured_yaw_rate, &ho) != DTN_OK) {
        return;
    }
    cycle->rudder = ho.rudder_setpoint;
    cycle->psi_sp = ho.psi_r;
    if (ho.saturated) {
        cycle->alarms |= DTN_ALARM_SETPOINT_LIMIT;
    }
}

/* (7.65) takes a rudder whose positive deflection turns the ship to starboard
 * (k_n/t_n > 0, Table 7.1). On a ship whose rudder turns it the other way (the
 * DTC hull, docs/chapter7.md) the law steers a rudder turned round. */
static dtn_real_t rudder_sign(const dtn_bridge_params_t *params)
{
    return dtn_ship_model_rudder_effect(&params->ship) > DTN_R(0.0) ? DTN_R(1.0) : DTN_R(-1.0);
}

/* (7.65)-(7.74): the L1 adaptive heading law. */
static void l1_heading(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle)
{
    dtn_l1_heading_output_t ho;
    const dtn_real_t sign = rudder_sign(params);
    if (dtn_l1_heading_step(&state->l1_heading, &params->l1_heading, cycle->psi_d, state->measured_heading,
                            state->measured_yaw_rate, sign * cycle->delta_meas, &ho) != DTN_OK) {
        return;
    }
    cycle->rudder = sign * ho.rudder_setpoint;
    if (ho.saturated) {
        cycle->alarms |= DTN_ALARM_SETPOINT_LIMIT;
    }
}

/* The dispatch tables of the inner loops, one case per dtn_speed_law_t and
 * dtn_heading_law_t (-Wswitch flags a law without one; init refuses a value
 * that is none). Switches, not function pointers: the worst-case stack of the
 * Cortex-M7 build is bounded through direct calls only. Adding a loop: its
 * step above, one enumerator in bridge.h, one case here, its init in
 * bridge_init.c. */
static void step_speed_loop(dtn_speed_law_t law, dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                            dtn_bridge_cycle_t *cycle)
{
    switch (law) {
    case DTN_SPEED_LAW_FEEDBACK_LINEARISING:
        feedback_linearising_speed(state, params, cycle);
        break;
    case DTN_SPEED_LAW_L1:
        l1_speed(state, params, cycle);
        break;
    }
}

static void step_heading_loop(dtn_heading_law_t law, dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                              dtn_bridge_cycle_t *cycle)
{
    switch (law) {
    case DTN_HEADING_LAW_PD:
        pd_heading(state, params, cycle);
        break;
    case DTN_HEADING_LAW_L1:
        l1_heading(state, params, cycle);
        break;
    }
}

/* The effective thrust tau asked of the propeller -> shaft set-point, by
 * (7.51) inverted at the measured speed, within the shaft limits. */
static dtn_real_t shaft_for_thrust(const dtn_bridge_params_t *params, dtn_real_t tau, dtn_real_t u, uint32_t *alarms)
{
    dtn_real_t n = params->speed.n_min;
    const bool below = dtn_ship_model_shaft_speed_for_thrust(&params->ship, tau, u, &n);
    const dtn_real_t n_cl = dtn_saturate(n, params->speed.n_min, params->speed.n_max);
    if (below || n_cl != n) {
        *alarms |= DTN_ALARM_SETPOINT_LIMIT;
    }
    return n_cl;
}

/* The MPC's thrust and rudder, its predicted speed and heading for the status. */
static void mpc_actuators(const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle)
{
    const dtn_mpc_output_t *out = &cycle->mpc_out;
    cycle->thrust = out->thrust_setpoint;
    cycle->shaft = shaft_for_thrust(params, cycle->thrust, cycle->u_meas, &cycle->alarms);
    cycle->speed_sp = out->speed_predicted;
    cycle->rudder = out->rudder_setpoint;
    cycle->psi_sp = dtn_wrap_pi(out->heading_predicted);
}

void dtn_bridge_inner_loops(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, dtn_bridge_cycle_t *cycle)
{
    /* Without any speed measurement the shaft set-point is held (open loop);
     * without heading or yaw rate the rudder goes midships (through the rate limit). */
    cycle->shaft = state->last_command.shaft_speed_setpoint;
    cycle->thrust = state->last_thrust;
    cycle->speed_sp = state->speed.u_d_limiter.primed ? state->speed.u_d_limiter.y : params->nominal_speed;
    cycle->rudder = DTN_R(0.0);
    cycle->psi_sp = dtn_wrap_pi(cycle->psi_d);
    if (cycle->mpc_ran) {
        mpc_actuators(params, cycle);
        return;
    }
    if (cycle->speed_ok && state->have_speed) {
        step_speed_loop(params->speed_law, state, params, cycle);
    }
    if (cycle->heading_ok && cycle->yaw_rate_ok && state->have_heading && state->have_yaw_rate) {
        step_heading_loop(params->heading_law, state, params, cycle);
    }
}
