// A bridge restarted mid-detuning resumes from its checkpoint (docs/faults.md,
// "Bridge restart: the checkpoint"), in one process over memq: Chapter 6
// scenario 3 (reduced plant, the ramp from 55 s for 144 s), the bridge killed at
// 100 s -- 45 s into the ramp, the law still slowing the ship -- and started
// again; with the checkpoint, without it (bridge.checkpoint_period = 0), and with
// one too old to trust.
#include "nodes/runner.hpp"
#include "nodes/status_alarms.hpp"
#include "sil_test_util.hpp"

#include "detune/checkpoint.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

using namespace detune::sil;
using namespace siltest;

namespace {

constexpr double kDeg = 180.0 / M_PI;

// ch6-s3 for 200 s, its bridge killed at 100 s for `down` s of plant time; a command 1 s
// late is missing, and the plant runs on at 20 times real time without one.
RunSummary run_restart(const std::string& name, double down, std::vector<std::string> overrides = {}) {
    overrides.insert(overrides.end(), {"run.duration=200.0", "run.command_timeout=1.0", "run.speed_factor=20.0"});
    const std::string toml =
        "[[faults]]\nchannel = \"bridge_process\"\nkind = \"kill\"\nstart = 100.0\nduration = " + std::to_string(down) +
        "\n";
    std::ifstream base(std::string(DETUNE_SCENARIO_DIR) + "/ch6-s3.toml");
    const std::string text((std::istreambuf_iterator<char>(base)), std::istreambuf_iterator<char>());
    overrides.push_back("run.transport=memq");
    return run_in_process(Scenario::parse(text + toml, name + ".toml", overrides), out_path(name));
}

// The statuses of the bridge's cycles (the watchdog's repeats, step -1, left out).
std::vector<detune::status_t> cycles_of(const Log& log) {
    std::vector<detune::status_t> out;
    for (const auto& s : log.status)
        if (s.step >= 0) out.push_back(s);
    return out;
}

// Plant times at which the statuses go from MONITOR to ACTIVE, across bridges: a bridge that
// resumes active from its first cycle is no activation.
std::vector<double> activations(const std::vector<detune::status_t>& st) {
    std::vector<double> t;
    for (size_t i = 1; i < st.size(); ++i)
        if (st[i].mode == 1 && st[i - 1].mode == 0) t.push_back(seconds(st[i].utime));
    return t;
}

// The activation times, each to the microsecond of the log's utime.
void check_activations(const std::vector<detune::status_t>& st, const std::vector<double>& expected) {
    const auto t = activations(st);
    REQUIRE(t.size() == expected.size());
    for (size_t i = 0; i < t.size(); ++i) CHECK(t[i] == Approx(expected[i]).margin(1e-6));
}

struct AcrossRestart {
    detune::status_t before, after;  // the last status of the killed bridge, the first of the new one
};
AcrossRestart across(const std::vector<detune::status_t>& st, double restart) {
    AcrossRestart a{};
    for (const auto& s : st) {
        if (seconds(s.utime) < 100.0) a.before = s;
        if (seconds(s.utime) >= restart) {
            a.after = s;
            break;
        }
    }
    return a;
}

}  // namespace

