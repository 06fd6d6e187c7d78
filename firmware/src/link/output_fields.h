/* Detune firmware — the output record's field table (link.h, docs/pil.md):
 * every scalar of dtn_link_output_t in the record's order, rows as in
 * config_fields.h (REAL, ENUM, I32, U32, BOOL). The gateway rebuilds from it
 * exactly what dtn_bridge_step returned on the target. A field added to the
 * command or the status needs its row here and DTN_LINK_OUTPUT_VERSION
 * raised.
 */
#ifndef DETUNE_LINK_OUTPUT_FIELDS_H
#define DETUNE_LINK_OUTPUT_FIELDS_H

/* clang-format off */
#define DTN_LINK_OUTPUT_FIELDS(REAL, ENUM, I32, U32, BOOL) \
    U32(cycle, 1) \
    ENUM(step_status, 1, dtn_status_t, DTN_ERR_INPUT) \
    REAL(command.shaft_speed_setpoint, 1) \
    REAL(command.rudder_angle_setpoint, 1) \
    ENUM(command.mode, 1, dtn_mode_t, DTN_MODE_ACTIVE) \
    ENUM(command.command_mode, 1, dtn_command_mode_t, DTN_COMMAND_GENERALISED_FORCE) \
    REAL(command.surge_force, 1) \
    REAL(command.yaw_moment, 1) \
    ENUM(status.mode, 1, dtn_mode_t, DTN_MODE_ACTIVE) \
    U32(status.alarms, 1) \
    REAL(status.roll_amplitude, 1) \
    REAL(status.omega_e_estimate, 1) \
    REAL(status.omega_e_desired, 1) \
    REAL(status.omega_0, 1) \
    REAL(status.freq_ratio_estimate, 1) \
    REAL(status.speed_setpoint, 1) \
    REAL(status.heading_setpoint, 1) \
    REAL(status.thrust_demand, 1) \
    REAL(status.activation_time, 1) \
    REAL(status.detuning_cost, 1) \
    ENUM(status.estimate_source, 1, dtn_estimate_source_t, DTN_ESTIMATE_FUSED) \
    REAL(status.omega_e_ekf, 1) \
    REAL(status.omega_e_ekf_bound, 1) \
    REAL(status.omega_0_ekf, 1) \
    REAL(status.omega_0_ekf_bound, 1) \
    REAL(status.omega_e_aranovskii, 1) \
    BOOL(status.aranovskii_parametric, 1) \
    U32(status.input_faults[0], DTN_INPUT_COUNT) \
    U32(status.input_fault_count[0], DTN_INPUT_COUNT) \
    U32(counters.sensor_accepted, 1) \
    U32(counters.sensor_refused, 1) \
    U32(counters.framing, 1) \
    U32(counters.unexpected, 1) \
    U32(counters.write_failed, 1)
/* clang-format on */

#endif
