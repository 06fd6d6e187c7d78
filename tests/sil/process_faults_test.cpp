// Process faults and LCM robustness (docs/faults.md), in one process over memq:
// a killed and restarted bridge (the plant holds the last command, then its
// safe state; the new bridge rejoins the lockstep without a set-point jump), a
// silent plant (the bridge's watchdog raises PLANT_SILENT within a second), and
// both adapters refusing and counting malformed, foreign and out-of-order messages.
#include "nodes/bridge_node.hpp"
#include "nodes/channels.hpp"
#include "nodes/plant_node.hpp"
#include "nodes/run_config.hpp"
#include "nodes/status_alarms.hpp"
#include "nodes/runner.hpp"
#include "nodes/transport.hpp"
#include "sil_test_util.hpp"

#include "detune/bridge.h"

#include <detune/command_t.hpp>
#include <detune/gyro_t.hpp>
#include <detune/mru_t.hpp>
#include <detune/run_config_t.hpp>
#include <detune/status_t.hpp>
#include <detune/tick_t.hpp>
#include <detune/truth_t.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

using namespace detune::sil;
using namespace siltest;

namespace {
constexpr double kDeg = 180.0 / M_PI;

// Run a scenario with one fault in this process; its log is out_path(name).
RunSummary run_one_fault(const std::string& toml, const std::string& name,
                         const std::vector<std::string>& overrides = {}) {
    const RunSummary r = run_in_process(Scenario::parse(toml, name + ".toml", overrides), out_path(name));
    REQUIRE(r.faults.size() == 1);
    return r;
}

// The fault tests' ship, its bridge killed at 150 s for 20 s; a command 1 s late is missing,
// and the plant runs on at 20 times real time without it.
const std::string kBridgeKill = kFaultBase + R"(
[[faults]]
channel = "bridge_process"
kind = "kill"
start = 150.0
duration = 20.0
)";
// Without its checkpoint: the restart from the measured actuators and speed is what is tested here
// (the resume from a checkpoint is checkpoint_test.cpp's).
const std::vector<std::string> kBridgeKillRun{"run.command_timeout=1.0", "run.speed_factor=20.0",
                                              "bridge.checkpoint_period=0"};
}  // namespace

