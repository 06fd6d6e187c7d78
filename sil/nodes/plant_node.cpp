#include "plant_node.hpp"

#include "pil/target_core.hpp"
#include "nodes/channels.hpp"
#include "nodes/run_config.hpp"
#include "nodes/status_alarms.hpp"
#include "nodes/stop_request.hpp"

#include <detune/pil_serial_t.hpp>
#include <detune/gnss_t.hpp>
#include <detune/gyro_t.hpp>
#include <detune/mru_t.hpp>
#include <detune/rudder_t.hpp>
#include <detune/shaft_t.hpp>
#include <detune/speedlog_t.hpp>
#include <detune/tick_t.hpp>
#include <detune/truth_t.hpp>

#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <thread>

namespace detune::sil {
namespace {

using Clock = std::chrono::steady_clock;

plant::SensorSuiteConfig sensor_config(const Scenario& s) {
    constexpr double deg = M_PI / 180.0;
    plant::SensorSuiteConfig c;
    c.mru.rate_hz = s.real("sensors.mru.rate_hz");
    c.mru.angle_noise = s.real("sensors.mru.angle_noise_deg") * deg;
    c.mru.rate_noise = s.real("sensors.mru.rate_noise_deg_s") * deg;
    c.mru.heave_noise = s.real("sensors.mru.heave_noise");
    c.gyro.rate_hz = s.real("sensors.gyro.rate_hz");
    c.gyro.heading_noise = s.real("sensors.gyro.noise_deg") * deg;
    c.speed_log.rate_hz = s.real("sensors.speedlog.rate_hz");
    c.speed_log.speed_noise = s.real("sensors.speedlog.noise");
    c.speed_log.speed_quantum = s.real("sensors.speedlog.quantum");
    c.gnss.rate_hz = s.real("sensors.gnss.rate_hz");
    c.gnss.position_noise = s.real("sensors.gnss.position_noise");
    c.gnss.sog_noise = s.real("sensors.gnss.sog_noise");
    c.gnss.cog_noise = s.real("sensors.gnss.cog_noise_deg") * deg;
    c.shaft.rate_hz = s.real("sensors.shaft.rate_hz");
    c.shaft.speed_noise = s.real("sensors.shaft.noise");
    c.rudder.rate_hz = s.real("sensors.rudder.rate_hz");
    c.rudder.angle_quantum = s.real("sensors.rudder.quantum_deg") * deg;
    return c;
}

int64_t bridge_decimation(const Scenario& s) {
    return std::llround(1.0 / (s.real("bridge.rate_hz") * s.real("plant.dt")));
}

// The actuators' safe state (docs/faults.md), for every part of a command: rudder (or
// yaw moment) to midships, so the ship keeps roughly its course, and shaft speed (or
// surge force) held, so it keeps steerage way and its heading to the sea (a stopped
// ship falls beam-on, the worst heading for roll).
void to_safe_state(PlantCommand& c) {
    c.actuators.rudder_angle_setpoint = 0.0;
    c.yaw_moment = 0.0;
}

}  // namespace

PlantNode::PlantNode(const Scenario& scenario, Bus& bus, BridgeProcess* bridge_process, uint16_t nmea450_port_base)
    : scenario_(scenario),
      bus_(bus),
      sim_(make_plant_simulation(scenario)),
      dt_(scenario.real("plant.dt")),
      steps_(std::llround(scenario.real("run.duration") / scenario.real("plant.dt"))),
      decimation_(bridge_decimation(scenario)),
      bridge_source_id_(static_cast<int32_t>(scenario.integer("bridge.source_id"))),
      realtime_(scenario.string("run.mode") == "realtime"),
      command_timeout_(scenario.real("run.command_timeout")),
      bridge_process_(bridge_process),
      command_hold_(scenario.real("plant.command_hold_s")),
      max_missed_(scenario.integer("run.max_missed_commands")),
      step_wall_(scenario.real("plant.dt") / scenario.real("run.speed_factor")),
      accumulator_(scenario.real("run.duration")),
      faults_(scenario.faults(), static_cast<uint64_t>(scenario.integer("run.seed"))),
      fault_watch_(scenario.faults()),
      mse_estimate_(scenario.string("report.mse_estimate")) {
    try {
        sensors_ = std::make_unique<plant::SensorSuite>(sensor_config(scenario), dt_,
                                                        static_cast<uint64_t>(scenario.integer("run.seed")));
    } catch (const std::invalid_argument& e) {
        throw ScenarioError(scenario.source() + ": sensors: " + e.what());
    }
    applied_.actuators = sim_->holding_command();
    pil::refuse_unsupported(scenario);  // a bridge on a serial line: lockstep, set-points
    if (scenario.string("sensors.interface") == "nmea450") {
        if (realtime_)
            throw ScenarioError(scenario.source() +
                                ": sensors.interface = \"nmea450\" runs in lockstep only "
                                "(run.mode = \"lockstep\"): the bridge reads each step's datagrams on its tick");
        nmea_ = std::make_unique<nmea450::SensorGateway>(scenario, bus_.log(), nmea450_port_base);
        nmea_commands_ = std::make_unique<nmea450::CommandListener>(scenario, nmea450_port_base, bus_.log(),
                                                                    [this](Rejection r) { bus_.count(r); });
    }
    for (const auto& f : scenario.faults())
        if (f.channel == "bridge_process" && !bridge_process_)
            throw ScenarioError(scenario.source() +
                                ": a bridge_process fault needs `detune sim`, which owns the "
                                "bridge process (`detune plant` alone cannot kill or restart it)");
    subscriptions_.push_back(bus_.subscribe(channel::kCommand, &PlantNode::on_command, this));
    subscriptions_.push_back(bus_.subscribe(channel::kStatus, &PlantNode::on_status, this));
    subscriptions_.push_back(bus_.subscribe(channel::kRunConfig, &PlantNode::on_run_config, this));
    // A bridge on a serial line says what went over it (docs/pil.md, "Logging"): logged as heard.
    subscriptions_.push_back(bus_.subscribe(channel::kPilSerial, &PlantNode::on_serial_traffic, this));
    summary_.scenario = scenario.name();
    summary_.plant_model = scenario.string("plant.model");
    summary_.roll_law = scenario.string("plant.roll_law");
    summary_.detuning = scenario.string("bridge.detuning");
    summary_.duration_s = scenario.real("run.duration");
    accumulator_.set_estimator_window(scenario.real("report.mse_start"),
                                      std::min(scenario.real("report.mse_end"), scenario.real("run.duration")));
}

PlantNode::~PlantNode() {
    for (auto* s : subscriptions_) bus_.unsubscribe(s);
}

int64_t PlantNode::utime_of(int64_t step) const {
    return std::llround(static_cast<double>(step) * dt_ * 1e6);
}

void PlantNode::on_run_config(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    detune::run_config_t m{};
    if (!decode_exact(rbuf, m)) {
        bus_.count(Rejection::Malformed);
        return;
    }
    if (m.source_id != bridge_source_id_) {  // authenticated, but not the bridge of this run
        bus_.count(Rejection::ForeignSource);
        return;
    }
    if (bridge_config_seen_) {
        // A bridge that announces itself while the plant has lost it, or has just
        // restarted it, is a new session: its sequence numbers start again from 0.
        // (Other repeats are the handshake's, timing-dependent and not logged.)
        if (!bridge_lost_ && !process_down("bridge_process") && Clock::now() >= excused_until_) return;
        bus_.record(channel, utime_of(std::max<int64_t>(current_step_, 0)), rbuf);
        if (static_cast<uint64_t>(m.scenario_hash) != scenario_.hash()) {
            bus_.count(Rejection::ForeignSource);
            std::cerr << "detune plant: a bridge with a different scenario announced itself; ignored\n";
            return;
        }
        command_seq_.reset();
        status_seq_.reset();
        return;
    }
    bridge_config_seen_ = true;
    bridge_hash_ = static_cast<uint64_t>(m.scenario_hash);
    bus_.record(channel, utime_of(0), rbuf);
}

void PlantNode::on_serial_traffic(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    detune::pil_serial_t m{};
    // A length beyond its array is as malformed as a message that does not decode.
    const bool decoded = decode_exact(rbuf, m) && m.to_target_length >= 0 &&
                         static_cast<size_t>(m.to_target_length) <= sizeof m.to_target && m.from_target_length >= 0 &&
                         static_cast<size_t>(m.from_target_length) <= sizeof m.from_target;
    bus_.record(channel, decoded ? m.utime : utime_of(std::max<int64_t>(current_step_, 0)), rbuf);
    if (!decoded || m.source_id != bridge_source_id_)
        bus_.count(decoded ? Rejection::ForeignSource : Rejection::Malformed);
}

void PlantNode::on_status(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    detune::status_t m{};
    const bool decoded = decode_exact(rbuf, m);
    bus_.record(channel, decoded ? m.utime : utime_of(std::max<int64_t>(current_step_, 0)), rbuf);
    if (!decoded || m.source_id != bridge_source_id_) {
        bus_.count(decoded ? Rejection::ForeignSource : Rejection::Malformed);
        return;
    }
    const int64_t previous = status_seq_.last();
    if (!status_seq_.accept(m.seq)) {
        bus_.count(Rejection::Sequence);
        return;
    }
    if (previous >= 0 && m.seq > previous + 1) summary_.lost_messages += m.seq - previous - 1;
    bridge_rejections_ = rejections_of(m);
    fault_watch_.on_status(static_cast<double>(m.utime) * 1e-6, m);
    // A watchdog status repeats an old cycle's figures: nothing new for the summary.
    if (alarm::raised(m.alarms, alarm::kPlantSilent)) return;
    if (m.mode == 1) accumulator_.on_activation(static_cast<double>(m.utime) * 1e-6);
    // The status answers the current step (lockstep), whose truth was just published.
    const double estimate = mse_estimate_ == "ekf"          ? m.omega_e_ekf
                            : mse_estimate_ == "aranovskii" ? m.omega_e_aranovskii
                                                            : m.omega_e_estimate;
    accumulator_.on_estimate(static_cast<double>(m.utime) * 1e-6, estimate, last_truth_.omega_e);
}

void PlantNode::on_command(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    detune::command_t m{};
    const bool decoded = decode_exact(rbuf, m);
    bus_.record(channel, decoded ? m.utime : utime_of(std::max<int64_t>(current_step_, 0)), rbuf);
    if (process_down("plant_process")) return;  // a dead plant executes nothing (logged by the SIL, not an error)
    // Only a well-formed, authenticated command from our bridge, in sequence, answering
    // this step's tick (lockstep; the first answer only) with finite set-points is applied.
    const std::optional<Rejection> refused = refusal_of(decoded, m);
    if (refused) {
        bus_.count(*refused);
        return;
    }
    const int64_t previous = command_seq_.last();
    if (!command_seq_.accept(m.seq)) {
        bus_.count(Rejection::Sequence);
        return;
    }
    if (previous >= 0 && m.seq > previous + 1) summary_.lost_messages += m.seq - previous - 1;
    if (nmea_commands_) {
        take_nmea_setpoints(m.step);  // the set-points as the bridge sent them over 61162-450
    } else {
        applied_.actuators.shaft_speed_setpoint = m.shaft_speed_setpoint;
        applied_.actuators.rudder_angle_setpoint = m.rudder_angle_setpoint;
    }
    applied_.generalised_force = m.command_mode == 1;
    applied_.surge_force = m.surge_force;
    applied_.yaw_moment = m.yaw_moment;
    command_for_step_ = realtime_ || m.step == current_step_;
    last_command_time_ = static_cast<double>(utime_of(std::max<int64_t>(current_step_, 0))) * 1e-6;
    fault_watch_.on_command(m, last_truth_.shaft_speed, last_truth_.rudder_angle);
}

// sensors.interface = "nmea450": BRIDGE_CMD{step} is the lockstep answer; the actuators take
// the set-points from the bridge's HTC and $PDTN,SSP of that cycle (each held until the next
// one accepted from the bridge's SFI). A bridge marker that does not come is said once.
void PlantNode::take_nmea_setpoints(int64_t step) {
    if (!nmea_commands_->take_step(step, utime_of(std::max<int64_t>(current_step_, 0)), command_timeout_) &&
        !nmea_commands_late_) {
        nmea_commands_late_ = true;
        std::cerr << "detune plant: step " << step << ": the bridge's 61162-450 commands did not end with its "
                  << "$PDTN,TCK within run.command_timeout; the set-points hold\n";
    }
    const auto& sp = nmea_commands_->setpoints();
    if (sp.shaft_speed) applied_.actuators.shaft_speed_setpoint = *sp.shaft_speed;
    if (sp.rudder_angle) applied_.actuators.rudder_angle_setpoint = *sp.rudder_angle;
}

// Why a decoded command is not applied (nullopt: it may be, if its sequence number is in order).
std::optional<Rejection> PlantNode::refusal_of(bool decoded, const detune::command_t& m) const {
    if (!decoded) return Rejection::Malformed;
    if (m.source_id != bridge_source_id_) return Rejection::ForeignSource;
    const bool finite = std::isfinite(m.shaft_speed_setpoint) && std::isfinite(m.rudder_angle_setpoint) &&
                        std::isfinite(m.surge_force) && std::isfinite(m.yaw_moment);
    const bool mode = m.command_mode == 0 || (m.command_mode == 1 && sim_->supports_generalised_force());
    if (!finite || !mode) return Rejection::InvalidValue;
    const bool this_tick = m.step == current_step_ && !command_for_step_;
    if (!realtime_ && !this_tick && !late_but_welcome(m.step)) return Rejection::WrongStep;
    return std::nullopt;
}

// The bridge's own refusals, as its latest status reports them.
RejectionCounts PlantNode::rejections_of(const detune::status_t& m) {
    RejectionCounts r;
    for (int i = 0; i < kRejectionReasons; ++i) r.by_reason[static_cast<size_t>(i)] = m.rejected_by_reason[i];
    return r;
}

// While the bridge is lost nothing waits for anyone: a command for an earlier
// step (a restarted bridge's first answers can miss their step's short wall
// window) is the latest there is and is applied, as in real time -- in order,
// by its sequence number. Back in lockstep only an answer to this step counts.
bool PlantNode::late_but_welcome(int64_t step) const {
    return bridge_lost_ && step >= 0 && step < current_step_;
}

void PlantNode::handshake() {
    const auto config = make_run_config(scenario_, kPlantSourceId, 0, 0);
    bus_.publish(channel::kRunConfig, config);  // logged once
    const auto deadline = Clock::now() + std::chrono::duration<double>(command_timeout_);
    auto next_hello = Clock::now() + std::chrono::milliseconds(500);
    while (!bridge_config_seen_) {
        if (Clock::now() > deadline)
            throw std::runtime_error(
                "no bridge answered on RUN_CONFIG within run.command_timeout = " + std::to_string(command_timeout_) +
                " s (is `detune bridge` running on the same LCM URL?)");
        bus_.lcm().handleTimeout(50);
        if (!bridge_config_seen_ && Clock::now() > next_hello) {
            // Repeat the hello for a bridge that subscribed late, without logging the repeat.
            bus_.publish_unlogged(channel::kRunConfig, config);
            next_hello = Clock::now() + std::chrono::milliseconds(500);
        }
    }
    if (bridge_hash_ != scenario_.hash())
        throw std::runtime_error("the bridge runs a different scenario (RUN_CONFIG hash " +
                                 std::to_string(bridge_hash_) + ", plant " + std::to_string(scenario_.hash()) +
                                 "): start both nodes with the same file and --set overrides");
}

void PlantNode::publish_step(int64_t step, bool bridge_cycle, bool last) {
    const int64_t utime = utime_of(step);
    const auto k = sim_->kinematics();
    const double time = static_cast<double>(step) * dt_;
    // Every sensor message passes the fault injector (a no-op without [[faults]]).
    auto send = [&](SensorChannel c, const char* name, const auto& message) {
        faults_.submit(c, time, FaultInjector::Outgoing{name, utime, Bus::encode(message)});
    };
    // A dead plant publishes nothing; the ship it simulates sails on all the same.
    const bool plant_silent = process_down("plant_process");
    sensors_->sample_due(step, k, [&](auto reading) {
        if (plant_silent) return;
        using R = std::decay_t<decltype(reading)>;
        if (!faults_.apply(time, reading)) return;  // dropout: the sensor says nothing
        if constexpr (std::is_same_v<R, plant::MruReading>) {
            send(kMruChannel, channel::kMru,
                 detune::mru_t{utime, seq_sensor_[kMruChannel]++, reading.roll, reading.pitch, reading.heave,
                               reading.roll_rate, reading.pitch_rate, reading.yaw_rate});
        } else if constexpr (std::is_same_v<R, plant::GyroReading>) {
            send(kGyroChannel, channel::kGyro, detune::gyro_t{utime, seq_sensor_[kGyroChannel]++, reading.heading});
        } else if constexpr (std::is_same_v<R, plant::SpeedLogReading>) {
            send(kSpeedLogChannel, channel::kSpeedLog,
                 detune::speedlog_t{utime, seq_sensor_[kSpeedLogChannel]++, reading.speed});
        } else if constexpr (std::is_same_v<R, plant::GnssReading>) {
            send(kGnssChannel, channel::kGnss,
                 detune::gnss_t{utime, seq_sensor_[kGnssChannel]++, reading.north, reading.east, reading.sog,
                                reading.cog});
        } else if constexpr (std::is_same_v<R, plant::ShaftReading>) {
            send(kShaftChannel, channel::kShaft,
                 detune::shaft_t{utime, seq_sensor_[kShaftChannel]++, reading.shaft_speed});
        } else if constexpr (std::is_same_v<R, plant::RudderReading>) {
            send(kRudderChannel, channel::kRudder,
                 detune::rudder_t{utime, seq_sensor_[kRudderChannel]++, reading.angle});
        }
    });
    for (const auto& m : faults_.due(time)) {
        if (plant_silent) continue;
        if (nmea_)
            nmea_->send(m.channel, m.utime, m.bytes);  // as 61162-450 datagrams instead
        else
            bus_.publish_raw(m.channel, m.utime, m.bytes);
    }
    // The command the actuators execute over the coming step (actuator faults applied).
    actuators_without_bridge(time);
    faults_.apply(time, k, effective_.actuators);

    const PlantTruth t = sim_->truth();
    last_truth_ = t;
    detune::truth_t truth{};
    truth.utime = utime;
    truth.seq = seq_truth_++;
    truth.step = step;
    for (int i = 0; i < 6; ++i) {
        truth.eta[i] = t.eta[i];
        truth.nu[i] = t.nu[i];
    }
    truth.shaft_speed = t.shaft_speed;
    truth.rudder_angle = t.rudder_angle;
    truth.omega_e = t.omega_e;
    truth.omega_0 = t.omega_0;
    truth.omega_phi = t.omega_phi;
    truth.wave_phase = t.wave_phase;
    truth.wave_elevation = t.wave_elevation;
    truth.roll_moment = t.roll_moment;
    for (int i = 0; i < 6; ++i) truth.k[i] = t.k[i];
    truth.shaft_setpoint = effective_.actuators.shaft_speed_setpoint;
    truth.rudder_setpoint = effective_.actuators.rudder_angle_setpoint;
    if (!plant_silent) bus_.publish(channel::kTruth, truth);
    accumulator_.on_truth(static_cast<double>(step) * dt_, t.eta[3], t.omega_e / t.omega_phi, t.nu[0]);
    fault_watch_.on_truth(time, t.eta[3], applied_.actuators);

    if (plant_silent) return;
    if (nmea_ && (bridge_cycle || last)) nmea_->end_step(step, utime);  // the lockstep marker (docs/nmea.md)
    detune::tick_t tick{utime, seq_tick_++, step, bridge_cycle, last};
    bus_.publish(channel::kTick, tick);
}

// The actuators' own rule when commands stop coming (docs/faults.md): hold the
// last command for plant.command_hold_s, then the safe state (to_safe_state).
void PlantNode::actuators_without_bridge(double t) {
    effective_ = applied_;
    const bool safe = t - last_command_time_ > command_hold_ + 1e-9;
    if (safe && !safe_state_) {
        std::cerr << "detune plant: t = " << t << " s: no command for " << t - last_command_time_
                  << " s; actuators to their safe state (rudder midships, shaft held)\n";
        fault_watch_.on_safe_state(t);
    }
    safe_state_ = safe;
    if (safe) to_safe_state(effective_);
}

bool PlantNode::wait_for_command(int64_t step) {
    current_step_ = step;
    command_for_step_ = false;
    const auto deadline = Clock::now() + std::chrono::duration<double>(command_timeout_);
    while (!command_for_step_) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
        if (left <= 0) return false;
        bus_.lcm().handleTimeout(static_cast<int>(std::min<int64_t>(left, 100)));
    }
    return true;
}

