// The one channel scheme of Detune (README "Messages", docs/architecture.md): the
// channel names, the sensor channels' order and the bridge's inputs, from one
// table. The sensor order is the firmware's dtn_input_channel_t, the order of
// status_t's per-channel arrays and of the fault injector's channels (the bridge
// node checks the firmware's at compile time).
#pragma once

#include <string_view>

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
inline constexpr const char* kPilSerial = "PIL_SERIAL";  // bridge.target != host: the serial line's traffic
}  // namespace detune::sil::channel

namespace detune::sil {

// X(Name, channel constant, [[faults]] name)
#define DETUNE_SENSOR_CHANNELS(X)               \
    X(Mru, channel::kMru, "mru")                \
    X(Gyro, channel::kGyro, "gyro")             \
    X(SpeedLog, channel::kSpeedLog, "speedlog") \
    X(Gnss, channel::kGnss, "gnss")             \
    X(Shaft, channel::kShaft, "shaft")          \
    X(Rudder, channel::kRudder, "rudder")

#define DETUNE_SENSOR_ENUM(name, constant, fault_name) k##name##Channel,
enum SensorChannel { DETUNE_SENSOR_CHANNELS(DETUNE_SENSOR_ENUM) kSensorChannels };
#undef DETUNE_SENSOR_ENUM

#define DETUNE_SENSOR_NAME(name, constant, fault_name) constant,
inline constexpr const char* kSensorChannelNames[kSensorChannels] = {DETUNE_SENSOR_CHANNELS(DETUNE_SENSOR_NAME)};
#undef DETUNE_SENSOR_NAME
#define DETUNE_SENSOR_FAULT_NAME(name, constant, fault_name) fault_name,
inline constexpr const char* kSensorFaultNames[kSensorChannels] = {DETUNE_SENSOR_CHANNELS(DETUNE_SENSOR_FAULT_NAME)};
#undef DETUNE_SENSOR_FAULT_NAME

// The bridge's inputs: the sensor channels, then SIM_TICK (status_t.consumed_seq).
inline constexpr int kTickInput = kSensorChannels;
inline constexpr int kBridgeInputChannels = kSensorChannels + 1;

// The index of a bridge input channel (kTickInput for SIM_TICK), or -1.
inline int bridge_input_index(std::string_view name) {
    for (int i = 0; i < kSensorChannels; ++i)
        if (name == kSensorChannelNames[i]) return i;
    return name == channel::kTick ? kTickInput : -1;
}

// Source ids of RUN_CONFIG (the bridge's command/status source id is a scenario key).
inline constexpr int kPlantSourceId = 1;

}  // namespace detune::sil
