// The plant node: the simulated ship, its sensors and actuators on LCM.
// Lockstep: per step k it publishes the sensors due at t_k, PLANT_TRUTH and
// SIM_TICK{k}; on bridge cycles it waits for BRIDGE_CMD{k} (bounded by
// run.command_timeout, a miss is counted and reported) and applies the command
// over [t_k, t_k+1). Real time: the same sequence paced to the wall clock, the
// latest command applied. It logs everything it publishes and receives.
#pragma once

#include "detune/plant/sensors.hpp"
#include "nmea450/command_listener.hpp"
#include "nmea450/sensor_gateway.hpp"
#include "nodes/bus.hpp"
#include "nodes/fault_injector.hpp"
#include "nodes/fault_watcher.hpp"
#include "nodes/plant_simulation.hpp"
#include "nodes/rejections.hpp"
#include "nodes/sequence_gate.hpp"
#include "nodes/run_summary.hpp"
#include "scenario/scenario.hpp"

#include <detune/command_t.hpp>
#include <detune/run_config_t.hpp>
#include <detune/status_t.hpp>

#include <chrono>
#include <memory>
#include <optional>

namespace detune::sil {

// What the SIL does to the bridge for a [[faults]] bridge_process kill: `detune
// sim` owns the bridge (a child process over udpm, a node in this process over
// memq) and kills it and starts a fresh one when the plant says so.
class BridgeProcess {
  public:
    virtual ~BridgeProcess() = default;
    virtual void kill() = 0;     // gone at once, as after SIGKILL: no goodbye
    virtual void restart() = 0;  // a new bridge, same scenario, fresh firmware state
    virtual void idle() {}       // the plant waits: a bridge in this process may run its watchdog
};

class PlantNode {
  public:
    // bridge_process: needed only by scenarios that kill the bridge (ScenarioError otherwise).
    // nmea450_port_base: the run's 61162-450 ports (sensors.interface = "nmea450", port_base.hpp).
    PlantNode(const Scenario& scenario, Bus& bus, BridgeProcess* bridge_process = nullptr,
              uint16_t nmea450_port_base = nmea450::kStandardPortBase);
    ~PlantNode();
    PlantNode(const PlantNode&) = delete;
    PlantNode& operator=(const PlantNode&) = delete;

    // Runs to run.duration; throws std::runtime_error if the bridge never
    // answers the start-up handshake or stops answering.
    void run();
    RunSummary summary() const;

  private:
    using Clock = std::chrono::steady_clock;
    void handshake();
    void publish_step(int64_t step, bool bridge_cycle, bool last);
    bool wait_for_command(int64_t step);
    void on_command(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
    void on_status(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
    void on_serial_traffic(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
    void on_run_config(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
    int64_t utime_of(int64_t step) const;
    void process_faults(double t);
    void actuators_without_bridge(double t);
    void pace(bool until_command);
    template <class TimePoint>
    void wait_until(TimePoint due, bool until_command);  // a steady_clock time point
    bool process_down(const char* channel) const;
    void on_missed(int64_t step);
    void detect_bridge_loss();
    bool late_but_welcome(int64_t step) const;
    std::optional<Rejection> refusal_of(bool decoded, const detune::command_t& m) const;
    void take_nmea_setpoints(int64_t step);
    static RejectionCounts rejections_of(const detune::status_t& m);
    void end_early(const std::string& reason);
    void watch_realtime_lag(double lag, double t);
    bool lag_warned_ = false;

    const Scenario& scenario_;
    Bus& bus_;
    std::unique_ptr<PlantSimulation> sim_;
    std::unique_ptr<plant::SensorSuite> sensors_;
    std::vector<lcm::Subscription*> subscriptions_;

    double dt_;
    int64_t steps_, decimation_;
    int32_t bridge_source_id_;
    bool realtime_;
    double command_timeout_;

    // The bridge's last accepted command, and the set-points the actuators execute over
    // the coming step (fixed when the step is published: hold rule, safe state and
    // actuator faults applied). The generalised forces of a command act at once (run()).
    PlantCommand applied_{};
    PlantCommand effective_{};
    // Process faults and the loss of the bridge (docs/faults.md).
    BridgeProcess* bridge_process_;
    double command_hold_;             // plant.command_hold_s
    int64_t max_missed_;              // run.max_missed_commands
    double step_wall_;                // plant.dt / run.speed_factor: the wall pace without a partner, s
    double last_command_time_ = 0.0;  // plant time of the last applied command, s
    bool safe_state_ = false;         // the actuators are in their safe state
    bool bridge_lost_ = false;        // lockstep: a command was missed, the plant runs on at wall pace
    // An injected bridge_process fault has the bridge down: process_down("bridge_process");
    // an injected plant_process fault, the plant says and does nothing: process_down("plant_process").
    Clock::time_point pace_due_{};
    Clock::time_point excused_until_{};  // misses before this do not count to max_missed_
    int64_t current_step_ = -1;
    bool command_for_step_ = false;
    SequenceGate command_seq_, status_seq_;
    RejectionCounts bridge_rejections_;  // as the bridge's latest status reports them
    bool bridge_config_seen_ = false;
    uint64_t bridge_hash_ = 0;
    int64_t seq_truth_ = 0, seq_tick_ = 0;
    int64_t seq_sensor_[kSensorChannels] = {};  // per sensor channel, in SensorChannel order

    RunSummary summary_;
    RunSummaryAccumulator accumulator_;
    double wall_time_ = 0;
    int64_t consecutive_missed_ = 0;
    FaultInjector faults_;
    std::unique_ptr<nmea450::SensorGateway> nmea_;             // sensors.interface = "nmea450": the sensors' datagrams
    std::unique_ptr<nmea450::CommandListener> nmea_commands_;  // ... and the bridge's set-points and alerts
    bool nmea_commands_late_ = false;                          // a bridge marker that did not come has been said
    FaultWatcher fault_watch_;  // what became of each injected fault (summary.json's faults)
    std::string mse_estimate_;  // report.mse_estimate
    PlantTruth last_truth_{};   // of the step just published: the summary's omega_e, a restart's offsets
};

}  // namespace detune::sil