void PlantNode::run() {
    const auto wall_start = Clock::now();
    handshake();
    const auto schedule_start = Clock::now();  // real time: step 0 is due when the handshake is done
    for (int64_t step = 0; step <= steps_; ++step) {
        if (const int sig = stop_requested()) end_early(std::string("interrupted by ") + signal_name(sig));
        if (!summary_.complete) break;
        const bool last = step == steps_;
        const bool cycle = step % decimation_ == 0 || last;
        const double time = static_cast<double>(step) * dt_;
        current_step_ = step;
        process_faults(time);
        if (realtime_) {
            const double speed = scenario_.real("run.speed_factor");
            const auto due = schedule_start + std::chrono::duration<double>(time / speed);
            // Take everything waiting even when behind schedule: a socket left
            // unread overflows and UDP drops what the log should have.
            while (bus_.lcm().handleTimeout(0) > 0) {
            }
            wait_until(due, false);
            watch_realtime_lag(std::chrono::duration<double>(Clock::now() - due).count(), time);
            publish_step(step, false, last);
            // Real time does not wait for commands; a bridge two cycles late is missing.
            if (cycle && time - last_command_time_ > 2.0 * static_cast<double>(decimation_) * dt_) detect_bridge_loss();
        } else if (process_down("plant_process")) {
            publish_step(step, cycle, last);  // publishes nothing: the plant is down
            pace(false);
        } else if (bridge_lost_) {
            // Nobody answers: run on at the wall pace of run.speed_factor (a restarted
            // bridge needs real time to come up), taking a command whenever one comes.
            command_for_step_ = false;
            publish_step(step, cycle, last);
            pace(cycle);
            if (cycle && command_for_step_) {
                bridge_lost_ = false;
                consecutive_missed_ = 0;
                std::cerr << "detune plant: t = " << time << " s: the bridge answers again; back in lockstep\n";
            } else if (cycle) {
                on_missed(step);
            }
        } else {
            publish_step(step, cycle, last);
            if (cycle && !wait_for_command(step)) {
                std::cerr << "detune plant: step " << step << " (t = " << time << " s): no BRIDGE_CMD within "
                          << command_timeout_ << " s; the plant runs on at wall pace until the bridge answers\n";
                bridge_lost_ = true;
                pace_due_ = Clock::now();
                on_missed(step);
            } else if (cycle) {
                consecutive_missed_ = 0;
            }
        }
        if (!last) {
            // The set-points are those fixed when the step was published; the generalised
            // forces are the latest command's (one that came in during this step acts at
            // once), in the safe state if the actuators are in theirs.
            PlantCommand c = applied_;
            if (safe_state_) to_safe_state(c);
            c.actuators = effective_.actuators;
            sim_->step(c, dt_);
        }
        summary_.steps = step;
    }
    if (realtime_) bus_.lcm().handleTimeout(200);  // let the last status/command in
    wall_time_ = std::chrono::duration<double>(Clock::now() - wall_start).count();
}

