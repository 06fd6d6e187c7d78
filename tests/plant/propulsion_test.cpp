// Surge (7.1) with the ITTC resistance, propeller thrust (7.51)-(7.52) and shaft (7.53).
#include <catch2/catch.hpp>
#include <cmath>

#include "test_helpers.hpp"

using namespace detune::plant;
using namespace detune::plant::test;
using S = ReducedShip;

TEST_CASE("propulsion: thrust coefficients and effective thrust (7.51)-(7.52)", "[surge]") {
    const ReducedShip ship(ReducedShipParams{}, head_seas());
    // T_|n|n = rho D^4 alpha1 = 1025 * 4096 * 0.4243 = 1.78138112e6,
    // T_|n|va = rho D^3 alpha2 = 1025 * 512 * -0.9435 = -4.951488e5.
    // n = 2 rps, u = 7.44 m/s, va = 0.9 u = 6.696 m/s:
    // 0.9 (1.78138112e6 * 4 - 4.951488e5 * 2 * 6.696) = 445042.575 N (hand/calculator).
    CHECK(ship.effective_thrust(2.0, 7.44) == Approx(445042.575).epsilon(1e-9));
    // Bollard pull: 0.9 * 1.78138112e6 * 2.5^2.
    CHECK(ship.effective_thrust(2.5, 0.0) == Approx(0.9 * 1.78138112e6 * 6.25).epsilon(1e-12));
    // |n| n: astern shaft speed gives astern thrust of the same magnitude at u = 0.
    CHECK(ship.effective_thrust(-1.0, 0.0) == Approx(-ship.effective_thrust(1.0, 0.0)).epsilon(1e-15));
}

TEST_CASE("propulsion: ITTC surge resistance", "[surge]") {
    const ReducedShip ship(ReducedShipParams{}, head_seas());
    // Rn = 7.44 * 281 / 1.519e-6 = 1.37633e9, Cf = 0.075 / (log10 Rn - 2)^2 = 1.47168e-3,
    // x_|u|u = -0.5 * 1025 * 11800 * 1.1 * Cf = -9790.141 kg/m.
    CHECK(ship.x_uu(7.44) == Approx(-9790.141).epsilon(1e-6));
    CHECK(ship.surge_damping_force(7.44) == Approx(-9790.141 * 7.44 * 7.44).epsilon(1e-6));
    // Damping opposes motion both ways.
    CHECK(ship.surge_damping_force(-3.0) == Approx(-ship.surge_damping_force(3.0)).epsilon(1e-15));
    // Rn floor (1e6 <-> |u| = 5.4 mm/s): finite and continuous down to u = 0.
    CHECK(std::isfinite(ship.x_uu(0.0)));
    CHECK(ship.x_uu(0.0) == Approx(-0.5 * 1025 * 11800 * 1.1 * 0.075 / 16.0).epsilon(1e-12));
    CHECK(ship.surge_damping_force(0.0) == 0.0);
}

TEST_CASE("propulsion: steady shaft speed gives zero surge acceleration", "[surge]") {
    const ReducedShip ship(ReducedShipParams{}, head_seas());
    const double n = ship.steady_shaft_speed(7.44);
    // Positive root of 1.78138e6 n^2 - 3.31552e6 n - 6.02133e5 = 0 (hand calculation).
    CHECK(n == Approx(2.027889).epsilon(1e-6));
    const auto x = ship.initial_state(7.44, 0.3, 0.0);
    CHECK(x[S::ShaftSpeed] == n);
    const auto dx = ship.derivative(x, hold(x), 0.0);
    // Forces ~5e5 N cancel to round-off (~1e-10 N) over 8.4e7 kg.
    CHECK(std::abs(dx[S::Surge]) < 1e-12);
    CHECK(dx[S::ShaftSpeed] == 0.0);
    CHECK(ship.steady_shaft_speed(0.0) == 0.0);
    // Holding that input for 600 s keeps the speed (RK4 drift only).
    auto xs = x;
    Rk4<ReducedShip> rk;
    for (int i = 0; i < 12000; ++i) rk.step(ship, xs, hold(x), i * 0.05, 0.05);
    CHECK(xs[S::Surge] == Approx(7.44).margin(1e-9));
    // Monotonic: more speed needs more shaft speed.
    CHECK(ship.steady_shaft_speed(5.14) < n);
    CHECK_THROWS_WITH(ship.steady_shaft_speed(-1.0), Catch::Contains("speed"));
    // 15 m/s would need more than 2.5 rps.
    CHECK(ship.steady_shaft_speed(15.0) > 2.5);
    CHECK_THROWS_WITH(ship.initial_state(15.0, 0.0, 0.0), Catch::Contains("speed"));
}

TEST_CASE("propulsion: shaft set-point clamped to 0...2.5 rps, first-order lag (7.53)", "[surge]") {
    const ReducedShip ship(ReducedShipParams{}, head_seas());
    auto x = ship.initial_state(7.44, 0.0, 0.0);
    const double n0 = x[S::ShaftSpeed];
    // (n_d - n) / T_p,n with n_d clamped.
    CHECK(ship.derivative(x, {5.0, 0.0}, 0.0)[S::ShaftSpeed] == Approx((2.5 - n0) / 20.0).epsilon(1e-15));
    CHECK(ship.derivative(x, {-1.0, 0.0}, 0.0)[S::ShaftSpeed] == Approx((0.0 - n0) / 20.0).epsilon(1e-15));
    CHECK(ship.derivative(x, {1.5, 0.0}, 0.0)[S::ShaftSpeed] == Approx((1.5 - n0) / 20.0).epsilon(1e-15));
    // A huge set-point for 10 time constants ends at the limit, never beyond it.
    Rk4<ReducedShip> rk;
    double n_max = 0.0;
    for (int i = 0; i < 4000; ++i) {
        rk.step(ship, x, {100.0, 0.0}, i * 0.05, 0.05);
        n_max = std::max(n_max, x[S::ShaftSpeed]);
    }
    CHECK(n_max <= 2.5);
    CHECK(x[S::ShaftSpeed] == Approx(2.5).margin(2.5e-4));  // (2.5 - n0) e^-10 = 2e-5
    CHECK(x[S::Surge] > 7.44);                              // the ship speeds up
}
