#include "nodes/fault_watcher.hpp"

#include "nodes/fault_injector.hpp"
#include "nodes/rejections.hpp"
#include "nodes/status_alarms.hpp"

#include <algorithm>
#include <cmath>

namespace detune::sil {
namespace {

constexpr double kDeg = 180.0 / M_PI;

double seconds_since(FaultWatcher::Clock::time_point t) {
    return std::chrono::duration<double>(FaultWatcher::Clock::now() - t).count();
}

bool is_process(const FaultSpec& f) {
    return f.channel == "bridge_process" || f.channel == "plant_process";
}

// What the bridge refused of this run's own traffic (foreign traffic is no sign of a fault).
int64_t genuine_rejections(const detune::status_t& m) {
    int64_t foreign = 0;
    for (int i = 0; i < kForeignReasons; ++i) foreign += m.rejected_by_reason[i];
    return m.rejected_messages - foreign;
}

}  // namespace

FaultWatcher::FaultWatcher(const std::vector<FaultSpec>& faults) {
    for (const auto& f : faults) watches_.push_back(Watch{f, {}});
}

std::vector<FaultWatcher::Transition> FaultWatcher::process_transitions(double t) {
    std::vector<Transition> out;
    for (auto& w : watches_) {
        if (!is_process(w.spec)) continue;
        const bool active = w.spec.active(t);
        if (active && !w.down && !w.over) {
            w.down = true;
            w.down_wall = Clock::now();
            out.push_back({&w.spec, true});
        } else if (!active && w.down) {
            w.down = false;
            w.over = true;
            w.up_wall = Clock::now();
            out.push_back({&w.spec, false});
        }
    }
    return out;
}

bool FaultWatcher::down(const char* channel) const {
    return std::any_of(watches_.begin(), watches_.end(),
                       [&](const Watch& w) { return w.down && w.spec.channel == channel; });
}

void FaultWatcher::on_safe_state(double t) {
    for (auto& w : watches_)
        if (w.down && !w.report.safe_state_at_s) w.report.safe_state_at_s = t;
}

// A dead bridge is detected by the plant, on the wall clock: its first missed command.
void FaultWatcher::on_bridge_loss() {
    for (auto& w : watches_)
        if (w.down && w.spec.channel == "bridge_process" && !w.report.detected) {
            w.report.detected = true;
            w.report.detection_delay_s = seconds_since(w.down_wall);
        }
}

void FaultWatcher::on_command(const detune::command_t& m, double true_shaft_speed, double true_rudder_angle) {
    for (auto& w : watches_)
        if (w.spec.channel == "bridge_process" && w.over)
            on_restarted_command(w, m, true_shaft_speed, true_rudder_angle);
}

// After a bridge restart: when it rejoined, how far its first command was from the
// actuators, and the largest change between its consecutive commands.
void FaultWatcher::on_restarted_command(Watch& w, const detune::command_t& m, double shaft, double rudder) {
    auto& r = w.report;
    if (!r.rejoined_after_s) {
        r.rejoined_after_s = seconds_since(w.up_wall);
        r.first_shaft_offset = std::fabs(m.shaft_speed_setpoint - shaft);
        r.first_rudder_offset_deg = std::fabs(m.rudder_angle_setpoint - rudder) * kDeg;
        r.max_shaft_step = 0.0;
        r.max_rudder_step_deg = 0.0;
    } else if (m.seq == w.last_restart_seq + 1) {  // consecutive: none lost or ignored in between
        const auto& last = w.last_restart_command;
        r.max_shaft_step = std::max(*r.max_shaft_step, std::fabs(m.shaft_speed_setpoint - last.shaft_speed_setpoint));
        r.max_rudder_step_deg =
            std::max(*r.max_rudder_step_deg, std::fabs(m.rudder_angle_setpoint - last.rudder_angle_setpoint) * kDeg);
    }
    w.last_restart_seq = m.seq;
    w.last_restart_command.shaft_speed_setpoint = m.shaft_speed_setpoint;
    w.last_restart_command.rudder_angle_setpoint = m.rudder_angle_setpoint;
}

void FaultWatcher::on_truth(double t, double roll, const plant::ActuatorInput& applied) {
    for (auto& w : watches_) {
        if (t < w.spec.start) continue;
        if (!w.started) {
            w.started = true;
            w.command_at_start = applied;
            w.rejected_at_start = last_bridge_rejected_;
        }
        auto& r = w.report;
        r.max_abs_roll_deg_after = std::max(r.max_abs_roll_deg_after, std::fabs(roll) * kDeg);
        r.max_shaft_excursion = std::max(
            r.max_shaft_excursion, std::fabs(applied.shaft_speed_setpoint - w.command_at_start.shaft_speed_setpoint));
        r.max_rudder_excursion_deg =
            std::max(r.max_rudder_excursion_deg,
                     std::fabs(applied.rudder_angle_setpoint - w.command_at_start.rudder_angle_setpoint) * kDeg);
    }
}

// Did the bridge's status show this (sensor, actuator) fault?
bool FaultWatcher::seen_by_bridge(const Watch& w, const detune::status_t& m) const {
    const SensorChannel c = FaultInjector::channel_of(w.spec.channel);
    // A channel fault bit, or (reordered/duplicated messages) the adapter refusing some.
    if (c != kSensorChannels) return m.input_faults[c] != 0 || genuine_rejections(m) > w.rejected_at_start;
    if (w.spec.channel == "rudder_gear") return alarm::raised(m.alarms, alarm::kRudderFault);
    if (w.spec.channel == "propulsion") return alarm::raised(m.alarms, alarm::kShaftFault);
    return false;
}

void FaultWatcher::on_status(double t, const detune::status_t& m) {
    last_bridge_rejected_ = genuine_rejections(m);
    for (auto& w : watches_) {
        auto& r = w.report;
        if (w.spec.channel == "plant_process") {  // the bridge's watchdog, on the wall clock
            if (w.down && !r.detected && alarm::raised(m.alarms, alarm::kPlantSilent)) {
                r.detected = true;
                r.detection_delay_s = seconds_since(w.down_wall);
            }
            continue;
        }
        if (w.spec.channel == "bridge_process") continue;  // detected by the plant, not the bridge
        if (!w.started || r.detected || t < w.spec.start) continue;
        if (seen_by_bridge(w, m)) {
            r.detected = true;
            r.detection_delay_s = t - w.spec.start;
        }
    }
}

std::vector<FaultReport> FaultWatcher::reports() const {
    std::vector<FaultReport> out;
    for (const auto& w : watches_) {
        FaultReport r = w.report;
        r.channel = w.spec.channel;
        r.kind = w.spec.kind;
        r.start_s = w.spec.start;
        r.duration_s = w.spec.duration;
        r.magnitude = w.spec.magnitude;
        out.push_back(r);
    }
    return out;
}

}  // namespace detune::sil
