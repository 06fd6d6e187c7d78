#include "bridge_node.hpp"

#include "nodes/bridge_params.hpp"
#include "nodes/channels.hpp"
#include "pil/target_core.hpp"
#include "nodes/run_config.hpp"
#include "nodes/status_alarms.hpp"
#include "nodes/stop_request.hpp"
#include "log/output_file.hpp"
#include "scenario/real_text.hpp"

#include <detune/command_t.hpp>
#include <detune/pil_serial_t.hpp>
#include <detune/run_config_t.hpp>
#include <detune/status_t.hpp>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iterator>
#include <sstream>
#include <cmath>
#include <cstring>
#include <iostream>
#include <thread>

namespace detune::sil {
namespace {

using Clock = std::chrono::steady_clock;

double wall_seconds() {
    return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

// The bus's alarm table is the firmware's, bit for bit (and the SIL's own bits are not the firmware's).
#define DETUNE_CHECK_FIRMWARE_ALARM(constant, token, bit) \
    static_assert(alarm::constant == DTN_ALARM_##token,   \
                  "sil/nodes/status_alarms.hpp: " #token " is not the firmware's");
DETUNE_FIRMWARE_ALARMS(DETUNE_CHECK_FIRMWARE_ALARM)
#undef DETUNE_CHECK_FIRMWARE_ALARM

// The channel table's sensor order is the firmware's, and status_t has one entry per input.
constexpr bool same(int sil, int firmware) {
    return sil == firmware;
}
static_assert(same(kSensorChannels, DTN_INPUT_COUNT) && same(kMruChannel, DTN_INPUT_MRU) &&
                  same(kGyroChannel, DTN_INPUT_GYRO) && same(kSpeedLogChannel, DTN_INPUT_SPEEDLOG) &&
                  same(kGnssChannel, DTN_INPUT_GNSS) && same(kShaftChannel, DTN_INPUT_SHAFT) &&
                  same(kRudderChannel, DTN_INPUT_RUDDER),
              "sil/nodes/channels.hpp: the sensor order is not the firmware's");
static_assert(sizeof(detune::status_t::consumed_seq) / sizeof(int64_t) == kBridgeInputChannels &&
                  sizeof(detune::status_t::input_faults) / sizeof(int32_t) == kSensorChannels,
              "status_t's per-channel arrays do not match the channel table");

void stamp(dtn_sample_header_t& h, int64_t utime) {
    h.utime_us = utime;
    h.valid = true;
    h.fresh = true;
}

// The longest stale timeout of the channels a (re)started bridge starts from.
double start_wait_of(const dtn_bridge_params_t& p) {
    double wait = 0.0;
    for (int c : {DTN_INPUT_SHAFT, DTN_INPUT_RUDDER, DTN_INPUT_SPEEDLOG, DTN_INPUT_GNSS})
        wait = std::max(wait, static_cast<double>(p.inputs.channel[c].timeout));
    return wait;
}

// bridge.checkpoint_period = 0 gives params init refuses: the core then keeps no checkpoint.
dtn_checkpoint_params_t checkpoint_params_of(const BridgeConfiguration& s) {
    dtn_checkpoint_params_t p;
    dtn_checkpoint_default_params(&p);
    p.period = s.real("bridge.checkpoint_period");
    p.max_age = s.real("bridge.checkpoint_max_age");
    return p;
}

std::vector<uint8_t> read_whole_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

BridgeNode::BridgeNode(const Scenario& scenario, Bus& bus, std::string checkpoint_path, Datagrams datagrams,
                       uint16_t nmea450_port_base)
    : scenario_(scenario),
      bus_(bus),
      configuration_(scenario),
      params_(bridge_params_from(configuration_)),
      start_wait_(start_wait_of(params_)),
      source_id_(static_cast<int32_t>(scenario.integer("bridge.source_id"))),
      realtime_(scenario.string("run.mode") == "realtime"),
      plant_timeout_(scenario.real("bridge.plant_timeout")),
      checkpoint_path_(scenario.real("bridge.checkpoint_period") > 0.0 ? std::move(checkpoint_path) : std::string()) {
    auto core = std::make_unique<InProcessBridgeCore>(params_, checkpoint_params_of(configuration_),
                                                      fnv1a64(scenario.effective_toml()));
    if (core->init_status() != DTN_OK)
        throw ScenarioError(scenario.source() + ": " +
                            describe_bridge_refusal(configuration_, params_, core->refused(), core->init_status()));
    core_ = std::move(core);
    // The host core above has checked the parameters (its refusal names them best); a serial
    // target is told the same ones.
    pil::refuse_unsupported(scenario);
    if (scenario.string("bridge.target") != "host") {
        auto serial = pil::make_serial_target(scenario, params_);
        serial_ = serial.get();
        core_ = std::move(serial);
    }
    std::memset(&inputs_, 0, sizeof inputs_);
    if (scenario.string("sensors.interface") == "nmea450") {  // the sensors as 61162-450 datagrams (docs/nmea.md)
        if (realtime_)
            throw ScenarioError(scenario.source() + ": sensors.interface = \"nmea450\" runs in lockstep only");
        if (params_.command_mode != DTN_COMMAND_ACTUATORS)
            throw ScenarioError(scenario.source() +
                                ": sensors.interface = \"nmea450\" commands set-points (HTC, "
                                "$PDTN,SSP): bridge.command = \"generalised_force\" needs sensors.interface = \"lcm\"");
        nmea_ = std::make_unique<nmea450::SensorListener>(
            scenario, datagrams == Datagrams::FromGroups, [this](Rejection r) { bus_.count(r); }, nmea450_port_base);
        // A replayed bridge commands nobody: its commands are compared on BRIDGE_CMD.
        if (datagrams == Datagrams::FromGroups)
            nmea_commands_ = std::make_unique<nmea450::CommandGateway>(scenario, nmea450_port_base,
                                                                       static_cast<double>(params_.heading.delta_max));
    } else {
        for (const char* c :
             {channel::kMru, channel::kGyro, channel::kSpeedLog, channel::kGnss, channel::kShaft, channel::kRudder})
            subscriptions_.push_back(bus_.subscribe(c, &BridgeNode::on_sensor, this));
    }
    subscriptions_.push_back(bus_.subscribe(channel::kTick, &BridgeNode::on_tick, this));
    subscriptions_.push_back(bus_.subscribe(channel::kRunConfig, &BridgeNode::on_run_config, this));
    announce();
}

BridgeNode::~BridgeNode() {
    for (auto* s : subscriptions_) bus_.unsubscribe(s);
}

bool BridgeNode::push_datagram(nmea450::Group group, std::string datagram) {
    if (!nmea_) return false;
    nmea_->push(group, std::move(datagram));
    return true;
}

void BridgeNode::announce() {
    // Every announcement of one configuration is the same message (utime 0, seq 0),
    // so whichever copy the plant logs, the log is the same.
    bus_.publish(channel::kRunConfig, make_run_config(scenario_, source_id_, 0, 0));
}

void BridgeNode::on_run_config(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    detune::run_config_t m{};
    if (!decode_exact(rbuf, m)) {
        bus_.count(Rejection::Malformed);
        return;
    }
    if (m.source_id != kPlantSourceId) {  // authenticated, but not the plant: not a node of this run
        bus_.count(Rejection::ForeignSource);
        return;
    }
    plant_seen_ = true;
    heard_from_plant();
    announce();  // answer the plant's hello with the configuration we run
}

// Decode one sensor message; one that does not decode exactly, with a negative
// time, or whose sequence number the channel's gate refuses (duplicate, reordered,
// implausible jump) is refused and counted.
template <class Message, class Fill>
void BridgeNode::take(const lcm::ReceiveBuffer* rbuf, int index, dtn_sample_header_t& header, Fill&& fill) {
    Message m{};
    if (!decode_exact(rbuf, m)) return bus_.count(Rejection::Malformed);
    if (m.utime < 0) return bus_.count(Rejection::InvalidValue);
    if (!gates_[index].accept(m.seq)) return bus_.count(Rejection::Sequence);
    // In real time the sensors alone drive the bridge: it needs no tick and no RUN_CONFIG.
    plant_seen_ = true;
    heard_from_plant();
    if (first_input_utime_ < 0) first_input_utime_ = m.utime;
    latest_utime_ = std::max(latest_utime_, m.utime);
    stamp(header, m.utime);
    fill(m);
}

void BridgeNode::on_sensor(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    if (channel == channel::kMru) {
        take<detune::mru_t>(rbuf, kMruChannel, inputs_.mru.h, [&](const detune::mru_t& m) {
            auto& s = inputs_.mru;
            s.roll = m.roll;
            s.pitch = m.pitch;
            s.heave = m.heave;
            s.roll_rate = m.roll_rate;
            s.pitch_rate = m.pitch_rate;
            s.yaw_rate = m.yaw_rate;
        });
    } else if (channel == channel::kGyro) {
        take<detune::gyro_t>(rbuf, kGyroChannel, inputs_.gyro.h,
                             [&](const detune::gyro_t& m) { inputs_.gyro.heading = m.heading; });
    } else if (channel == channel::kSpeedLog) {
        take<detune::speedlog_t>(rbuf, kSpeedLogChannel, inputs_.speedlog.h,
                                 [&](const detune::speedlog_t& m) { inputs_.speedlog.speed = m.speed; });
    } else if (channel == channel::kGnss) {
        take<detune::gnss_t>(rbuf, kGnssChannel, inputs_.gnss.h, [&](const detune::gnss_t& m) {
            auto& s = inputs_.gnss;
            s.north = m.north;
            s.east = m.east;
            s.sog = m.sog;
            s.cog = m.cog;
        });
    } else if (channel == channel::kShaft) {
        take<detune::shaft_t>(rbuf, kShaftChannel, inputs_.shaft.h,
                              [&](const detune::shaft_t& m) { inputs_.shaft.shaft_speed = m.shaft_speed; });
    } else if (channel == channel::kRudder) {
        take<detune::rudder_t>(rbuf, kRudderChannel, inputs_.rudder.h,
                               [&](const detune::rudder_t& m) { inputs_.rudder.angle = m.angle; });
    }
}

void BridgeNode::on_tick(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    detune::tick_t m{};
    if (!decode_exact(rbuf, m)) return bus_.count(Rejection::Malformed);
    if (m.utime < 0) return bus_.count(Rejection::InvalidValue);
    if (!gates_[kTickInput].accept(m.seq)) return bus_.count(Rejection::Sequence);
    plant_seen_ = true;
    heard_from_plant();
    latest_utime_ = std::max(latest_utime_, m.utime);
    if (first_tick_step_ < 0) first_tick_step_ = m.step;
    if (first_input_utime_ < 0) first_input_utime_ = m.utime;
    if (nmea_ && (m.bridge_cycle || m.last))
        nmea_->take_step(m.step, m.utime, inputs_, scenario_.real("run.command_timeout"));
    if (!realtime_ && (m.bridge_cycle || m.last) && (ready_to_start() || m.last)) cycle(m.utime, m.step);
    if (m.last) finished_ = true;
}

// Before the first cycle: a bridge restarted in the run resumes from its checkpoint
// (the first bridge of a run finds none: the run removed it). One line says what
// became of a checkpoint that was there.
void BridgeNode::resume_from_checkpoint(int64_t utime) {
    if (checkpoint_path_.empty()) return;
    double age = 0.0;
    const char* bad_field = nullptr;
    const auto outcome = core_->resume(read_whole_file(checkpoint_path_), utime, age, bad_field);
    checkpoint_outcome_ = outcome;
    if (outcome == DTN_CHECKPOINT_NONE) return;
    std::ostringstream line;
    line << "detune bridge: checkpoint " << checkpoint_path_ << " (written " << age
         << " s before t = " << static_cast<double>(utime) * 1e-6 << " s): ";
    if (outcome == DTN_CHECKPOINT_RESTORED)
        line << "resumed from it";
    else
        line << "refused, " << dtn_checkpoint_outcome_name(outcome)
             << (outcome == DTN_CHECKPOINT_STALE
                     ? " (bridge.checkpoint_max_age = " + real_text(scenario_.real("bridge.checkpoint_max_age")) + " s)"
                     : std::string())
             << (outcome == DTN_CHECKPOINT_BAD_CONTENT && bad_field != nullptr ? " (" + std::string(bad_field) + ")"
                                                                               : std::string())
             << "; starting fresh";
    std::cerr << line.str() << "\n";
}

// After a cycle: the record, when one is due, written whole or not at all (.partial, then
// renamed). A failed write is said once; the bridge detunes on without its checkpoint.
void BridgeNode::keep_checkpoint(int64_t utime) {
    if (checkpoint_path_.empty()) return;
    const std::vector<uint8_t> record = core_->checkpoint(utime);
    if (record.empty()) return;
    try {
        OutputFile file(checkpoint_path_);
        file.write(record.data(), record.size());
        file.commit();
    } catch (const std::exception& e) {
        if (!checkpoint_write_failed_) std::cerr << "detune bridge: checkpoint not written: " << e.what() << "\n";
        checkpoint_write_failed_ = true;
    }
}

void BridgeNode::cycle(int64_t utime, int64_t step) {
    inputs_.utime_us = utime;
    if (cycles_ == 0) resume_from_checkpoint(utime);
    dtn_bridge_command_t command{};
    dtn_bridge_status_t status{};
    if (serial_ != nullptr && cycles_ == 0) publish_serial_traffic(0, -1);  // the start-up exchange
    const dtn_status_t rc = core_->step(inputs_, command, status);
    if (serial_ != nullptr) publish_serial_traffic(utime, step);
    keep_checkpoint(utime);
    for (dtn_sample_header_t* h :
         {&inputs_.mru.h, &inputs_.gyro.h, &inputs_.speedlog.h, &inputs_.gnss.h, &inputs_.shaft.h, &inputs_.rudder.h})
        h->fresh = false;
    ++cycles_;

    detune::status_t s{};
    s.utime = utime;
    s.seq = seq_status_++;
    s.step = step;
    s.source_id = source_id_;
    s.mode = static_cast<int8_t>(status.mode);
    s.alarms = static_cast<int32_t>(status.alarms | (checkpoint_refused() ? alarm::kCheckpointRefused : 0u));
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
    for (int i = 0; i < kSensorChannels; ++i) {
        s.input_faults[i] = static_cast<int32_t>(status.input_faults[i]);
        s.input_fault_count[i] = static_cast<int32_t>(status.input_fault_count[i]);
    }
    report_inputs(s);
    // 61162-450: the set-points as the actuators take them, before the lockstep answer on LCM.
    if (nmea_commands_) nmea_commands_->send(command, status, step, utime);
    bus_.publish(channel::kStatus, s);
    last_status_ = s;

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
    // In lockstep the plant's silence counts from our answer: it waits for it, however long the
    // cycle took (a target on a serial line under load can take more than bridge.plant_timeout).
    // In real time the bridge cycles on its own timer: only the plant's messages count.
    if (!realtime_) last_activity_ = wall_seconds();
}

// The serial line's traffic of the last exchange (PIL_SERIAL), before the cycle's status, so
// that the log shows what the target read and wrote for it.
void BridgeNode::publish_serial_traffic(int64_t utime, int64_t step) {
    const pil::SerialTraffic& t = serial_->traffic();
    auto message = std::make_unique<detune::pil_serial_t>();  // 18 kB: not on the stack
    detune::pil_serial_t& m = *message;
    m.utime = utime;
    m.seq = seq_serial_++;
    m.step = step;
    m.source_id = source_id_;
    m.cycle = t.cycle;
    pil::put_lines(t.to_target, m.to_target, sizeof m.to_target, m.to_target_length, "to_target");
    pil::put_lines(t.from_target, m.from_target, sizeof m.from_target, m.from_target_length, "from_target");
    m.step_instructions = t.step_instructions;
    m.cycle_instructions = t.cycle_instructions;
    bus_.publish(channel::kPilSerial, m);
}

// What the status says of the inputs: the last sequence number taken per channel
// (replay feeds exactly those) and the refusals so far, by reason.
void BridgeNode::report_inputs(detune::status_t& s) const {
    for (int i = 0; i < kBridgeInputChannels; ++i) s.consumed_seq[i] = gates_[i].last();
    const RejectionCounts& r = bus_.rejections();
    for (int i = 0; i < kRejectionReasons; ++i) s.rejected_by_reason[i] = r.by_reason[static_cast<size_t>(i)];
    s.rejected_messages = r.total();
}

// Before its first cycle: does the bridge hold what it starts from?
// At step 0 the ship is where the scenario put it, the condition init assumes.
bool BridgeNode::ready_to_start() const {
    if (cycles_ > 0 || first_tick_step_ == 0) return true;
    auto sampled = [&](int index) { return gates_[index].started(); };
    const bool speed = sampled(kSpeedLogChannel) || sampled(kGnssChannel);
    if (sampled(kShaftChannel) && sampled(kRudderChannel) && speed) return true;
    return first_input_utime_ >= 0 && static_cast<double>(latest_utime_ - first_input_utime_) * 1e-6 >= start_wait_;
}

void BridgeNode::heard_from_plant() {
    const double now = wall_seconds();
    if (plant_silent_)
        std::cerr << "detune bridge: the plant is back after " << now - last_activity_ << " s of silence\n";
    plant_silent_ = false;
    last_activity_ = now;
}

// The plant watchdog, on the wall clock (in lockstep the bridge's only clock is
// the plant's tick, which is what has stopped). After bridge.plant_timeout of
// silence: PLANT_SILENT, and a status with it at the bridge rate (the last
// cycle's status, step -1) -- but no command: there is nothing new to command,
// the last one stands and the actuators' own hold rule takes over. Returns
// true once the silence has lasted run.command_timeout: time to give up.
bool BridgeNode::watchdog() {
    if (!plant_seen_ || finished_) return false;
    const double now = wall_seconds();
    const double silence = now - last_activity_;
    if (silence <= plant_timeout_) return false;
    if (!plant_silent_) {
        plant_silent_ = true;
        last_silent_status_ = now - params_.dt;  // the alarm goes out now
        std::cerr << "detune bridge: ALARM: nothing from the plant for " << silence << " s (PLANT_SILENT)\n";
    }
    if (now - last_silent_status_ >= params_.dt) {
        last_silent_status_ = now;
        detune::status_t s = last_status_;
        s.utime = latest_utime_;
        s.seq = seq_status_++;
        s.step = -1;
        s.source_id = source_id_;
        s.alarms = static_cast<int32_t>(static_cast<uint32_t>(s.alarms) | alarm::kPlantSilent);
        report_inputs(s);
        bus_.publish(channel::kStatus, s);
    }
    return silence > scenario_.real("run.command_timeout");
}

int BridgeNode::run_lockstep() {
    while (!finished_) {
        if (const int sig = stop_requested()) return 128 + sig;  // asked to stop: no more cycles
        bus_.lcm().handleTimeout(20);                            // the watchdog's resolution: 20 ms
        if (watchdog()) {
            std::cerr << "detune bridge: the plant has been silent for run.command_timeout; giving up\n";
            return 3;
        }
    }
    return 0;
}

int BridgeNode::run_realtime() {
    const double period = params_.dt / scenario_.real("run.speed_factor");
    auto next = Clock::now();
    while (!finished_) {
        if (const int sig = stop_requested()) return 128 + sig;
        next += std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period));
        while (Clock::now() < next && !finished_) {
            const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(next - Clock::now()).count();
            bus_.lcm().handleTimeout(static_cast<int>(std::max<int64_t>(1, left)));
        }
        // A silent plant gives nothing new to cycle on (its time has stopped).
        if (watchdog()) {
            std::cerr << "detune bridge: the plant has been silent for run.command_timeout; giving up\n";
            return 3;
        }
        if (plant_seen_ && !finished_ && !plant_silent_ && ready_to_start()) cycle(latest_utime_, -1);
    }
    return 0;
}

}  // namespace detune::sil