TEST_CASE(
    "process faults: a killed bridge - the plant holds, then its safe state, and the restart rejoins without a jump") {
    const RunSummary r = run_one_fault(kBridgeKill, "bridge-kill", kBridgeKillRun);
    const FaultReport& f = r.faults[0];
    CHECK(r.steps == 6000);  // the run went on to its end: the plant kept stepping without the bridge

    // Detected by the plant when the first command after the kill is run.command_timeout = 1 s late
    // (0.5 s of slack: a loaded machine may schedule the plant late; 2 ms early: the wait
    // counts whole milliseconds).
    CHECK(f.detected);
    CHECK(*f.detection_delay_s >= 1.0 - 0.002);
    CHECK(*f.detection_delay_s <= 1.5);
    // Bridge cycles without a command: 150.0 s to 169.9 s at 10 Hz. The restarted bridge answers
    // at once, at 170.0 s: every channel it starts from is due at a whole second.
    CHECK(r.missed_commands == 200);
    // The last command answered step 2998 (149.9 s); held for plant.command_hold_s = 5 s, the
    // actuators go to their safe state at the first step more than 5 s later: 154.95 s.
    REQUIRE(f.safe_state_at_s);
    CHECK(*f.safe_state_at_s == Approx(154.95).margin(1e-6));

    const Log log = read_log(out_path("bridge-kill"));
    const detune::command_t* last = nullptr;  // the dead bridge's last command
    for (const auto& c : log.commands)
        if (seconds(c.utime) < 150.0) last = &c;
    REQUIRE(last);
    CHECK(last->step == 2998);
    for (const auto& t : log.truth) {  // truth carries the set-points the actuators execute
        const double time = seconds(t.utime);
        if (time < 150.0 || time >= 170.0) continue;
        // Held exactly: the shaft all along, the rudder until the safe state, then midships.
        CHECK(t.shaft_setpoint == last->shaft_speed_setpoint);
        CHECK(t.rudder_setpoint == (time < 154.95 - 1e-6 ? last->rudder_angle_setpoint : 0.0));
    }

    // The restarted bridge: in lockstep again well within the grace of run.command_timeout.
    REQUIRE(f.rejoined_after_s);
    CHECK(*f.rejoined_after_s < 1.0);
    // Its first command starts where the actuators are: within the tachometer's noise (3 sigma of
    // 0.005 rev/s) plus one rate step (0.005 rev/s), the indicator's half quantum (0.05 deg) plus one
    // rate step (0.23 deg).
    CHECK(*f.first_shaft_offset <= 0.015 + 0.005);
    CHECK(*f.first_rudder_offset_deg <= 0.05 + 0.23);
    // And no command after it jumps: the firmware's rate limits are exact in discrete time,
    // shaft 0.05 rev/s^2 and rudder 2.3 deg/s over the 0.1 s bridge cycle. Checked on the logged
    // commands; the summary's largest steps must be exactly those of the log.
    std::vector<const detune::command_t*> after;
    for (const auto& c : log.commands)
        if (seconds(c.utime) >= 170.0) after.push_back(&c);
    REQUIRE(after.size() == 1301);   // 170.0 s to 300.0 s at 10 Hz, none missed
    CHECK(after.front()->seq == 0);  // a new bridge numbers from 0, and the plant applied it
    double max_shaft_step = 0.0, max_rudder_step_deg = 0.0;
    for (size_t i = 1; i < after.size(); ++i) {
        CHECK(after[i]->seq == after[i - 1]->seq + 1);  // in order, none lost
        const double shaft_step = std::fabs(after[i]->shaft_speed_setpoint - after[i - 1]->shaft_speed_setpoint);
        const double rudder_step_deg =
            std::fabs(after[i]->rudder_angle_setpoint - after[i - 1]->rudder_angle_setpoint) * kDeg;
        CHECK(shaft_step <= 0.05 * 0.1 * (1 + 1e-9));
        CHECK(rudder_step_deg <= 2.3 * 0.1 * (1 + 1e-9));
        max_shaft_step = std::max(max_shaft_step, shaft_step);
        max_rudder_step_deg = std::max(max_rudder_step_deg, rudder_step_deg);
    }
    CHECK(*f.max_shaft_step == max_shaft_step);
    CHECK(*f.max_rudder_step_deg == max_rudder_step_deg);

    // The speed set-point starts from the measured speed, not the nominal 7.44 m/s: the ramp had
    // slowed the ship (activation at 104 s, 0.008 m/s^2) before the kill.
    const detune::truth_t* at_restart = nullptr;
    for (const auto& t : log.truth)
        if (t.step == 3400) at_restart = &t;
    REQUIRE(at_restart);
    std::vector<const detune::status_t*> status_after;
    for (const auto& st : log.status)
        if (seconds(st.utime) >= 170.0) status_after.push_back(&st);
    REQUIRE(!status_after.empty());
    CHECK(7.44 - at_restart->nu[0] > 0.2);  // the case the test is about: far from nominal
    // Within the speed log's noise (3 sigma of 0.05 m/s) and its 0.01 m/s quantum of the true speed.
    CHECK(std::fabs(status_after.front()->speed_setpoint - at_restart->nu[0]) <= 0.15 + 0.01);
    for (size_t i = 1; i < status_after.size(); ++i)  // bridge.max_acceleration = 0.02 m/s^2 over 0.1 s
        CHECK(std::fabs(status_after[i]->speed_setpoint - status_after[i - 1]->speed_setpoint) <=
              0.02 * 0.1 * (1 + 1e-9));
}

