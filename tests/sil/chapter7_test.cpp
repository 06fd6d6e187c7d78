// Chapter 7 detuning laws in the bridge, on the Table 7.1 ship (reduced plant, gm law).
#include "nodes/replay.hpp"
#include "nodes/runner.hpp"
#include "scenario/scenario.hpp"

#include <lcm/lcm-cpp.hpp>
#include <detune/command_t.hpp>
#include <detune/truth_t.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace detune::sil;

TEST_CASE("ch7-es: extremum seeking with allocation removes the roll, heading within its band") {
    auto run = [](const std::string& detuning) {
        return run_in_process(Scenario::load(std::string(DETUNE_SCENARIO_DIR) + "/ch7-es.toml",
                                             {"run.transport=memq", "bridge.detuning=" + detuning}),
                              std::string(DETUNE_TEST_OUT) + "/ch7-es-" + detuning + ".lcmlog");
    };
    const RunSummary off = run("none");
    const RunSummary on = run("es");
    CHECK(off.max_abs_roll_deg > 15.0);  // the issue: uncontrolled beyond 15 deg
    REQUIRE(on.activation_time_s.has_value());
    // Activation at the first 3 deg of detected amplitude; < 2 deg left within 600 s of it:
    // the run ends at 1200 s and the final window is 1100-1200 s.
    CHECK(*on.activation_time_s < 500.0);
    CHECK(on.final_roll_amplitude_deg < 2.0);
    // Out of the band on the low side: the cost (7.29)-(7.31) has its minimum at 1.72.
    CHECK(on.final_freq_ratio < 1.785);
    CHECK(on.missed_commands == 0);
    // Heading never beyond the allocation's 25 deg band (+0.6 deg: the heading loop's
    // overshoot under the reference, measured in the L1/PD tracking tests); commands in limits.
    lcm::LogFile log(std::string(DETUNE_TEST_OUT) + "/ch7-es-es.lcmlog", "r");
    double max_heading = 0, max_rudder = 0, min_shaft = 1e9, max_shaft = -1e9;
    while (const lcm::LogEvent* e = log.readNextEvent()) {
        if (e->channel == "PLANT_TRUTH") {
            detune::truth_t t{};
            REQUIRE(t.decode(e->data, 0, e->datalen) == e->datalen);
            max_heading = std::max(max_heading, std::fabs(t.eta[5]) * 180.0 / M_PI);
        } else if (e->channel == "BRIDGE_CMD") {
            detune::command_t c{};
            REQUIRE(c.decode(e->data, 0, e->datalen) == e->datalen);
            max_rudder = std::max(max_rudder, std::fabs(c.rudder_angle_setpoint) * 180.0 / M_PI);
            min_shaft = std::min(min_shaft, c.shaft_speed_setpoint);
            max_shaft = std::max(max_shaft, c.shaft_speed_setpoint);
        }
    }
    CHECK(max_heading <= 25.6);
    CHECK(max_rudder <= 35.0);
    CHECK(min_shaft >= 0.0);
    CHECK(max_shaft <= 2.5);
    ReplayOptions o;
    o.log_path = std::string(DETUNE_TEST_OUT) + "/ch7-es-es.lcmlog";
    o.compare = true;
    CHECK(replay(o).identical);
}
