/* Detune firmware — bridge stage 1: measure. Validates the samples (input
 * and actuator monitors), keeps the last accepted value of each quantity and
 * selects its source: heading from the gyro else GNSS COG, yaw rate from the
 * MRU else the differentiated heading, speed from the speed log else GNSS SOG. */
#include "bridge_cycle.h"

#include "detune/angle.h"

/* Bridge time from the cycle's utime. Unsigned arithmetic: the difference of
 * two int64 values always fits in uint64 when utime >= start, so no overflow. */
dtn_real_t dtn_bridge_clock(dtn_bridge_state_t *state, int64_t utime_us)
{
    if (!state->started) {
        state->started = true;
        state->start_utime_us = utime_us;
        state->time_s = DTN_R(0.0);
        return state->time_s;
    }
    if (utime_us >= state->start_utime_us) {
        const uint64_t d = (uint64_t)utime_us - (uint64_t)state->start_utime_us;
        /* Divide (not multiply by 1e-6) so whole seconds come out exact. */
        const dtn_real_t t = (dtn_real_t)d / DTN_R(1.0e6);
        if (t > state->time_s) {
            state->time_s = t;
        }
    }
    return state->time_s;
}

/* A channel in fault raises its alarm; missing before its first timeout is start-up, not a fault. */
static void channel_alarms(const dtn_input_monitor_output_t *mon, uint32_t *alarms)
{
    static const uint32_t channel_alarm[DTN_INPUT_COUNT] = {DTN_ALARM_MRU_FAULT,      DTN_ALARM_GYRO_FAULT,
                                                            DTN_ALARM_SPEEDLOG_FAULT, DTN_ALARM_GNSS_FAULT,
                                                            DTN_ALARM_SHAFT_FAULT,    DTN_ALARM_RUDDER_FAULT};
    for (int ch = 0; ch < DTN_INPUT_COUNT; ++ch) {
        if (!mon->healthy[ch] && mon->faults[ch] != 0u) {
            *alarms |= channel_alarm[ch];
        }
    }
}

/* Do the actuators do what the last command asked? (Only in actuator mode:
 * in generalised-force mode the set-points are not what the ship executes.) */
static void monitor_actuators(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                              const dtn_bridge_inputs_t *inputs, dtn_bridge_cycle_t *cycle)
{
    if (params->command_mode != DTN_COMMAND_ACTUATORS || state->cycles <= 0) {
        return;
    }
    (void)dtn_actuator_monitor_step(&state->actuators, &params->actuators, state->last_command.rudder_angle_setpoint,
                                    state->last_command.shaft_speed_setpoint, inputs->rudder.angle,
                                    cycle->mon.usable[DTN_INPUT_RUDDER], inputs->shaft.shaft_speed,
                                    cycle->mon.usable[DTN_INPUT_SHAFT]);
    if (state->actuators.rudder_fault) {
        cycle->alarms |= DTN_ALARM_RUDDER_FAULT;
    }
    if (state->actuators.shaft_fault) {
        cycle->alarms |= DTN_ALARM_SHAFT_FAULT;
    }
}

/* Roll and yaw rate from the MRU, clipped to what the detector and the heading loop take. */
static void take_mru(dtn_bridge_state_t *state, const dtn_bridge_params_t *params, const dtn_bridge_inputs_t *inputs,
                     const dtn_bridge_cycle_t *cycle)
{
    if (!cycle->mon.usable[DTN_INPUT_MRU]) {
        return;
    }
    state->measured_roll = dtn_saturate(inputs->mru.roll, -params->amplitude.input_max, params->amplitude.input_max);
    state->measured_yaw_rate =
        dtn_saturate(inputs->mru.yaw_rate, -params->heading.yaw_rate_max, params->heading.yaw_rate_max);
    state->have_roll = true;
    state->have_yaw_rate = true;
}

/* Heading: gyro, else GNSS course over ground when the ship makes way. */
static void select_heading(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                           const dtn_bridge_inputs_t *inputs, dtn_bridge_cycle_t *cycle)
{
    const bool gyro_ok = cycle->mon.healthy[DTN_INPUT_GYRO];
    cycle->heading_ok = gyro_ok;
    if (cycle->mon.usable[DTN_INPUT_GYRO]) {
        state->measured_heading = dtn_wrap_pi(inputs->gyro.heading);
        state->have_heading = true;
    } else if (!gyro_ok && cycle->mon.healthy[DTN_INPUT_GNSS] && inputs->gnss.sog > params->gnss_heading_min_sog) {
        cycle->heading_ok = true;
        cycle->alarms |= DTN_ALARM_HEADING_FROM_GNSS;
        if (cycle->mon.usable[DTN_INPUT_GNSS]) {
            state->measured_heading = dtn_wrap_pi(inputs->gnss.cog);
            state->have_heading = true;
        }
    }
}