// Lockstep without a partner (bridge lost, plant down): one plant step per
// plant.dt / run.speed_factor of wall time, handling what arrives meanwhile;
// until_command: stop early once this step's command is in.
void PlantNode::pace(bool until_command) {
    if (pace_due_ < Clock::now() - std::chrono::seconds(1)) pace_due_ = Clock::now();  // do not race to catch up
    pace_due_ += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(step_wall_));
    // What is already waiting is handled whatever the clock says (over memq: all
    // of the bridge's answer, so a run in one process does not depend on the load).
    while (!(until_command && command_for_step_) && bus_.lcm().handleTimeout(0) > 0) {
    }
    wait_until(pace_due_, until_command);
}

// Handle what arrives until the wall clock reaches `due` (until_command: or this
// step's command is in), in polls of 1 to 20 ms; between polls a bridge in this
// process may run its watchdog (BridgeProcess::idle, a no-op for a child process).
template <class TimePoint>
void PlantNode::wait_until(TimePoint due, bool until_command) {
    while (Clock::now() < due && !(until_command && command_for_step_)) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(due - Clock::now()).count();
        bus_.lcm().handleTimeout(static_cast<int>(std::max<int64_t>(1, std::min<int64_t>(left, 20))));
        if (bridge_process_) bridge_process_->idle();
    }
}

