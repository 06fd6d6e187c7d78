#include "bridge_node.hpp"

#include "nodes/channels.hpp"
#include "nodes/plant_node.hpp"

#include <detune/command_t.hpp>
#include <detune/run_config_t.hpp>
#include <detune/status_t.hpp>

#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <thread>

namespace detune::sil {
namespace {

using Clock = std::chrono::steady_clock;

double wall_seconds() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

enum InputIndex { kMruIdx, kGyroIdx, kSpeedIdx, kGnssIdx, kShaftIdx, kRudderIdx, kTickIdx };

void stamp(dtn_sample_header_t& h, int64_t utime) {
    h.utime_us = utime;
    h.valid = true;
    h.fresh = true;
}

}  // namespace

BridgeNode::BridgeNode(const Scenario& scenario, Bus& bus)
    : scenario_(scenario),
      bus_(bus),
      params_(bridge_params_from(scenario)),
      source_id_(static_cast<int32_t>(scenario.integer("bridge.source_id"))),
      realtime_(scenario.string("run.mode") == "realtime") {
    const dtn_status_t status = dtn_bridge_init(&state_, &params_);
    if (status != DTN_OK)
        throw ScenarioError(scenario.source() + ": the bridge firmware rejects these parameters: " +
                            dtn_status_name(status));
    std::memset(&inputs_, 0, sizeof inputs_);
    auto& lcm = bus_.lcm();
    for (const char* c : {channel::kMru, channel::kGyro, channel::kSpeedLog, channel::kGnss, channel::kShaft,
                          channel::kRudder})
        subscriptions_.push_back(lcm.subscribe(c, &BridgeNode::on_sensor, this));
    subscriptions_.push_back(lcm.subscribe(channel::kTick, &BridgeNode::on_tick, this));
    subscriptions_.push_back(lcm.subscribe(channel::kRunConfig, &BridgeNode::on_run_config, this));
    announce();
}

BridgeNode::~BridgeNode() {
    for (auto* s : subscriptions_) bus_.lcm().unsubscribe(s);
}

void BridgeNode::announce() {
    // Every announcement of one configuration is the same message (utime 0, seq 0),
    // so whichever copy the plant logs, the log is the same.
    bus_.publish(channel::kRunConfig, make_run_config(scenario_, source_id_, 0, 0));
}

void BridgeNode::on_run_config(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    detune::run_config_t m{};
    if (!decode_exact(rbuf, m)) {
        ++rejected_;
        return;
    }
    if (m.source_id != kPlantSourceId) return;
    plant_seen_ = true;
    last_activity_ = wall_seconds();
    announce();  // answer the plant's hello with the configuration we run
}

// Decode one sensor message; a sample whose sequence number does not increase
// (duplicate or reordered) or that does not decode exactly is refused and counted.
template <class Message, class Fill>
void BridgeNode::take(const lcm::ReceiveBuffer* rbuf, int index, dtn_sample_header_t& header, Fill&& fill) {
    Message m{};
    if (!decode_exact(rbuf, m) || m.seq <= last_seq_[index] || m.utime < 0) {
        ++rejected_;
        return;
    }
    last_seq_[index] = m.seq;
    latest_utime_ = std::max(latest_utime_, m.utime);
    stamp(header, m.utime);
    fill(m);
}

void BridgeNode::on_sensor(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    if (channel == channel::kMru) {
        take<detune::mru_t>(rbuf, kMruIdx, inputs_.mru.h, [&](const detune::mru_t& m) {
            auto& s = inputs_.mru;
            s.roll = m.roll;
            s.pitch = m.pitch;
            s.heave = m.heave;
            s.roll_rate = m.roll_rate;
            s.pitch_rate = m.pitch_rate;
            s.yaw_rate = m.yaw_rate;
        });
    } else if (channel == channel::kGyro) {
        take<detune::gyro_t>(rbuf, kGyroIdx, inputs_.gyro.h,
                             [&](const detune::gyro_t& m) { inputs_.gyro.heading = m.heading; });
    } else if (channel == channel::kSpeedLog) {
        take<detune::speedlog_t>(rbuf, kSpeedIdx, inputs_.speedlog.h,
                                 [&](const detune::speedlog_t& m) { inputs_.speedlog.speed = m.speed; });
    } else if (channel == channel::kGnss) {
        take<detune::gnss_t>(rbuf, kGnssIdx, inputs_.gnss.h, [&](const detune::gnss_t& m) {
            auto& s = inputs_.gnss;
            s.north = m.north;
            s.east = m.east;
            s.sog = m.sog;
            s.cog = m.cog;
        });
    } else if (channel == channel::kShaft) {
        take<detune::shaft_t>(rbuf, kShaftIdx, inputs_.shaft.h,
                              [&](const detune::shaft_t& m) { inputs_.shaft.shaft_speed = m.shaft_speed; });
    } else if (channel == channel::kRudder) {
        take<detune::rudder_t>(rbuf, kRudderIdx, inputs_.rudder.h,
                               [&](const detune::rudder_t& m) { inputs_.rudder.angle = m.angle; });
    }
}

void BridgeNode::on_tick(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    detune::tick_t m{};
    if (!decode_exact(rbuf, m)) {
        ++rejected_;
        return;
    }
    plant_seen_ = true;
    last_activity_ = wall_seconds();
    latest_utime_ = std::max(latest_utime_, m.utime);
    last_seq_[kTickIdx] = std::max(last_seq_[kTickIdx], m.seq);
    if (!realtime_ && (m.bridge_cycle || m.last)) cycle(m.utime, m.step);
    if (m.last) finished_ = true;
}

void BridgeNode::cycle(int64_t utime, int64_t step) {
    inputs_.utime_us = utime;
    dtn_bridge_command_t command{};
    dtn_bridge_status_t status{};
    const dtn_status_t rc = dtn_bridge_step(&state_, &params_, &inputs_, &command, &status);
    for (dtn_sample_header_t* h : {&inputs_.mru.h, &inputs_.gyro.h, &inputs_.speedlog.h, &inputs_.gnss.h,
                                   &inputs_.shaft.h, &inputs_.rudder.h})
        h->fresh = false;
    ++cycles_;

    detune::status_t s{};
    s.utime = utime;
    s.seq = seq_status_++;
    s.step = step;
    s.source_id = source_id_;
    s.mode = static_cast<int8_t>(status.mode);
    s.alarms = static_cast<int32_t>(status.alarms);
    s.firmware_status = static_cast<int32_t>(rc);
    s.roll_amplitude = status.roll_amplitude;
    s.omega_e_estimate = status.omega_e_estimate;
    s.omega_e_desired = status.omega_e_desired;
    s.omega_0 = status.omega_0;
    s.freq_ratio_estimate = status.freq_ratio_estimate;
    s.speed_setpoint = status.speed_setpoint;
    s.heading_setpoint = status.heading_setpoint;
    s.thrust_demand = status.thrust_demand;
    s.activation_time = status.activation_time;
    s.detuning_cost = status.detuning_cost;
    s.estimate_source = static_cast<int8_t>(status.estimate_source);
    s.omega_e_ekf = status.omega_e_ekf;
    s.omega_e_ekf_bound = status.omega_e_ekf_bound;
    s.omega_0_ekf = status.omega_0_ekf;
    s.omega_0_ekf_bound = status.omega_0_ekf_bound;
    s.omega_e_aranovskii = status.omega_e_aranovskii;
    s.aranovskii_parametric = status.aranovskii_parametric;
    for (int i = 0; i < 6; ++i) {
        s.input_faults[i] = static_cast<int32_t>(status.input_faults[i]);
        s.input_fault_count[i] = static_cast<int32_t>(status.input_fault_count[i]);
    }
    for (int i = 0; i < 7; ++i) s.consumed_seq[i] = last_seq_[i];
    s.rejected_messages = rejected_;
    bus_.publish(channel::kStatus, s);

    detune::command_t c{};
    c.utime = utime;
    c.seq = seq_command_++;
    c.step = step;
    c.source_id = source_id_;
    c.mode = static_cast<int8_t>(command.mode);
    c.shaft_speed_setpoint = command.shaft_speed_setpoint;
    c.rudder_angle_setpoint = command.rudder_angle_setpoint;
    c.command_mode = static_cast<int8_t>(command.command_mode);
    c.surge_force = command.surge_force;
    c.yaw_moment = command.yaw_moment;
    bus_.publish(channel::kCommand, c);
}

int BridgeNode::run_lockstep() {
    const double silence = scenario_.real("run.command_timeout");
    while (!finished_) {
        bus_.lcm().handleTimeout(100);
        if (plant_seen_ && wall_seconds() - last_activity_ > silence) {
            std::cerr << "detune bridge: ALARM: no SIM_TICK for " << silence << " s, the plant has gone silent\n";
            return 3;
        }
    }
    return 0;
}

int BridgeNode::run_realtime() {
    const double period = params_.dt / scenario_.real("run.speed_factor");
    auto next = Clock::now();
    while (!finished_) {
        next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
        while (Clock::now() < next && !finished_) {
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(next - Clock::now()).count();
            bus_.lcm().handleTimeout(static_cast<int>(std::max<int64_t>(1, left)));
        }
        if (plant_seen_ && !finished_) cycle(latest_utime_, -1);
        if (plant_seen_ && wall_seconds() - last_activity_ > scenario_.real("run.command_timeout")) {
            std::cerr << "detune bridge: ALARM: the plant has gone silent\n";
            return 3;
        }
    }
    return 0;
}

}  // namespace detune::sil
