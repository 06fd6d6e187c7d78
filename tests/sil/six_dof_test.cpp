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