// Is the process of `channel` (bridge_process, plant_process) down by an injected fault?
bool PlantNode::process_down(const char* channel) const {
    return fault_watch_.down(channel);
}

// Real time: how far behind its schedule the plant publishes. A machine that cannot
// hold run.speed_factor is said once, on the console, and by realtime_lag_s.
void PlantNode::watch_realtime_lag(double lag, double t) {
    summary_.realtime_lag_s = std::max(summary_.realtime_lag_s, lag);
    // Two plant steps of wall time, but at least 0.1 s: the scheduler's jitter is no lag.
    const double tolerated = std::max(2.0 * step_wall_, 0.1);
    if (lag <= tolerated || lag_warned_) return;
    lag_warned_ = true;
    std::cerr << "detune plant: WARNING: t = " << t << " s: " << lag * 1e3 << " ms behind real time x "
              << scenario_.real("run.speed_factor")
              << ": this machine does not hold run.speed_factor; messages may be lost (summary: realtime_lag_s, "
                 "lost_messages)\n";
}

// The run ends before run.duration: what was done so far is reported as such.
void PlantNode::end_early(const std::string& reason) {
    if (!summary_.complete) return;
    summary_.complete = false;
    summary_.incomplete_reason = reason + " at t = " + std::to_string(static_cast<double>(current_step_) * dt_) + " s";
    std::cerr << "detune plant: " << summary_.incomplete_reason << "; the run ends incomplete\n";
}

