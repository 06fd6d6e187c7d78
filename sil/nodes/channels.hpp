// The one channel scheme of Detune (architecture doc, "Messages").
#pragma once

namespace detune::sil::channel {
inline constexpr const char* kMru = "SENSOR_MRU";
inline constexpr const char* kGyro = "SENSOR_GYRO";
inline constexpr const char* kSpeedLog = "SENSOR_SPEEDLOG";
inline constexpr const char* kGnss = "SENSOR_GNSS";
inline constexpr const char* kShaft = "SENSOR_SHAFT";
inline constexpr const char* kRudder = "SENSOR_RUDDER";
inline constexpr const char* kTick = "SIM_TICK";
inline constexpr const char* kCommand = "BRIDGE_CMD";
inline constexpr const char* kStatus = "BRIDGE_STATUS";
inline constexpr const char* kTruth = "PLANT_TRUTH";
inline constexpr const char* kRunConfig = "RUN_CONFIG";
}  // namespace detune::sil::channel

namespace detune::sil {
// Source ids of RUN_CONFIG (the bridge's command/status source id is a scenario key).
inline constexpr int kPlantSourceId = 1;
// The bridge's inputs: the six sensor channels and SIM_TICK (status_t.consumed_seq).
inline constexpr int kBridgeInputChannels = 7;
}  // namespace detune::sil
