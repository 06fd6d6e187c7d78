// The 6-DOF panel plant behind the same LCM interfaces as the reduced one.
#include "nodes/replay.hpp"
#include "sil_test_util.hpp"

#include <cmath>
#include <string>

using namespace detune::sil;
using namespace siltest;

TEST_CASE("6dof plant: a Chapter 6 run over LCM, k in the truth, replayed bit for bit") {
    SIL_SKIP_WITHOUT_HULL("6-DOF SIL test");
    const RunSummary r = run_scenario("ch6-s1", {"plant.model=6dof", "run.duration=120"}, "six-dof");
    CHECK(r.plant_model == "6dof");
    CHECK(r.missed_commands == 0);
    CHECK(r.steps == 2400);
    // Head seas at 7.44 m/s: omega_e / omega_phi of the DTC hull is near 2 (parametric band).
    CHECK(r.initial_freq_ratio > 1.8);
    CHECK(r.initial_freq_ratio < 2.4);
    // The truth carries k = k_p - k_g; in waves its heave and pitch parts are large and its
    // roll part k4 is the roll moment the identification of Chapter 4 fits.
    const Log log = read_log(out_path("six-dof"));
    REQUIRE(log.undecodable == 0);
    double max_k3 = 0, max_k4_diff = 0;
    for (const auto& t : log.truth) {
        max_k3 = std::max(max_k3, std::fabs(t.k[2]));
        max_k4_diff = std::max(max_k4_diff, std::fabs(t.k[3] - t.roll_moment));
    }
    CHECK(max_k3 > 1e6);         // 2.5 m waves on a 281 m hull: MN of heave force
    CHECK(max_k4_diff == 0.0);   // the same number, logged twice by design
    ReplayOptions o;
    o.log_path = out_path("six-dof");
    o.compare = true;
    CHECK(replay(o).identical);
}

TEST_CASE("6dof plant: the generalised-force command (3.15) holds Table 4.1's speed in parametric roll") {
    SIL_SKIP_WITHOUT_HULL("6-DOF SIL test");
    REQUIRE(Scenario::load(scenario_path("ch4-constant-speed")).string("bridge.command") == "generalised_force");
    const RunSummary r = run_scenario("ch4-constant-speed", {"run.duration=600"}, "ch4-gf");
    CHECK(r.missed_commands == 0);
    // (3.15)'s integral holds the mean speed; the waves make the speed oscillate about it
    // (+-0.1 m/s here), so the speed at the end is within 0.15 m/s of 7.90.
    CHECK(r.final_speed_mps == Approx(7.90).margin(0.15));
    // The issue: parametric roll builds up to a steady amplitude between 15 and 35 deg.
    CHECK(r.final_roll_amplitude_deg > 15.0);
    CHECK(r.final_roll_amplitude_deg < 35.0);
    // The reduced plant refuses the mode (it is driven by propeller and rudder only): refused
    // with the scenario, before anything runs.
    CHECK_THROWS_WITH(Scenario::load(scenario_path("ch6-s1"), {"bridge.command=generalised_force"}),
                      Catch::Contains("ch6-s1.toml: bridge.command = \"generalised_force\" needs plant.model = \"6dof\""));
}
