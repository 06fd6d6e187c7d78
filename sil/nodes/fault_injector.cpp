#include "nodes/fault_injector.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>

namespace detune::sil {

SensorChannel FaultInjector::channel_of(const std::string& name) {
    for (int i = 0; i < kSensorChannels; ++i)
        if (name == kSensorFaultNames[i]) return static_cast<SensorChannel>(i);
    return kSensorChannels;
}

FaultInjector::FaultInjector(const std::vector<FaultSpec>& faults, uint64_t seed)
    : rng_(seed ^ 0x6661756c74730000ull) {  // its own stream: faults do not shift the sensor noise
    for (const auto& f : faults) {
        Active a;
        a.spec = f;
        a.channel = channel_of(f.channel);
        faults_.push_back(a);
    }
}

template <class Reading>
bool FaultInjector::apply_reading(SensorChannel c, double t, Reading& r, double& primary) {
    static_assert(sizeof(Reading) % sizeof(double) == 0, "readings are plain structs of doubles");
    constexpr size_t n = sizeof(Reading) / sizeof(double);
    bool keep = true;
    for (auto& a : faults_) {
        if (a.channel != c || !a.spec.active(t)) continue;
        const std::string& kind = a.spec.kind;
        if (kind == "dropout") {
            keep = false;
        } else if (kind == "freeze") {
            if (!a.started) {  // the sensor sticks at its first value in the window
                a.frozen.resize(n);
                std::memcpy(a.frozen.data(), &r, sizeof r);
                a.started = true;
            }
            std::memcpy(&r, a.frozen.data(), sizeof r);
        } else if (kind == "bias") {
            primary += a.spec.magnitude;
        } else if (kind == "noise") {
            primary += a.spec.magnitude * normal_(rng_);
        } else if (kind == "spike") {
            if (!a.started) primary += a.spec.magnitude;
            a.started = true;
        }
    }
    return keep;
}

bool FaultInjector::apply(double t, plant::MruReading& r) {
    return apply_reading(kMruChannel, t, r, r.roll);
}
bool FaultInjector::apply(double t, plant::GyroReading& r) {
    return apply_reading(kGyroChannel, t, r, r.heading);
}
bool FaultInjector::apply(double t, plant::SpeedLogReading& r) {
    return apply_reading(kSpeedLogChannel, t, r, r.speed);
}
bool FaultInjector::apply(double t, plant::GnssReading& r) {
    return apply_reading(kGnssChannel, t, r, r.sog);
}
bool FaultInjector::apply(double t, plant::ShaftReading& r) {
    return apply_reading(kShaftChannel, t, r, r.shaft_speed);
}
bool FaultInjector::apply(double t, plant::RudderReading& r) {
    return apply_reading(kRudderChannel, t, r, r.angle);
}

void FaultInjector::submit(SensorChannel c, double t, Outgoing message) {
    for (auto& a : faults_) {
        if (a.channel != c || !a.spec.active(t)) continue;
        if (a.spec.kind == "delay") {
            delayed_.emplace_back(t + a.spec.magnitude, std::move(message));
            return;
        }
        if (a.spec.kind == "reorder") {
            // Swap each pair: hold one, send the next, then the held one.
            auto& held = held_for_reorder_[c];
            if (held.empty()) {
                held.push_back(std::move(message));
                return;
            }
            delayed_.emplace_back(t, std::move(message));
            delayed_.emplace_back(t, std::move(held.front()));
            held.clear();
            return;
        }
    }
    // A held message whose fault window ended goes out before the new one.
    auto& held = held_for_reorder_[c];
    if (!held.empty()) {
        delayed_.emplace_back(t, std::move(held.front()));
        held.clear();
    }
    delayed_.emplace_back(t, std::move(message));
}

std::vector<FaultInjector::Outgoing> FaultInjector::due(double t) {
    std::vector<Outgoing> out;
    // Stable: messages due at the same time leave in submission order.
    for (auto it = delayed_.begin(); it != delayed_.end();) {
        if (it->first <= t + 1e-9) {
            out.push_back(std::move(it->second));
            it = delayed_.erase(it);
        } else {
            ++it;
        }
    }
    return out;
}

void FaultInjector::apply(double t, const plant::ShipKinematics& k, plant::ActuatorInput& command) {
    for (auto& a : faults_) {
        if (!a.spec.active(t)) continue;
        if (a.spec.kind == "stuck") {  // the rudder stays where it was when the gear failed
            if (!a.started) a.held = k.rudder_angle;
            a.started = true;
            command.rudder_angle_setpoint = a.held;
        } else if (a.spec.kind == "limit") {
            command.shaft_speed_setpoint = std::min(command.shaft_speed_setpoint, a.spec.magnitude);
        }
    }
}

}  // namespace detune::sil