TEST_CASE("process faults: a silent plant - the bridge raises PLANT_SILENT within one second") {
    const RunSummary r = run_one_fault(R"(
[run]
duration = 100.0
transport = "memq"
command_timeout = 5.0
[[faults]]
channel = "plant_process"
kind = "kill"
start = 50.0
duration = 2.0
)",
                                       "plant-kill");
    const FaultReport& f = r.faults[0];
    CHECK(r.steps == 2000);
    CHECK(r.missed_commands == 0);  // the bridge waited for the plant and answered its return
    // bridge.plant_timeout = 0.5 s of wall time, checked every 20 ms or less (the plant's pace).
    CHECK(f.detected);
    CHECK(*f.detection_delay_s >= 0.5);
    CHECK(*f.detection_delay_s < 1.0);
    CHECK(!f.safe_state_at_s);  // 2 s without commands: inside plant.command_hold_s = 5 s

    const Log log = read_log(out_path("plant-kill"));
    int silent = 0;
    for (const auto& st : log.status) {
        if (!alarm::raised(st.alarms, alarm::kPlantSilent)) continue;
        ++silent;
        CHECK(st.step == -1);             // answers no tick
        CHECK(seconds(st.utime) < 50.0);  // the last plant time the bridge knew
    }
    // One status per 0.1 s bridge period over the 2 s outage after the 0.5 s timeout: 15,
    // +-3 for the wall clock's jitter.
    CHECK(silent >= 12);
    CHECK(silent <= 18);
    for (const auto& t : log.truth) CHECK((seconds(t.utime) < 50.0 - 1e-9 || seconds(t.utime) >= 52.0 - 1e-9));
}

TEST_CASE("process faults: specs are checked") {
    auto error_of = [](const std::string& text) -> std::string {
        try {
            const Scenario s = Scenario::parse(text, "p.toml");
            auto lcm = open_lcm("memq://");
            Bus bus(*lcm, nullptr, generate_run_key());
            PlantNode plant(s, bus);  // no BridgeProcess, as `detune plant`
        } catch (const ScenarioError& e) {
            return e.what();
        }
        return "";
    };
    CHECK(error_of("[[faults]]\nchannel = \"plant_process\"\nkind = \"kill\"\nstart = 5\n")
              .find("p.toml:1:1: a plant_process kill needs duration > 0") != std::string::npos);
    CHECK(error_of("[[faults]]\nchannel = \"bridge_process\"\nkind = \"stuck\"\nstart = 5\n")
              .find("not a fault of bridge_process (allowed: kill)") != std::string::npos);
    CHECK(error_of("[[faults]]\nchannel = \"bridge_process\"\nkind = \"kill\"\nstart = 5\n")
              .find("a bridge_process fault needs `detune sim`") != std::string::npos);
    // One process is down once at a time: overlapping kills on one channel are refused, naming both.
    auto kill = [](const char* channel, double start, double duration) {
        return "[[faults]]\nchannel = \"" + std::string(channel) +
               "\"\nkind = \"kill\"\nstart = " + std::to_string(start) + "\nduration = " + std::to_string(duration) +
               "\n";
    };
    CHECK(error_of(kill("bridge_process", 100, 20) + kill("bridge_process", 110, 20))
              .find("p.toml:6:1: the bridge_process kill at 110.0 s for 20.0 s overlaps (or meets) the "
                    "bridge_process kill at 100.0 s for 20.0 s (p.toml:1:1)") != std::string::npos);
    CHECK(error_of(kill("bridge_process", 100, 0) + kill("bridge_process", 200, 5))
              .find("the bridge_process kill at 200.0 s for 5.0 s overlaps (or meets) the bridge_process kill at "
                    "100.0 s to the end") != std::string::npos);
    CHECK(error_of(kill("plant_process", 10, 2) + kill("plant_process", 12, 2))
              .find("the plant_process kill at 12.0 s for 2.0 s overlaps (or meets) the plant_process kill at "
                    "10.0 s for 2.0 s") != std::string::npos);
    // Apart in time, or on the two channels: accepted (the bridge kill then needs `detune sim`).
    CHECK(error_of(kill("plant_process", 10, 2) + kill("plant_process", 13, 2)).empty());
    CHECK(error_of(kill("plant_process", 10, 2) + kill("bridge_process", 10, 2))
              .find("a bridge_process fault needs `detune sim`") != std::string::npos);
    CHECK(error_of("[run]\nmode = \"realtime\"\nspeed_factor = 0.1\n")
              .find("'bridge.plant_timeout' = 0.5 s is shorter than two plant steps") != std::string::npos);
}

