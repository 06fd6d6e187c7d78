// Fault injection in the plant node, as declared by a scenario's [[faults]]:
// sensor faults act on the readings (dropout, freeze, bias, noise, spike) or
// on the messages (delay, reorder); actuator faults on the applied command
// (rudder gear stuck, propulsion limited). Everything is seeded: a faulty run
// repeats exactly.
#pragma once

#include "detune/plant/reduced_ship.hpp"
#include "detune/plant/sensor_readings.hpp"
#include "detune/plant/ship_kinematics.hpp"
#include "nodes/channels.hpp"
#include "scenario/scenario.hpp"

#include <cstdint>
#include <deque>
#include <random>
#include <string>
#include <vector>

namespace detune::sil {

class FaultInjector {
  public:
    FaultInjector(const std::vector<FaultSpec>& faults, uint64_t seed);

    // Reading faults; false = the sample is dropped (dropout).
    // Bias, noise and spike act on the primary value: MRU roll, gyro heading,
    // speed-log speed, GNSS SOG, shaft speed, rudder angle.
    bool apply(double t, plant::MruReading& r);
    bool apply(double t, plant::GyroReading& r);
    bool apply(double t, plant::SpeedLogReading& r);
    bool apply(double t, plant::GnssReading& r);
    bool apply(double t, plant::ShaftReading& r);
    bool apply(double t, plant::RudderReading& r);

    // Message faults: hand over an encoded sensor message; get back what is due now, in order.
    struct Outgoing {
        std::string channel;
        int64_t utime;
        std::vector<uint8_t> bytes;
    };
    void submit(SensorChannel c, double t, Outgoing message);
    std::vector<Outgoing> due(double t);

    // Actuator faults on the command the plant applies.
    void apply(double t, const plant::ShipKinematics& k, plant::ActuatorInput& command);

    static SensorChannel channel_of(const std::string& name);

  private:
    struct Active {
        FaultSpec spec;
        SensorChannel channel;  // kSensorChannels for actuator faults
        bool started = false;   // freeze / spike / stuck: the first sample in the window taken
        std::vector<double> frozen;
        double held = 0;
    };
    template <class Reading>
    bool apply_reading(SensorChannel c, double t, Reading& r, double& primary);

    std::vector<Active> faults_;
    std::mt19937_64 rng_;
    std::normal_distribution<double> normal_{0.0, 1.0};
    std::deque<std::pair<double, Outgoing>> delayed_;  // release time, message
    std::vector<Outgoing> held_for_reorder_[kSensorChannels];
};

}  // namespace detune::sil
