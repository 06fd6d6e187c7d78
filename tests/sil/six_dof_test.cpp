// The 6-DOF panel plant behind the same LCM interfaces as the reduced one.
#include "nodes/replay.hpp"
#include "sil_test_util.hpp"

#include <algorithm>
#include <cmath>
#include <string>

using namespace detune::sil;
using namespace siltest;

TEST_CASE("6dof plant: a Chapter 6 run over LCM, k in the truth, replayed bit for bit") {
    SIL_REQUIRE_HULL("6-DOF SIL test");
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
    CHECK(max_k3 > 1e6);        // 2.5 m waves on a 281 m hull: MN of heave force
    CHECK(max_k4_diff == 0.0);  // the same number, logged twice by design
    ReplayOptions o;
    o.log_path = out_path("six-dof");
    o.compare = true;
    CHECK(replay(o).identical);
}

TEST_CASE("6dof plant: the generalised-force command (3.15) holds Table 4.1's speed in parametric roll") {
    SIL_REQUIRE_HULL("6-DOF SIL test");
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
    CHECK_THROWS_WITH(
        Scenario::load(scenario_path("ch6-s1"), {"bridge.command=generalised_force"}),
        Catch::Contains("ch6-s1.toml: bridge.command = \"generalised_force\" needs plant.model = \"6dof\""));
}

namespace {
// The mean of u - u_d over [t_from, t_to] (PLANT_TRUTH's u against the u_d of the bridge status in
// force at each sample) and the range of u_d there. The mean is the measure of "makes its
// set-point": in the 2.5-m head sea the ship's surge oscillates at omega_e (0.53-0.57 rad/s) by
// +-0.29-0.34 m/s about its mean speed, 17 times faster than the speed loop's 0.032 rad/s, which
// does not (and must not) follow it; 200 s are 17-18 encounter periods, so the part period left
// over biases the mean by less than 0.29 / 17 / pi = 0.006 m/s.
struct SpeedTracking {
    double mean_error = 0, setpoint_min = 1e9, setpoint_max = -1e9;
};
SpeedTracking speed_tracking(const siltest::Log& log, double t_from, double t_to) {
    SpeedTracking s;
    size_t k = 0;
    double u_d = std::nan(""), sum = 0;
    int n = 0;
    for (const auto& t : log.truth) {
        while (k < log.status.size() && log.status[k].utime <= t.utime) u_d = log.status[k++].speed_setpoint;
        const double time_s = double(t.utime) * 1e-6;
        if (time_s < t_from || time_s > t_to || std::isnan(u_d)) continue;
        sum += t.nu[0] - u_d;
        ++n;
        s.setpoint_min = std::min(s.setpoint_min, u_d);
        s.setpoint_max = std::max(s.setpoint_max, u_d);
    }
    REQUIRE(n > 0);
    s.mean_error = sum / n;
    return s;
}
}  // namespace

// Issue 13: the 6-DOF ship makes its speed set-point in waves, within 0.2 m/s. The feedback-
// linearising loop with its integral (bridge.speed.k_ui = 1e-4 in the scenario files; without it
// the ship ran 0.77-0.82 m/s below it in ch6-s*-6dof, 0.30 m/s in ch7-es-6dof) and, in
// ch7-es-lcm-l1-6dof, the L1 speed law. The stretch is the last 200 s: the ramps' set-point is
// constant there (t2 = 691, 484, 199 s; 109 s and more after t2, the integral loop's double pole
// at ~0.01 rad/s); the seekers' set-point sits at the allocation's u_min = 3 m/s with their
// perturbation on top (ES: within 0.08 m/s of it; LCES, which knows no band, moves it by 0.38 m/s). Measured (mean u -
// u_d): ch6-s1-6dof +0.121, ch6-s2-6dof +0.013, ch6-s3-6dof -0.041, ch7-es-6dof -0.134, ch7-es-lcm-l1-6dof +0.179 m/s.
// ch7-mpc-6dof is not here: once active the MPC commands the thrust itself and its u_d is its plan's, not a set-point a
// loop tracks.
TEST_CASE("6dof plant: the Chapter 6 and 7 scenarios make their speed set-points within 0.2 m/s in waves") {
    SIL_REQUIRE_HULL("6-DOF SIL test");
    struct Case {
        const char* scenario;
        double t_end, setpoint_spread_max;
    };
    // setpoint_spread_max: how far u_d may move over the stretch (0: constant, the ramps; the
    // seekers' measured 0.08 and 0.38 m/s rounded up).
    for (const Case& c :
         {Case{"ch6-s1-6dof", 1000.0, 0.0}, Case{"ch6-s2-6dof", 1000.0, 0.0}, Case{"ch6-s3-6dof", 1000.0, 0.0},
          Case{"ch7-es-6dof", 1200.0, 0.1}, Case{"ch7-es-lcm-l1-6dof", 1200.0, 0.4}}) {
        INFO(c.scenario);
        const RunSummary r = run_scenario(c.scenario, {}, std::string(c.scenario) + "-speed");
        CHECK(r.missed_commands == 0);
        const Log log = read_log(out_path(std::string(c.scenario) + "-speed"));
        REQUIRE(log.undecodable == 0);
        const SpeedTracking s = speed_tracking(log, c.t_end - 200.0, c.t_end);
        CHECK(s.setpoint_max - s.setpoint_min <= c.setpoint_spread_max);
        CHECK(std::fabs(s.mean_error) < 0.2);
    }
}
