// `detune replay`: the bridge re-run from a log reproduces every recorded
// status and command bit for bit; a what-if configuration is reported at its
// first differing field.
#include "log/event_log.hpp"
#include "nodes/channels.hpp"
#include "nodes/replay.hpp"
#include "sil_test_util.hpp"

#include <fstream>
#include <iterator>
#include <string>

using namespace detune::sil;
using siltest::scenario_path;

namespace {
std::string out_path(const std::string& name) {
    return siltest::out_path("replay-" + name);
}
std::string bytes_of(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}
}  // namespace

TEST_CASE("replay of every shipped scenario's log reproduces it bit for bit") {
    for (const char* name : {"default", "ch6-s1", "ch6-s2", "ch6-s3", "ch8-ekf", "ch9-constant-speed", "ch9-speed-ramp",
                             "ch9-switching"}) {
        const bool chapter6 = std::string(name).rfind("ch9", 0) != 0 && std::string(name) != "ch8-ekf";
        for (const char* detuning : {"ramp", "none"}) {
            if (!chapter6 && std::string(detuning) == "ramp") continue;  // observer cases run without detuning
            INFO(name << " detuning " << detuning);
            const std::string log = out_path(std::string(name) + "-" + detuning);
            const auto summary = run_in_process(
                Scenario::load(scenario_path(name), {"run.transport=memq", std::string("bridge.detuning=") + detuning}),
                log);
            ReplayOptions o;
            o.log_path = log;
            o.compare = true;
            o.out_path = log + ".replayed";
            const ReplayResult r = replay(o);
            CHECK(r.identical);
            CHECK(r.first_divergence.empty());
            // One status and one command per 10 Hz bridge cycle, both ends included.
            const int64_t cycles = std::llround(summary.duration_s * 10.0) + 1;
            CHECK(r.recorded_outputs == 2 * cycles);
            CHECK(r.compared == r.recorded_outputs);
            CHECK(r.unmatched_replayed == 0);
            // The re-written log (recorded inputs + replayed outputs) is the original, byte for byte.
            CHECK(bytes_of(o.out_path) == bytes_of(log));
            CHECK(summary.messages_logged > 0);
        }
    }
}

TEST_CASE("a what-if configuration diverges and names the first differing field") {
    const std::string log = out_path("whatif");
    run_in_process(Scenario::load(scenario_path("ch6-s3"), {"run.transport=memq", "run.duration=100"}), log);
    ReplayOptions o;
    o.log_path = log;
    o.compare = true;
    o.overrides = {"bridge.ramp.rate=-2e-4"};
    const ReplayResult r = replay(o);
    CHECK_FALSE(r.identical);
    // The first cycle after t1 = 55 s asks for a different omega_e: at 55.1 s (the ramp's first step).
    CHECK(r.first_divergence.find("t = 55.100 s") != std::string::npos);
    CHECK(r.first_divergence.find("field omega_e_desired") != std::string::npos);
}

TEST_CASE("a what-if replay's output log carries the what-if configuration and replays as it") {
    const std::string log = out_path("whatif-out");
    run_in_process(Scenario::load(scenario_path("ch6-s3"), {"run.transport=memq", "run.duration=100"}), log);
    ReplayOptions what_if;
    what_if.log_path = log;
    what_if.overrides = {"bridge.ramp.rate=-2e-4"};
    what_if.out_path = log + ".what-if";
    const ReplayResult first = replay(what_if);
    REQUIRE(first.replayed_outputs == 2 * 1001);  // 10 Hz over 100 s, both ends
    // Its bridge RUN_CONFIG is the what-if's, so replaying it reproduces the what-if's
    // outputs bit for bit (with the recorded RUN_CONFIG it diverged at t = 55.1 s).
    ReplayOptions again;
    again.log_path = what_if.out_path;
    again.compare = true;
    const ReplayResult second = replay(again);
    CHECK(second.identical);
    CHECK(second.first_divergence.empty());
    CHECK(second.compared == first.replayed_outputs);
    CHECK(second.note.empty());
}

TEST_CASE("replay refuses a file that is not an event log, naming its first bytes") {
    const std::string path = out_path("not-a-log");
    { std::ofstream(path) << "not an LCM log, just text"; }
    ReplayOptions o;
    o.log_path = path;
    const ReplayResult r = replay(o);
    CHECK(r.refused);
    CHECK(r.input_events == 0);
    // "not " is 0x6e6f7420: not LCM's sync word.
    CHECK(r.log_problem == path +
                               ": damaged at event #0, byte offset 0, t = 0.000 s: not a well-formed event: sync word "
                               "0x6e6f7420, expected 0xeda1da01");
}

TEST_CASE("replay refuses a sound log without a bridge configuration") {
    const std::string path = out_path("not-a-run");
    {
        EventLog log(path);
        const std::string payload = "truth";
        log.write(channel::kTruth, 0, payload.data(), static_cast<int32_t>(payload.size()));
        log.close();
    }
    ReplayOptions o;
    o.log_path = path;
    CHECK_THROWS_WITH(replay(o), path + ": the log has no RUN_CONFIG from a bridge (is it a Detune run log?)");
}