/* Yaw rate without the MRU: differentiate the heading samples (the heading
 * controller low-passes its yaw-rate input). */
static void select_yaw_rate(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                            const dtn_bridge_inputs_t *inputs, dtn_bridge_cycle_t *cycle)
{
    const bool gyro_fresh = cycle->mon.usable[DTN_INPUT_GYRO];
    const bool heading_sample = gyro_fresh || (cycle->heading_ok && cycle->mon.usable[DTN_INPUT_GNSS]);
    const int64_t heading_utime = gyro_fresh ? inputs->gyro.h.utime_us : inputs->gnss.h.utime_us;
    if (!cycle->mru_ok && heading_sample && state->have_heading_sample && heading_utime > state->last_heading_utime) {
        const dtn_real_t dts = (dtn_real_t)(heading_utime - state->last_heading_utime) / DTN_R(1.0e6);
        state->measured_yaw_rate =
            dtn_saturate(dtn_angle_diff(state->measured_heading, state->last_heading_sample) / dts,
                         -params->heading.yaw_rate_max, params->heading.yaw_rate_max);
    }
    if (heading_sample) {
        state->last_heading_sample = state->measured_heading;
        state->last_heading_utime = heading_utime;
        state->have_heading_sample = true;
    }
    cycle->yaw_rate_ok = cycle->mru_ok || (cycle->heading_ok && state->have_heading_sample);
}

/* Speed: speed log, else GNSS speed over ground (no current assumed). */
static void select_speed(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                         const dtn_bridge_inputs_t *inputs, dtn_bridge_cycle_t *cycle)
{
    const bool speedlog_ok = cycle->mon.healthy[DTN_INPUT_SPEEDLOG];
    const dtn_real_t u_abs_max = params->speed.u_abs_max;
    cycle->speed_ok = speedlog_ok;
    if (cycle->mon.usable[DTN_INPUT_SPEEDLOG]) {
        state->measured_speed = dtn_saturate(inputs->speedlog.speed, -u_abs_max, u_abs_max);
        state->have_speed = true;
    } else if (!speedlog_ok && cycle->mon.healthy[DTN_INPUT_GNSS]) {
        cycle->speed_ok = true;
        cycle->alarms |= DTN_ALARM_SPEED_FROM_GNSS;
        if (cycle->mon.usable[DTN_INPUT_GNSS]) {
            state->measured_speed = dtn_saturate(inputs->gnss.sog, -u_abs_max, u_abs_max);
            state->have_speed = true;
        }
    }
}

/* A quantity neither measured now nor ever accepted raises its sensor's NO_* alarm. */
static void missing_alarms(const dtn_bridge_state_t *state, dtn_bridge_cycle_t *cycle)
{
    if (!cycle->mru_ok || !state->have_roll) {
        cycle->alarms |= DTN_ALARM_NO_MRU;
    }
    if (!cycle->heading_ok || !state->have_heading) {
        cycle->alarms |= DTN_ALARM_NO_HEADING;
    }
    if (!cycle->speed_ok || !state->have_speed) {
        cycle->alarms |= DTN_ALARM_NO_SPEED;
    }
}

void dtn_bridge_measure_inputs(dtn_bridge_state_t *state, const dtn_bridge_params_t *params,
                               const dtn_bridge_inputs_t *inputs, dtn_bridge_cycle_t *cycle)
{
    cycle->t = dtn_bridge_clock(state, inputs->utime_us);
    cycle->rejected =
        dtn_input_monitor_step(&state->inputs, &params->inputs, inputs->utime_us, inputs, &cycle->mon) == DTN_ERR_INPUT;
    if (cycle->rejected) {
        cycle->alarms |= DTN_ALARM_INPUT_REJECTED;
    }
    dtn_bridge_prime_from_measurements(state, params, inputs, &cycle->mon);
    channel_alarms(&cycle->mon, &cycle->alarms);
    monitor_actuators(state, params, inputs, cycle);
    cycle->mru_ok = cycle->mon.healthy[DTN_INPUT_MRU];
    take_mru(state, params, inputs, cycle);
    select_heading(state, params, inputs, cycle);
    select_yaw_rate(state, params, inputs, cycle);
    select_speed(state, params, inputs, cycle);
    missing_alarms(state, cycle);
    /* Actuators as they are (the command in force when an indicator is lost). */
    cycle->n_meas =
        cycle->mon.usable[DTN_INPUT_SHAFT] ? inputs->shaft.shaft_speed : state->last_command.shaft_speed_setpoint;
    cycle->delta_meas =
        cycle->mon.usable[DTN_INPUT_RUDDER] ? inputs->rudder.angle : state->last_command.rudder_angle_setpoint;
}