namespace {
// A scripted bridge for the plant's adapter: on each bridge-cycle tick it sends
// bad commands (unless !send_bad), then the good one (shaft 1.0 rev/s); after
// `answers` ticks it falls silent.
struct ScriptedBridge {
    Bus& bus;  // with the run's key: everything it sends is authenticated
    const Scenario& scenario;
    bool send_bad = true;
    int answers = 1 << 30;
    int64_t seq = 10;
    void attach() {
        siltest::listen<detune::run_config_t>(bus, channel::kRunConfig, [this](const detune::run_config_t& m) {
            if (m.source_id == kPlantSourceId) bus.publish(channel::kRunConfig, make_run_config(scenario, 7, 0, 0));
        });
        siltest::listen<detune::tick_t>(bus, channel::kTick, [this](const detune::tick_t& t) { on_tick(t); });
    }
    detune::command_t command(int64_t step, int64_t s, double shaft) const {
        detune::command_t c{};
        c.utime = step * 50000;
        c.seq = s;
        c.step = step;
        c.source_id = 7;
        c.shaft_speed_setpoint = shaft;
        return c;
    }
    void on_tick(const detune::tick_t& t) {
        if (!t.bridge_cycle && !t.last) return;
        if (answers-- <= 0) return;
        const int64_t k = t.step;
        if (!send_bad) {
            bus.publish(channel::kCommand, command(k, ++seq, 1.0));
            return;
        }
        const double bad = 2.4;  // never to be applied
        const std::vector<uint8_t> bytes = Bus::encode(command(k, seq + 1, bad));
        // (a) wrong fingerprint: a status on the command channel.
        detune::status_t st{};
        st.source_id = 7;
        bus.publish(channel::kCommand, st);
        // (b) truncated, (c) oversized by 8 bytes.
        bus.publish_raw(channel::kCommand, 0, std::vector<uint8_t>(bytes.begin(), bytes.end() - 8));
        std::vector<uint8_t> longer = bytes;
        longer.resize(bytes.size() + 8, 0);
        bus.publish_raw(channel::kCommand, 0, longer);
        // (d) a foreign source id.
        auto foreign = command(k, seq + 1, bad);
        foreign.source_id = 99;
        bus.publish(channel::kCommand, foreign);
        // (e) out of order: older than the last applied.
        if (k > 0) bus.publish(channel::kCommand, command(k, seq - 1, bad));
        seq += 1;
        bus.publish(channel::kCommand, command(k, seq, 1.0));
        // (f) a second answer to the same tick, in sequence: lockstep takes the first only.
        if (k > 0) bus.publish(channel::kCommand, command(k, ++seq, bad));
    }
};
}  // namespace

