// [[faults]] in a scenario: parsed and validated like every other key,
// injected by the plant node, detected (or not) by the bridge, and reported in
// the summary. A faulty run still repeats exactly and replays bit for bit.
#include "nodes/replay.hpp"
#include "sil_test_util.hpp"

#include <string>

using namespace detune::sil;

using siltest::kFaultBase;

namespace {
std::string error_of(const std::string& faults) {
    try {
        Scenario::parse(kFaultBase + faults, "f.toml");
    } catch (const ScenarioError& e) {
        return e.what();
    }
    return "";
}
const FaultReport& report(const RunSummary& s, const std::string& channel) {
    for (const auto& f : s.faults)
        if (f.channel == channel) return f;
    FAIL("no report for " << channel);
    return s.faults.front();
}
}  // namespace

TEST_CASE("fault specs are validated with the file position") {
    CHECK(error_of("[[faults]]\nchannel = \"mru\"\nkind = \"melt\"\nstart = 1\n").find("f.toml:11") !=
          std::string::npos);
    CHECK(error_of("[[faults]]\nchannel = \"mru\"\nkind = \"melt\"\nstart = 1\n").find("not a fault of mru") !=
          std::string::npos);
    CHECK(error_of("[[faults]]\nchannel = \"radar\"\nkind = \"dropout\"\nstart = 1\n").find("is not one of") !=
          std::string::npos);
    CHECK(error_of("[[faults]]\nchannel = \"mru\"\nkind = \"dropout\"\n").find("needs channel, kind and start") !=
          std::string::npos);
    CHECK(error_of("[[faults]]\nchannel = \"mru\"\nkind = \"dropout\"\nstart = -1\n").find("must be >= 0") !=
          std::string::npos);
    CHECK(error_of("[[faults]]\nchannel = \"gyro\"\nkind = \"delay\"\nstart = 1\n").find("needs magnitude > 0") !=
          std::string::npos);
    CHECK(error_of("[[faults]]\nchannel = \"mru\"\nkind = \"dropout\"\nstart = 1\nsize = 2\n")
              .find("unknown key 'faults.size'") != std::string::npos);
    // A bridge commanding surge force and yaw moment does not use the set-points an actuator
    // fault acts on: refused. Sensor faults still act.
    auto gf_error_of = [](const std::string& faults) {
        try {
            Scenario::parse(kFaultBase + faults, "f.toml", {"plant.model=6dof", "bridge.command=generalised_force"});
        } catch (const ScenarioError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    CHECK(gf_error_of("[[faults]]\nchannel = \"rudder_gear\"\nkind = \"stuck\"\nstart = 1\n")
              .find("f.toml: a rudder_gear fault acts on the rudder set-point, which bridge.command = "
                    "\"generalised_force\" does not use") != std::string::npos);
    CHECK(gf_error_of("[[faults]]\nchannel = \"propulsion\"\nkind = \"limit\"\nstart = 1\nmagnitude = 1\n")
              .find("f.toml: a propulsion fault acts on the shaft speed set-point") != std::string::npos);
    CHECK(gf_error_of("[[faults]]\nchannel = \"mru\"\nkind = \"dropout\"\nstart = 1\n").empty());
}

TEST_CASE("injected faults are detected in the documented times and reported") {
    const Scenario s = Scenario::parse(kFaultBase + R"(
[[faults]]
channel = "mru"
kind = "dropout"
start = 150.0
duration = 30.0
[[faults]]
channel = "speedlog"
kind = "freeze"
start = 50.0
duration = 60.0
[[faults]]
channel = "gyro"
kind = "reorder"
start = 220.0
duration = 5.0
[[faults]]
channel = "gnss"
kind = "delay"
start = 240.0
duration = 20.0
magnitude = 5.0
[[faults]]
channel = "propulsion"
kind = "limit"
start = 200.0
duration = 100.0
magnitude = 1.0
)",
                                       "f.toml");
    const std::string log = siltest::out_path("faults");
    const RunSummary r = run_in_process(s, log);
    REQUIRE(r.faults.size() == 5);
    CHECK(r.missed_commands == 0);
    // docs/faults.md: MRU stale after 0.5 s (the last sample is at 149.95 s; the
    // bridge checks every 0.1 s), speed log frozen after 20 s of identical values.
    CHECK(report(r, "mru").detected);
    CHECK(*report(r, "mru").detection_delay_s == Approx(0.5).margin(0.1 + 1e-9));
    CHECK(report(r, "speedlog").detected);
    CHECK(*report(r, "speedlog").detection_delay_s == Approx(20.0).margin(0.5 + 1e-9));
    // Swapped gyro messages: the adapter refuses the older one of each pair.
    CHECK(report(r, "gyro").detected);
    CHECK(*report(r, "gyro").detection_delay_s < 0.3);
    // GNSS messages 5 s late: nothing new for longer than the 3 s timeout, counted
    // from the last sample before the fault (239 s at 1 Hz): stale at 242.1 s.
    CHECK(report(r, "gnss").detected);
    CHECK(*report(r, "gnss").detection_delay_s == Approx(2.1).margin(1e-6));
    // Shaft limited to 1 rev/s against ~2 commanded: the real shaft falls as 1 + 1.03 e^(-t/20)
    // while the bridge's model of (7.53) follows the command, so they part by 0.15 rev/s after
    // -20 ln(1 - 0.15/1.03) = 3.2 s (later if the commanded speed moves), then 30 s of mismatch.
    CHECK(report(r, "propulsion").detected);
    CHECK(*report(r, "propulsion").detection_delay_s >= 33.0);
    CHECK(*report(r, "propulsion").detection_delay_s <= 40.0);
    for (const auto& f : r.faults) {
        CHECK(f.max_abs_roll_deg_after <= r.max_abs_roll_deg + 1e-9);
        CHECK(f.max_shaft_excursion <= 2.5);              // never outside the shaft range
        CHECK(f.max_rudder_excursion_deg <= 2.0 * 35.0);  // never outside +-35 deg
    }
    // The faulty run replays bit for bit: the faults are in the log, not in the bridge.
    ReplayOptions o;
    o.log_path = log;
    o.compare = true;
    const ReplayResult rr = replay(o);
    CHECK(rr.identical);
    CHECK(rr.compared == rr.recorded_outputs);
}
