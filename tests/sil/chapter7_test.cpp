// Chapter 7 detuning laws in the bridge, on the Table 7.1 ship (reduced plant, gm law).
#include "nodes/replay.hpp"
#include "sil_test_util.hpp"

#include <cmath>
#include <string>

using namespace detune::sil;
using namespace siltest;

namespace {
// band_edge: the largest final frequency ratio accepted. ES minimises (7.29), whose minimum
// is at 1.72, inside Region I (the band's lower edge is 1.785 for the linearised (7.4),
// Floquet); the limit-cycle ES knows no band and stops where the roll amplitude stops
// falling, i.e. at the edge itself, so for it the proof of leaving the band is the roll
// dying out (below 0.05 deg from ~17 deg), and its ratio bound on the reduced plant is 1.80,
// just above that edge. On the 6-DOF ship every law has the band's lower edge there, 1.90.
// heading_band_deg: the bound the law keeps |psi - psi_0| within (the allocation's band, or the
// MPC's state bound (7.25)). Every law is run activating at 3 deg (the thesis) and at 5 and
// 10 deg (Figures 7.6 and 7.12).
// roll_left_deg: what "the roll has died out" means: 0.05 deg on the reduced plant (from ~17 deg);
// the 6-DOF ship keeps 0.1-0.2 deg of wave-driven roll outside the band (heave and pitch coupling
// in head seas), so 0.5 deg there.
void check_chapter7(const std::string& scenario, const std::string& law, double band_edge, double heading_band_deg,
                    double roll_left_deg = 0.05) {
    auto run = [&](const std::string& detuning, double activate_deg, const std::string& log_name) {
        return run_scenario(scenario,
                            {"bridge.detuning=" + detuning, "bridge.activate_roll_deg=" + std::to_string(activate_deg)},
                            log_name);
    };
    const RunSummary off = run("none", 3.0, scenario + "-none");
    CHECK(off.max_abs_roll_deg > 15.0);  // the issue: uncontrolled beyond 15 deg
    for (double activate_deg : {3.0, 5.0, 10.0}) {
        INFO(scenario << " with bridge.detuning = " << law << ", activation at " << activate_deg << " deg");
        const std::string on_name = scenario + "-" + law + "-" + std::to_string(int(activate_deg)) + "deg";
        const RunSummary on = run(law, activate_deg, on_name);
        REQUIRE(on.activation_time_s.has_value());
        // < 2 deg left within 600 s of activation (the issue), and from then on to the end;
        // activation before 500 s leaves at least 100 s of the 1200 s run to show it stays.
        CHECK(*on.activation_time_s < 500.0);
        REQUIRE(on.roll_below_2deg_after_s.has_value());
        CHECK(*on.roll_below_2deg_after_s <= 600.0);
        CHECK(on.max_abs_roll_deg_after_activation.value_or(0.0) >= activate_deg);
        CHECK(on.final_freq_ratio < band_edge);
        CHECK(on.final_roll_amplitude_deg < roll_left_deg);
        CHECK(on.missed_commands == 0);
        // Heading never beyond the law's band (+0.6 deg: the heading loop's overshoot under
        // the reference, measured in the L1/PD tracking tests; for the MPC the bound holds at
        // its sample instants); commands within the actuator limits.
        const Log log = read_log(out_path(on_name));
        REQUIRE(log.undecodable == 0);
        double max_heading = 0, max_rudder = 0, min_shaft = 1e9, max_shaft = -1e9;
        for (const auto& t : log.truth) max_heading = std::max(max_heading, std::fabs(t.eta[5]) * 180.0 / M_PI);
        for (const auto& c : log.commands) {
            max_rudder = std::max(max_rudder, std::fabs(c.rudder_angle_setpoint) * 180.0 / M_PI);
            min_shaft = std::min(min_shaft, c.shaft_speed_setpoint);
            max_shaft = std::max(max_shaft, c.shaft_speed_setpoint);
        }
        CHECK(max_heading <= heading_band_deg + 0.6);
        CHECK(max_rudder <= 35.0);
        CHECK(min_shaft >= 0.0);
        CHECK(max_shaft <= 2.5);
        ReplayOptions o;
        o.log_path = out_path(on_name);
        o.compare = true;
        CHECK(replay(o).identical);
    }
}
}  // namespace

TEST_CASE("ch7-es: extremum seeking with allocation removes the roll, heading within its band") {
    check_chapter7("ch7-es", "es", 1.785, 25.0);
}

TEST_CASE("ch7-es-lcm-l1: limit-cycle extremum seeking removes the roll without knowing the band") {
    check_chapter7("ch7-es-lcm-l1", "es_lcm", 1.80, 25.0);
}

// Section 7.3: the MPC minimises (7.20)-(7.22), whose minimum lies below the band like (7.29)'s.
TEST_CASE("ch7-mpc: nonlinear MPC on thrust and rudder removes the roll, heading within (7.25)") {
    check_chapter7("ch7-mpc", "mpc", 1.785, 30.0);
}

// On the 6-DOF panel ship (DTC hull): the band's lower edge is at omega_e/omega_phi = 1.90
// (docs/hull.md). ES transfers as it is; the MPC and the limit-cycle ES need the bridge's model of
// this hull (bridge.form_factor, bridge.nomoto_t/k, the heading loop placed on it; the MPC's
// resistance in waves), docs/chapter7.md "6-DOF"; the limit-cycle ES also its seeker's rate and
// its hold below 2 deg (sil/scenarios/ch7-es-lcm-l1-6dof.toml).
TEST_CASE("ch7-es-6dof: extremum seeking with allocation on the 6-DOF ship leaves the band") {
    SIL_REQUIRE_HULL("6-DOF Chapter 7 test");
    check_chapter7("ch7-es-6dof", "es", 1.90, 25.0, 0.5);
}

TEST_CASE("ch7-mpc-6dof: the MPC with the identified model of the 6-DOF ship leaves the band") {
    SIL_REQUIRE_HULL("6-DOF Chapter 7 test");
    check_chapter7("ch7-mpc-6dof", "mpc", 1.90, 30.0, 0.5);
}

TEST_CASE("ch7-es-lcm-l1-6dof: limit-cycle ES with the L1 speed loop on the 6-DOF ship leaves the band") {
    SIL_REQUIRE_HULL("6-DOF Chapter 7 test");
    check_chapter7("ch7-es-lcm-l1-6dof", "es_lcm", 1.90, 25.0, 0.5);
}