TEST_CASE("LCM robustness: the plant refuses and counts malformed, foreign and out-of-order commands") {
    const Scenario s = Scenario::parse("[run]\nduration = 1.0\ntransport = \"memq\"\n", "robust.toml");
    auto lcm = open_lcm("memq://");
    const RunKey key = generate_run_key();
    Bus bus(*lcm, nullptr, key);
    ScriptedBridge bridge{bus, s};
    bridge.attach();
    const std::string path = out_path("robust");
    const RunSummary r = run_plant_node(s, *lcm, path, key);
    CHECK(r.missed_commands == 0);
    // 11 bridge cycles (0.0 ... 1.0 s): 4 bad commands each (3 malformed, 1 foreign), and from the
    // second on one out of order and one second answer to the tick -- but the last tick's second
    // answer comes after the good one, when the plant has stopped listening: 9 of those.
    CHECK(r.plant_rejections.total() == 11 * 4 + 10 + 9);
    CHECK(r.plant_rejections[Rejection::Malformed] == 11 * 3);
    CHECK(r.plant_rejections[Rejection::ForeignSource] == 11);
    CHECK(r.plant_rejections[Rejection::Sequence] == 10);
    CHECK(r.plant_rejections[Rejection::WrongStep] == 9);
    CHECK(r.foreign_messages() == 0);  // all of it authenticated: refused, but of this run
    const Log log = read_log(path);
    REQUIRE(log.truth.size() == 21);
    // From the first command on (step 0's truth is published before it) only the good ones run.
    for (size_t i = 1; i < log.truth.size(); ++i) CHECK(log.truth[i].shaft_setpoint == 1.0);
}

TEST_CASE("LCM robustness: the bridge refuses and counts oversized, foreign-type and foreign-source messages") {
    const Scenario scenario = Scenario::parse("[run]\ntransport = \"memq\"\n", "test.toml");
    siltest::LoneBridge lone(scenario);
    auto& [lcm, key, bus, bridge, plant] = lone;
    auto drain = [&] { lone.drain(); };
    const detune::mru_t mru{0, 0, 0.01, 0.0, 0.0, 0.0, 0.0, 0.0};
    std::vector<uint8_t> bytes(static_cast<size_t>(mru.getEncodedSize()) + 8, 0);  // 8 bytes too many
    mru.encode(bytes.data(), 0, mru.getEncodedSize());
    plant.publish_raw(channel::kMru, 0, bytes);
    const detune::gyro_t gyro{0, 0, 0.1};
    plant.publish(channel::kMru, gyro);  // a gyro_t where an mru_t belongs: wrong fingerprint
    plant.publish(channel::kRunConfig,
                  make_run_config(scenario, 42, 0, 0));  // neither the plant (1) nor this bridge (7)
    drain();
    CHECK(bridge.rejected_messages() == 3);
    CHECK(bridge.rejections()[Rejection::Malformed] == 2);
    CHECK(bridge.rejections()[Rejection::ForeignSource] == 1);
    // Its own announcement, looped back, is no error.
    bus.publish(channel::kRunConfig, make_run_config(scenario, 7, 0, 0));
    drain();
    CHECK(bridge.rejected_messages() == 3);
}

TEST_CASE("process faults: a bridge that dies unannounced - the plant gives up after run.max_missed_commands") {
    auto run = [](const std::string& extra, RunSummary* out) -> std::string {
        const Scenario s = Scenario::parse(
            "[run]\nduration = 10.0\ntransport = \"memq\"\ncommand_timeout = 0.3\nspeed_factor = 20.0\n" + extra,
            "dies.toml");
        auto lcm = open_lcm("memq://");
        const RunKey key = generate_run_key();
        Bus bus(*lcm, nullptr, key);
        ScriptedBridge bridge{bus, s};
        bridge.send_bad = false;
        bridge.answers = 5;  // 0.0 ... 0.4 s, then nothing
        bridge.attach();
        *out = run_plant_node(s, *lcm, out_path("dies"), key);
        return out->incomplete_reason;
    };
    RunSummary r;
    // Default 3: the first miss after 0.3 s of waiting, two more cycles at wall pace; the run
    // ends there, incomplete, with its summary and a closed log all the same.
    CHECK(run("", &r).find("3 bridge cycles in a row without a command, run.max_missed_commands; last step 14") !=
          std::string::npos);
    CHECK_FALSE(r.complete);
    CHECK(r.steps == 14);
    // 0 = never give up: the plant runs to the end; 101 bridge cycles (0.0 ... 10.0 s), 5 answered.
    CHECK(run("max_missed_commands = 0\n", &r).empty());
    CHECK(r.complete);
    CHECK(r.steps == 200);
    CHECK(r.missed_commands == 96);
}
