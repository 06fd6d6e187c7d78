// NED motion along the heading (7.14) and the ShipKinematics snapshot.
#include <catch2/catch.hpp>
#include <cmath>

#include "test_helpers.hpp"

using namespace detune::plant;
using namespace detune::plant::test;
using S = ReducedShip;

TEST_CASE("kinematics: straight run moves u t along the heading", "[kinematics]") {
    const ReducedShip ship(ReducedShipParams{}, head_seas());
    const double psi = 0.6;
    auto x = ship.initial_state(7.44, psi, 0.0);
    Rk4<ReducedShip> rk;
    for (int i = 0; i < 2000; ++i) rk.step(ship, x, hold(x), i * 0.05, 0.05);  // 100 s
    // Surge and heading stay constant (steady shaft, rudder 0, r 0), so the track is exact up to
    // round-off; 1e-8 m over 744 m.
    CHECK(x[S::North] == Approx(744.0 * std::cos(psi)).margin(1e-8));
    CHECK(x[S::East] == Approx(744.0 * std::sin(psi)).margin(1e-8));
    // Wave phase = omega_e t at constant speed.
    CHECK(x[S::WavePhase] == Approx(ship.encounter_frequency(x) * 100.0).epsilon(1e-12));
}

TEST_CASE("kinematics: snapshot fields", "[kinematics]") {
    const ReducedShip ship(ReducedShipParams{}, head_seas());
    auto x = ship.initial_state(7.44, 3.0 * kPi + 0.2, 0.05);  // unwrapped heading
    x[S::RollRate] = 0.01;
    x[S::YawRate] = -0.002;
    x[S::North] = 12.0;
    x[S::East] = -4.0;
    x[S::Rudder] = 0.1;
    const ShipKinematics k = ship.kinematics(x, 42.0);
    CHECK(k.time == 42.0);
    CHECK(k.north == 12.0);
    CHECK(k.east == -4.0);
    CHECK(k.down == 0.0);
    CHECK(k.roll == 0.05);
    CHECK(k.pitch == 0.0);
    CHECK(k.heading == Approx(-kPi + 0.2).margin(1e-12));  // wrapped to (-pi, pi]
    CHECK(k.surge == 7.44);
    CHECK(k.sway == 0.0);
    CHECK(k.heave_rate == 0.0);
    CHECK(k.roll_rate == 0.01);
    CHECK(k.pitch_rate == 0.0);
    CHECK(k.yaw_rate == -0.002);
    CHECK(k.sog == 7.44);
    CHECK(k.cog == k.heading);
    CHECK(k.shaft_speed == x[S::ShaftSpeed]);
    CHECK(k.rudder_angle == 0.1);
    x[S::Surge] = -1.0;  // astern: course reversed
    CHECK(ship.kinematics(x, 0.0).sog == 1.0);
    CHECK(ship.kinematics(x, 0.0).cog == Approx(0.2).margin(1e-12));
}

TEST_CASE("wrap_pi maps to -pi < a <= pi", "[kinematics]") {
    CHECK(wrap_pi(kPi) == Approx(kPi).epsilon(1e-15));
    CHECK(wrap_pi(-kPi) == Approx(kPi).epsilon(1e-15));
    CHECK(wrap_pi(2.0 * kPi + 0.1) == Approx(0.1).epsilon(1e-12));
    CHECK(wrap_pi(-0.1) == -0.1);
    CHECK(wrap_pi(-7.0) == Approx(-7.0 + 2.0 * kPi).epsilon(1e-14));
}
