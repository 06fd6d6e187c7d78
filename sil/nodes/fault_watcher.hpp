// What the plant node sees of each injected fault ([[faults]], docs/faults.md):
// when it began, whether and when it was detected -- by the bridge's status
// (sensor and actuator faults, a silent plant) or by the plant itself (a dead
// bridge) -- and what followed (worst roll, command excursions; for a bridge
// restart, how it rejoined). The plant decides and acts; this only watches and
// reports (summary.json's "faults").
#pragma once

#include "detune/plant/reduced_ship.hpp"  // plant::ActuatorInput
#include "nodes/run_summary.hpp"
#include "scenario/scenario.hpp"

#include <detune/command_t.hpp>
#include <detune/status_t.hpp>

#include <chrono>
#include <optional>
#include <vector>

namespace detune::sil {

class FaultWatcher {
  public:
    using Clock = std::chrono::steady_clock;

    explicit FaultWatcher(const std::vector<FaultSpec>& faults);

    // A process fault (bridge_process, plant_process) changing state at plant time t.
    struct Transition {
        const FaultSpec* spec;
        bool down;  // true: the process goes down now; false: it is back
    };
    std::vector<Transition> process_transitions(double t);
    bool down(const char* channel) const;  // is that process down by an injected fault?

    void on_safe_state(double t);  // the actuators went to their safe state
    void on_bridge_loss();         // the plant noticed a missing command
    // The restarted bridge's command against the actuators' true state.
    void on_command(const detune::command_t& m, double true_shaft_speed, double true_rudder_angle);
    void on_truth(double t, double roll, const plant::ActuatorInput& applied);
    void on_status(double t, const detune::status_t& m);

    std::vector<FaultReport> reports() const;

  private:
    struct Watch {
        FaultSpec spec;
        FaultReport report;
        bool started = false;
        plant::ActuatorInput command_at_start{};
        int64_t rejected_at_start = 0;
        bool down = false, over = false;
        Clock::time_point down_wall{}, up_wall{};
        plant::ActuatorInput last_restart_command{};
        int64_t last_restart_seq = -1;
    };
    void on_restarted_command(Watch& w, const detune::command_t& m, double shaft, double rudder);
    bool seen_by_bridge(const Watch& w, const detune::status_t& m) const;

    std::vector<Watch> watches_;
    int64_t last_bridge_rejected_ = 0;  // the bridge's genuine refusals, as its last status said
};

}  // namespace detune::sil