// A bridge cycle without a command. Counted always; towards the give-up rule
// only when no injected fault has the bridge down (or just restarted).
void PlantNode::on_missed(int64_t step) {
    ++summary_.missed_commands;
    detect_bridge_loss();
    if (process_down("bridge_process") || Clock::now() < excused_until_) return;
    ++consecutive_missed_;
    if (max_missed_ > 0 && consecutive_missed_ >= max_missed_)
        end_early("the bridge stopped answering (" + std::to_string(consecutive_missed_) +
                  " bridge cycles in a row without a command, run.max_missed_commands; last step " +
                  std::to_string(step) + ")");
}

// The plant notices that the bridge is gone: an injected bridge kill is detected.
void PlantNode::detect_bridge_loss() {
    fault_watch_.on_bridge_loss();
}

// Injected process faults, at plant time t: take the bridge down / bring it back
// (through the BridgeProcess `detune sim` gave us), or silence this plant.
void PlantNode::process_faults(double t) {
    for (const auto& change : fault_watch_.process_transitions(t)) {
        const bool bridge = change.spec->channel == "bridge_process";
        if (change.down) {
            std::cerr << "detune plant: t = " << t << " s: injected fault: " << change.spec->channel << " killed\n";
            if (bridge)
                bridge_process_->kill();
            else
                pace_due_ = Clock::now();
        } else {
            std::cerr << "detune plant: t = " << t << " s: injected fault over: " << change.spec->channel
                      << " restarted\n";
            if (bridge) {
                bridge_process_->restart();
                // The new bridge needs real time to come up and announce itself.
                excused_until_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                    std::chrono::duration<double>(command_timeout_));
            }
        }
    }
}

RunSummary PlantNode::summary() const {
    RunSummary s = summary_;
    s.faults = fault_watch_.reports();
    accumulator_.finish(s);
    s.plant_rejections = bus_.rejections();
    s.bridge_rejections = bridge_rejections_;
    s.wall_time_s = wall_time_;
    if (bus_.log()) {
        s.messages_logged = bus_.log()->events();
        s.log_file = bus_.log()->path();
    }
    return s;
}

}  // namespace detune::sil
