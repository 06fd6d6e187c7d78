// Non-physical ReducedShipParams are rejected, naming the field.
#include <catch2/catch.hpp>
#include <cmath>
#include <functional>
#include <string>

#include "test_helpers.hpp"

using namespace detune::plant;
using namespace detune::plant::test;

namespace {
void check_rejected(const std::function<void(ReducedShipParams&)>& spoil, const std::string& field) {
    ReducedShipParams p;
    spoil(p);
    CHECK_THROWS_WITH(ReducedShip(p, head_seas()), Catch::Contains(field));
    CHECK_THROWS_AS(ReducedShip(p, head_seas()), std::invalid_argument);
}
}  // namespace

TEST_CASE("reduced ship params: defaults valid, bad fields named", "[params]") {
    CHECK_NOTHROW(ReducedShipParams{}.validate());
    check_rejected([](auto& p) { p.mass = -1.0; }, "mass");
    check_rejected([](auto& p) { p.added_mass_surge = 1e8; }, "added_mass_surge");
    check_rejected([](auto& p) { p.x_u = 5.0; }, "x_u");
    check_rejected([](auto& p) { p.kinematic_viscosity = 0.0; }, "kinematic_viscosity");
    check_rejected([](auto& p) { p.min_reynolds_number = 50.0; }, "min_reynolds_number");
    check_rejected([](auto& p) { p.thrust_deduction = 1.0; }, "thrust_deduction");
    check_rejected([](auto& p) { p.propeller_diameter = NAN; }, "propeller_diameter");
    check_rejected([](auto& p) { p.shaft_speed_max = -1.0; }, "shaft_speed_max");
    check_rejected([](auto& p) { p.shaft_time_constant = 0.0; }, "shaft_time_constant");
    check_rejected([](auto& p) { p.rudder_rate_max = 0.0; }, "rudder_rate_max");
    check_rejected([](auto& p) { p.nomoto_time_constant = 0.0; }, "nomoto_time_constant");
    check_rejected([](auto& p) { p.added_inertia_roll = 2e10; }, "added_inertia_roll");
    check_rejected([](auto& p) { p.roll_damping_linear = 1.0; }, "roll_damping_linear");
    check_rejected([](auto& p) { p.gm_mean = 0.0; }, "gm_mean");
    check_rejected([](auto& p) { p.m44 = 0.0; }, "m44");
    check_rejected([](auto& p) { p.d44 = -1.0; }, "d44");
    check_rejected([](auto& p) { p.k44 = INFINITY; }, "k44");
    check_rejected([](auto& p) { p.k_phi3 = -1.0; }, "k_phi3");
    check_rejected([](auto& p) { p.omega_e_filter_time_constant = 0.0; }, "omega_e_filter_time_constant");
    check_rejected([](auto& p) { p.reference_wave_amplitude = 0.0; }, "reference_wave_amplitude");
    // An invalid wave is rejected by the ship as well.
    RegularWave w = head_seas();
    w.length = -1.0;
    CHECK_THROWS_WITH(ReducedShip(ReducedShipParams{}, w), Catch::Contains("length"));
}