TEST_CASE("checkpoint: a bridge killed mid-detuning resumes the ramp from its checkpoint, no new activation") {
    const RunSummary r = run_restart("checkpoint-resume", 20.0);
    CHECK(r.steps == 4000);
    const auto st = cycles_of(read_log(out_path("checkpoint-resume")));
    // The new bridge answered at once, at 120.0 s (every channel it starts from is due at a whole second).
    const AcrossRestart a = across(st, 120.0);
    REQUIRE(seconds(a.after.utime) == Approx(120.0).margin(1e-9));
    CHECK(a.after.seq == 0);  // a new bridge
    // Active from its first cycle, with the original activation time, and one activation in the run.
    CHECK(a.after.mode == 1);
    CHECK(a.after.activation_time == 55.0);
    CHECK_FALSE(alarm::raised(a.after.alarms, alarm::kCheckpointRefused));
    check_activations(st, {55.0});
    for (const auto& s : st)
        if (seconds(s.utime) >= 55.0) {
            CHECK(s.mode == 1);
            CHECK(s.activation_time == 55.0);
        }
    // The commanded speed goes on from where it was: the record is the one written at 99.0 s
    // (every second of bridge time), the last status at 99.9 s, and the ramp had not moved while
    // the bridge was down (it counts its own cycles): the set-point steps back by what the ramp
    // did in 99.0-99.9 s and goes on from 99.1 s: 0.8 s x 0.016 m/s^2 (eps / k_w of (6.12)) =
    // 0.0128 m/s. Bound: one checkpoint period of the ramp, 1 s x 0.016 m/s^2.
    const double speed_jump = a.after.speed_setpoint - a.before.speed_setpoint;
    INFO("speed set-point " << a.before.speed_setpoint << " -> " << a.after.speed_setpoint << " m/s, heading "
                            << a.before.heading_setpoint * kDeg << " -> " << a.after.heading_setpoint * kDeg << " deg");
    CHECK(speed_jump == Approx(0.0128).margin(1e-4));  // 1e-4: the ramp's rate is 0.0160 to 3 digits
    CHECK(std::fabs(speed_jump) <= 1.0 * 0.016);
    // The heading set-point (the reference model, primed at the measured heading; the ramp does not
    // turn) within the gyro's noise: 3 sigma of its 0.1 deg plus its 0.1 deg quantum.
    CHECK(std::fabs(a.after.heading_setpoint - a.before.heading_setpoint) * kDeg <= 0.3 + 0.1);
    // The record is beside the log, and it is a whole one.
    CHECK(std::filesystem::file_size(bridge_checkpoint_path(out_path("checkpoint-resume"))) == DTN_CHECKPOINT_SIZE);
}

TEST_CASE(
    "checkpoint: without it (bridge.checkpoint_period = 0) the restarted bridge drops the detuning and activates "
    "again") {
    const RunSummary r = run_restart("checkpoint-off", 20.0, {"bridge.checkpoint_period=0"});
    CHECK(r.steps == 4000);
    const auto st = cycles_of(read_log(out_path("checkpoint-off")));
    const AcrossRestart a = across(st, 120.0);
    REQUIRE(seconds(a.after.utime) == Approx(120.0).margin(1e-9));
    // The old behaviour: the new bridge is in MONITOR, steering back to the mission speed (into the
    // resonance) until its own clock reaches activate_time = 55 s, at 175 s of plant time: a second
    // activation, 120 s after the first.
    CHECK(a.before.mode == 1);
    CHECK(a.after.mode == 0);
    CHECK(a.after.activation_time < 0.0);
    check_activations(st, {55.0, 175.0});
    double highest = 0.0;  // the speed set-point climbs back towards the mission's 6.67 m/s
    for (const auto& s : st)
        if (seconds(s.utime) >= 120.0 && seconds(s.utime) < 175.0) highest = std::max(highest, s.speed_setpoint);
    CHECK(highest - a.before.speed_setpoint > 0.5);
    CHECK_FALSE(std::filesystem::exists(bridge_checkpoint_path(out_path("checkpoint-off"))));
}

TEST_CASE(
    "checkpoint: one older than bridge.checkpoint_max_age is refused, said in the status, and the bridge starts "
    "fresh") {
    // Down 70 s: the record of 99.0 s is 71 s old at 170 s, over the 60 s default.
    const RunSummary r = run_restart("checkpoint-stale", 70.0);
    const auto st = cycles_of(read_log(out_path("checkpoint-stale")));
    const AcrossRestart a = across(st, 170.0);
    REQUIRE(seconds(a.after.utime) == Approx(170.0).margin(1e-9));
    CHECK(a.after.mode == 0);
    CHECK(alarm::raised(a.after.alarms, alarm::kCheckpointRefused));
    CHECK_FALSE(alarm::raised(a.before.alarms, alarm::kCheckpointRefused));
    // The same run with a longer max_age resumes.
    const RunSummary r2 = run_restart("checkpoint-stale-accepted", 70.0, {"bridge.checkpoint_max_age=80"});
    const AcrossRestart b = across(cycles_of(read_log(out_path("checkpoint-stale-accepted"))), 170.0);
    CHECK(b.after.mode == 1);
    CHECK(b.after.activation_time == 55.0);
    CHECK_FALSE(alarm::raised(b.after.alarms, alarm::kCheckpointRefused));
    CHECK(r.steps == 4000);
    CHECK(r2.steps == 4000);
}
