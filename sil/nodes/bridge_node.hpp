// The bridge node: the LCM adapter around the firmware. It turns sensor
// messages into firmware samples, runs dtn_bridge_step() on each bridge-cycle
// tick (lockstep) or on its own timer (real time), and publishes
// BRIDGE_STATUS then BRIDGE_CMD. It never subscribes to PLANT_TRUTH.
#pragma once

#include "detune/bridge.h"
#include "nodes/bridge_core.hpp"
#include "nodes/bridge_configuration.hpp"
#include "nodes/bridge_params.hpp"
#include "nmea450/command_gateway.hpp"
#include "nmea450/sensor_listener.hpp"
#include "pil/serial_target_core.hpp"
#include "nodes/bus.hpp"
#include "nodes/channels.hpp"
#include "nodes/sequence_gate.hpp"
#include "scenario/scenario.hpp"

#include <detune/gnss_t.hpp>
#include <detune/gyro_t.hpp>
#include <detune/mru_t.hpp>
#include <detune/rudder_t.hpp>
#include <detune/shaft_t.hpp>
#include <detune/speedlog_t.hpp>
#include <detune/status_t.hpp>
#include <detune/tick_t.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace detune::sil {

class BridgeNode {
  public:
    // Where a bridge with sensors.interface = "nmea450" hears its sensors' datagrams:
    // the 61162-450 groups (a run), or only what push_datagram() hands it (replay of a
    // log, whose NMEA450_* events are those datagrams).
    enum class Datagrams { FromGroups, Pushed };

    // Throws ScenarioError if the firmware rejects the parameters (names the reason).
    // checkpoint_path: where the bridge keeps its checkpoint (docs/faults.md, "Bridge
    // restart"); empty (replay, a test) or bridge.checkpoint_period = 0: none.
    // nmea450_port_base: the run's 61162-450 ports (port_base.hpp) for Datagrams::FromGroups.
    BridgeNode(const Scenario& scenario, Bus& bus, std::string checkpoint_path = {},
               Datagrams datagrams = Datagrams::FromGroups, uint16_t nmea450_port_base = nmea450::kStandardPortBase);
    ~BridgeNode();
    BridgeNode(const BridgeNode&) = delete;
    BridgeNode& operator=(const BridgeNode&) = delete;

    // Standalone loops (own process). Return the process exit code.
    int run_lockstep();
    int run_realtime();

    // The plant watchdog (the run loops call it; in one process the plant lends it
    // time while it waits). Returns true once the plant has been silent for
    // run.command_timeout.
    bool watchdog();

    // A logged datagram of `group` (replay): read at the next bridge-cycle tick as if it had
    // come from the group. Returns false if this bridge does not read 61162-450 (a what-if
    // with sensors.interface = "lcm" reads the logged SENSOR_* samples instead).
    bool push_datagram(nmea450::Group group, std::string datagram);

    // One bridge cycle now, stamped utime and answering `step` (replay of real-time logs).
    void cycle_now(int64_t utime, int64_t step) { cycle(utime, step); }

    bool finished() const { return finished_; }
    // What a bridge whose plant died can still report (detune bridge's summary).
    double latest_time() const { return static_cast<double>(latest_utime_) * 1e-6; }
    int64_t last_step() const { return last_status_.step; }
    std::optional<double> activation_time() const {
        return last_status_.activation_time >= 0.0 ? std::optional<double>(last_status_.activation_time) : std::nullopt;
    }
    const RejectionCounts& rejections() const { return bus_.rejections(); }
    int64_t cycles() const { return cycles_; }
    // What became of the checkpoint at the first cycle (nullopt: none was looked for).
    std::optional<dtn_checkpoint_outcome_t> checkpoint_outcome() const { return checkpoint_outcome_; }
    bool checkpoint_refused() const {
        return checkpoint_outcome_ && *checkpoint_outcome_ != DTN_CHECKPOINT_RESTORED &&
               *checkpoint_outcome_ != DTN_CHECKPOINT_NONE;
    }
    int64_t rejected_messages() const { return bus_.rejections().total(); }

  private:
    void cycle(int64_t utime, int64_t step);
    void on_sensor(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
    template <class Message, class Fill>
    void take(const lcm::ReceiveBuffer* rbuf, int index, dtn_sample_header_t& header, Fill&& fill);
    void on_tick(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
    void on_run_config(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
    void announce();
    void report_inputs(detune::status_t& s) const;
    bool ready_to_start() const;
    void heard_from_plant();
    void resume_from_checkpoint(int64_t utime);
    void keep_checkpoint(int64_t utime);
    void publish_serial_traffic(int64_t utime, int64_t step);

    // The scenario, for what the node itself needs (run.*, the sensor interface and its
    // addresses, RUN_CONFIG); the firmware's parameters come from configuration_ alone.
    const Scenario& scenario_;
    Bus& bus_;
    const BridgeConfiguration configuration_;  // the bridge's keys: nothing of the plant
    dtn_bridge_params_t params_{};
    // A (re)started bridge starts from the measured actuators and speed
    // (firmware: prime_from_measurements), so, joining a run in progress
    // (first tick after step 0), its first cycle waits for a
    // tachometer, rudder-indicator and speed sample -- or this much plant time
    // after its first input, so that a failed sensor cannot keep it from starting:
    // the longest stale timeout of those channels (params_.inputs; 3 s by default,
    // the speed log's and the GNSS's), by when the firmware calls a missing one stale.
    double start_wait_;                                       // s of plant time
    std::unique_ptr<nmea450::SensorListener> nmea_;           // sensors.interface = "nmea450": the sensors' datagrams
    std::unique_ptr<nmea450::CommandGateway> nmea_commands_;  // ... and the bridge's commands and alerts (a run)
    std::unique_ptr<BridgeCore> core_;                        // the bridge computer this node adapts
    pil::SerialTargetCore* serial_ = nullptr;                 // core_, if on a serial line (bridge.target != host)
    int64_t seq_serial_ = 0;
    dtn_bridge_inputs_t inputs_{};
    std::vector<lcm::Subscription*> subscriptions_;
    int32_t source_id_;
    bool realtime_;
    int64_t seq_command_ = 0, seq_status_ = 0;
    // Per input channel (status_t.consumed_seq), the sequence numbers accepted.
    SequenceGate gates_[kBridgeInputChannels];
    int64_t latest_utime_ = 0;
    int64_t cycles_ = 0;
    bool finished_ = false;
    bool plant_seen_ = false;
    double last_activity_ = 0.0;  // wall clock of the last message accepted from the plant, s
    // Plant watchdog (docs/faults.md): PLANT_SILENT after bridge.plant_timeout of wall time.
    double plant_timeout_;
    bool plant_silent_ = false;
    double last_silent_status_ = 0.0;  // wall clock of the last watchdog status, s
    detune::status_t last_status_{};   // of the last cycle, repeated by the watchdog
    int64_t first_input_utime_ = -1;   // of the first input taken (a sensor sample or a tick)
    int64_t first_tick_step_ = -1;
    // The checkpoint: its file (empty: none), the outcome of the look at the first cycle,
    // and whether a failed write has been reported (once: the bridge runs on without it).
    std::string checkpoint_path_;
    std::optional<dtn_checkpoint_outcome_t> checkpoint_outcome_;
    bool checkpoint_write_failed_ = false;
};

}  // namespace detune::sil
