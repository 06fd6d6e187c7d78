// The bits of status_t.alarms as the bus carries them: one table that gives the
// bit, the name printed and the owner. The firmware's alarms are its own
// (firmware/include/detune/bridge.h: the bridge node checks at compile time that
// every bit here is the firmware's); the SIL's alarms are raised by a node
// adapter, never by dtn_bridge_step(), and are defined here only. A plant or a
// tool reads alarms from this table, not from the firmware's header.
#pragma once

#include <cstdint>

namespace detune::sil::alarm {

// X(constant, TOKEN, bit): the name printed is TOKEN; a firmware alarm is DTN_ALARM_##TOKEN.
#define DETUNE_FIRMWARE_ALARMS(X)                     \
    X(kParametricRoll, PARAMETRIC_ROLL, 0)            \
    X(kNoMru, NO_MRU, 1)                              \
    X(kNoSpeed, NO_SPEED, 2)                          \
    X(kNoHeading, NO_HEADING, 3)                      \
    X(kInputRejected, INPUT_REJECTED, 4)              \
    X(kSetpointLimit, SETPOINT_LIMIT, 5)              \
    X(kNoDetuningAuthority, NO_DETUNING_AUTHORITY, 6) \
    X(kMruFault, MRU_FAULT, 7)                        \
    X(kGyroFault, GYRO_FAULT, 8)                      \
    X(kSpeedLogFault, SPEEDLOG_FAULT, 9)              \
    X(kGnssFault, GNSS_FAULT, 10)                     \
    X(kShaftFault, SHAFT_FAULT, 11)                   \
    X(kRudderFault, RUDDER_FAULT, 12)                 \
    X(kSpeedFromGnss, SPEED_FROM_GNSS, 13)            \
    X(kHeadingFromGnss, HEADING_FROM_GNSS, 14)        \
    X(kDetuningHeld, DETUNING_HELD, 15)               \
    X(kMpcNoFreshPlan, MPC_NO_FRESH_PLAN, 16)         \
    X(kReturning, RETURNING, 18)

// Raised by the bridge node: PLANT_SILENT by its watchdog, nothing from the plant for
// bridge.plant_timeout; CHECKPOINT_REFUSED in every status of a restarted bridge that found
// a checkpoint and refused it (docs/faults.md, "Bridge restart"): it started fresh.
#define DETUNE_SIL_ALARMS(X) X(kPlantSilent, PLANT_SILENT, 17) X(kCheckpointRefused, CHECKPOINT_REFUSED, 24)

#define DETUNE_ALARM_CONSTANT(constant, token, bit) inline constexpr uint32_t constant = 1u << (bit);
DETUNE_FIRMWARE_ALARMS(DETUNE_ALARM_CONSTANT)
DETUNE_SIL_ALARMS(DETUNE_ALARM_CONSTANT)
#undef DETUNE_ALARM_CONSTANT

#define DETUNE_ALARM_BIT(constant, token, bit) | constant
inline constexpr uint32_t kFirmwareAlarms = 0u DETUNE_FIRMWARE_ALARMS(DETUNE_ALARM_BIT);
inline constexpr uint32_t kSilAlarms = 0u DETUNE_SIL_ALARMS(DETUNE_ALARM_BIT);
#undef DETUNE_ALARM_BIT
static_assert((kFirmwareAlarms & kSilAlarms) == 0u, "a SIL alarm must not share a bit with the firmware's");

inline bool raised(int32_t alarms, uint32_t bit) {
    return (static_cast<uint32_t>(alarms) & bit) != 0u;
}

}  // namespace detune::sil::alarm
