// Rudder servo (7.54) with angle and rate limits, and the Nomoto yaw model (7.6).
#include <catch2/catch.hpp>
#include <cmath>

#include "test_helpers.hpp"

using namespace detune::plant;
using namespace detune::plant::test;
using S = ReducedShip;

TEST_CASE("rudder: bang-bang command never exceeds 35 deg or 2.3 deg/s", "[rudder]") {
    const ReducedShip ship(ReducedShipParams{}, head_seas());
    auto x = ship.initial_state(7.44, 0.0, 0.0);
    Rk4<ReducedShip> rk;
    const double dt = 0.05;
    double max_angle = 0.0, max_rate = 0.0;
    for (int i = 0; i < 8000; ++i) {  // 400 s, command flips every 60 s between +-50 deg
        const double cmd = ((i / 1200) % 2 == 0 ? 50.0 : -50.0) * kDegToRad;
        const double before = x[S::Rudder];
        rk.step(ship, x, {x[S::ShaftSpeed], cmd}, i * dt, dt);
        max_angle = std::max(max_angle, std::abs(x[S::Rudder]));
        max_rate = std::max(max_rate, std::abs(x[S::Rudder] - before) / dt);
    }
    // Each RK4 stage derivative is clamped to the rate limit, so the step's average rate is too;
    // 1e-12 covers round-off only.
    CHECK(max_rate <= 2.3 * kDegToRad * (1.0 + 1e-12));
    CHECK(max_rate >= 2.3 * kDegToRad * (1.0 - 1e-9));  // the limit was active
    // The servo approaches the clamped 35 deg from below (RK4 on a stable lag, dt/t_delta = 0.01,
    // cannot overshoot).
    CHECK(max_angle <= 35.0 * kDegToRad * (1.0 + 1e-12));
    CHECK(max_angle > 34.9 * kDegToRad);  // 60 s: 30 s rate-limited slew, then 6 time constants
}

TEST_CASE("rudder: small command follows the first-order lag (7.54)", "[rudder]") {
    const ReducedShip ship(ReducedShipParams{}, head_seas());
    auto x = ship.initial_state(7.44, 0.0, 0.0);
    // 5 deg step: initial rate 1 deg/s < 2.3 deg/s, so the response is exactly linear.
    Rk4<ReducedShip> rk;
    const double d = 5.0 * kDegToRad;
    for (int i = 0; i < 100; ++i) rk.step(ship, x, {x[S::ShaftSpeed], d}, i * 0.05, 0.05);
    // After t_delta = 5 s: d (1 - e^-1); RK4 relative error (0.01)^4/120 ~ 1e-10.
    CHECK(x[S::Rudder] == Approx(d * (1.0 - std::exp(-1.0))).epsilon(1e-8));
}

TEST_CASE("yaw: Nomoto (7.6) derivative and course instability (t_n < 0)", "[yaw]") {
    const ReducedShipParams p;
    const ReducedShip ship(p, head_seas());
    auto x = ship.initial_state(7.44, 0.0, 0.0);
    x[S::Rudder] = 0.1;
    x[S::YawRate] = 0.002;
    const auto dx = ship.derivative(x, {x[S::ShaftSpeed], 0.1}, 0.0);
    // r_dot = (k_n delta - r) / t_n, psi_dot = r.
    CHECK(dx[S::YawRate] == Approx((-0.1986 * 0.1 - 0.002) / -160.15).epsilon(1e-15));
    CHECK(dx[S::Heading] == 0.002);
    // Rudder 0: a small yaw rate grows as e^{t / 160.15} (course-unstable ship, Table 7.1).
    auto y = ship.initial_state(7.44, 0.0, 0.0);
    y[S::YawRate] = 1e-4;
    Rk4<ReducedShip> rk;
    for (int i = 0; i < 3203; ++i) rk.step(ship, y, hold(y), i * 0.05, 0.05);  // 160.15 s
    CHECK(y[S::YawRate] == Approx(1e-4 * std::exp(1.0)).epsilon(1e-8));        // RK4 error ~1e-12
}
