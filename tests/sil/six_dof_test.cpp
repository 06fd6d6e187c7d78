// The 6-DOF panel plant behind the same LCM interfaces as the reduced one.
#include "nodes/replay.hpp"
#include "nodes/runner.hpp"
#include "scenario/scenario.hpp"

#include "detune/plant/default_hull.hpp"

#include <lcm/lcm-cpp.hpp>
#include <detune/truth_t.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

using namespace detune::sil;

TEST_CASE("6dof plant: a Chapter 6 run over LCM, k in the truth, replayed bit for bit") {
    if (detune::plant::find_default_hull().empty()) {
        WARN("data/hulls/dtc281.stl missing (tools/setup.sh prepares it): 6-DOF SIL test not run");
        return;
    }
    const std::string log = std::string(DETUNE_TEST_OUT) + "/six-dof.lcmlog";
    const Scenario s = Scenario::load(std::string(DETUNE_SCENARIO_DIR) + "/ch6-s1.toml",
                                      {"run.transport=memq", "plant.model=6dof", "run.duration=120"});
    const RunSummary r = run_in_process(s, log);
    CHECK(r.plant_model == "6dof");
    CHECK(r.missed_commands == 0);
    CHECK(r.steps == 2400);
    // Head seas at 7.44 m/s: omega_e / omega_phi of the DTC hull is near 2 (parametric band).
    CHECK(r.initial_freq_ratio > 1.8);
    CHECK(r.initial_freq_ratio < 2.4);
    // The truth carries k = k_p - k_g; in waves its heave and pitch parts are large and its
    // roll part k4 is the roll moment the identification of Chapter 4 fits.
    lcm::LogFile file(log, "r");
    double max_k3 = 0, max_k4_diff = 0;
    while (const lcm::LogEvent* e = file.readNextEvent()) {
        if (e->channel != "PLANT_TRUTH") continue;
        detune::truth_t t{};
        REQUIRE(t.decode(e->data, 0, e->datalen) == e->datalen);
        max_k3 = std::max(max_k3, std::fabs(t.k[2]));
        max_k4_diff = std::max(max_k4_diff, std::fabs(t.k[3] - t.roll_moment));
    }
    CHECK(max_k3 > 1e6);         // 2.5 m waves on a 281 m hull: MN of heave force
    CHECK(max_k4_diff == 0.0);   // the same number, logged twice by design
    ReplayOptions o;
    o.log_path = log;
    o.compare = true;
    CHECK(replay(o).identical);
}

TEST_CASE("6dof plant: the generalised-force command (3.15) holds Table 4.1's speed in parametric roll") {
    if (detune::plant::find_default_hull().empty()) {
        WARN("data/hulls/dtc281.stl missing (tools/setup.sh prepares it): 6-DOF SIL test not run");
        return;
    }
    const Scenario s = Scenario::load(std::string(DETUNE_SCENARIO_DIR) + "/ch4-constant-speed.toml",
                                      {"run.transport=memq", "run.duration=600"});
    REQUIRE(s.string("bridge.command") == "generalised_force");
    const RunSummary r = run_in_process(s, std::string(DETUNE_TEST_OUT) + "/ch4-gf.lcmlog");
    CHECK(r.missed_commands == 0);
    // (3.15)'s integral holds the mean speed; the waves make the speed oscillate about it
    // (+-0.1 m/s here), so the speed at the end is within 0.15 m/s of 7.90.
    CHECK(r.final_speed_mps == Approx(7.90).margin(0.15));
    // The issue: parametric roll builds up to a steady amplitude between 15 and 35 deg.
    CHECK(r.final_roll_amplitude_deg > 15.0);
    CHECK(r.final_roll_amplitude_deg < 35.0);
    // The reduced plant refuses the mode (it is driven by propeller and rudder only).
    CHECK_THROWS_WITH(run_in_process(Scenario::load(std::string(DETUNE_SCENARIO_DIR) + "/ch6-s1.toml",
                                                    {"run.transport=memq", "bridge.command=generalised_force"}),
                                     std::string(DETUNE_TEST_OUT) + "/gf-reduced.lcmlog"),
                      Catch::Contains("needs plant.model = \"6dof\""));
}
