/* Detune firmware — the bridge's first cycle starts from where the ship is. */
#include "bridge_cycle.h"

/* Bumpless (re)start. A bridge that boots cannot tell a cold start from a
 * restart in mid-voyage, so on its first cycle it starts from where the ship
 * is, not from the nominal condition of init: the output rate limiters at the
 * measured shaft speed and rudder angle, the speed set-point at the measured
 * speed (speed log, else GNSS SOG). From there every set-point moves at its
 * rate limit; a quantity not measured this cycle keeps its init value. */
static void prime_actuators(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                            const dtn_bridge_inputs_t *inputs, const dtn_input_monitor_output_t *mon)
{
    if (mon->usable[DTN_INPUT_SHAFT]) {
        const dtn_real_t n = dtn_saturate(inputs->shaft.shaft_speed, params->speed.n_min, params->speed.n_max);
        dtn_rate_limiter_reset(&state->shaft_limiter, n);
        state->last_command.shaft_speed_setpoint = n;
    }
    if (mon->usable[DTN_INPUT_RUDDER]) {
        const dtn_real_t delta =
            dtn_saturate(inputs->rudder.angle, -params->heading.delta_max, params->heading.delta_max);
        dtn_rate_limiter_reset(&state->rudder_limiter, delta);
        state->last_command.rudder_angle_setpoint = delta;
    }
}

/* The speed the ship makes at start: within 0.2 m/s of the mission speed (4
 * sigma of a 0.05 m/s speed log) it is taken to be at it: one noisy sample must
 * not make a cold start a manoeuvre (the feed-forward of a set-point ramp asks
 * full thrust for it). */
static dtn_real_t starting_speed(const dtn_bridge_params_t *params, const dtn_bridge_inputs_t *inputs,
                                 const dtn_input_monitor_output_t *mon)
{
    const dtn_real_t u_mission = dtn_bridge_mission_speed(params, DTN_R(0.0));
    dtn_real_t u = u_mission;
    if (mon->usable[DTN_INPUT_SPEEDLOG]) {
        u = inputs->speedlog.speed;
    } else if (mon->usable[DTN_INPUT_GNSS]) {
        u = inputs->gnss.sog;
    }
    if (DTN_FABS(u - u_mission) <= DTN_R(0.2)) {
        u = u_mission;
    }
    return dtn_saturate(u, params->speed.u_d_min, params->speed.u_d_max);
}

void dtn_bridge_prime_from_measurements(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                                        const dtn_bridge_inputs_t *inputs, const dtn_input_monitor_output_t *mon)
{
    if (state->cycles != 0) {
        return;
    }
    prime_actuators(state, params, inputs, mon);
    /* Active before its first cycle: resumed from a checkpoint (checkpoint.h); the speed
     * loop goes on from the set-point in force, not from the speed the ship makes. */
    const bool resumed = state->supervisor.active;
    const dtn_real_t u = resumed ? state->speed.u_d_limiter.y : starting_speed(params, inputs, mon);
    /* The integral is 0 from init, or the checkpoint's (the resistance in waves it has learnt):
     * kept, so that a restored bridge asks for the thrust the ship was getting. */
    const dtn_real_t integral = state->speed.integral;
    dtn_speed_controller_reset(&state->speed, u, state->last_command.shaft_speed_setpoint);
    state->speed.integral = integral;
    /* The thrust that holds u, with the integral's part: the speed loops' (and (3.15)'s)
     * starting demand. */
    const dtn_real_t integral_thrust = dtn_speed_controller_integral_thrust(&params->speed, &state->speed);
    state->last_thrust = dtn_ship_model_steady_thrust(&params->ship, u) + integral_thrust;
    dtn_generalised_force_preload(&state->generalised_force, &params->generalised_force, state->last_thrust);
    if (params->speed_law == DTN_SPEED_LAW_L1) {
        dtn_l1_speed_reset(&state->l1_speed, &params->l1_speed, u, state->last_thrust);
    }
}
