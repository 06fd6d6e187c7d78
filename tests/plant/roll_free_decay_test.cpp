// Calm-water roll free decay: the period gives the natural roll frequency of each law.
#include <catch2/catch.hpp>
#include <cmath>

#include "test_helpers.hpp"

using namespace detune::plant;
using namespace detune::plant::test;

TEST_CASE("free decay, timevarying law: damped frequency omega_phi sqrt(1 - zeta^2)", "[roll]") {
    const ReducedShipParams p;                  // timevarying law, Table 6.1 + Section 3.2.1
    const ReducedShip ship(p, head_seas(0.0));  // calm water: no parametric term
    const double wphi = ship.natural_roll_frequency();
    // sqrt(k44 / m44) = sqrt(1.7533e9 / 1.63e10).
    CHECK(wphi == Approx(0.3279701).epsilon(1e-6));
    const double zeta = p.d44 / (2.0 * std::sqrt(p.k44 * p.m44));  // 0.0232
    const double wd = wphi * std::sqrt(1.0 - zeta * zeta);

    const auto x0 = ship.initial_state(7.44, 0.0, 1.0 * kDegToRad);
    const Series roll = simulate_roll(ship, x0, hold(x0), 0.05, 300.0);
    const auto up = up_crossings(roll);
    REQUIRE(up.size() >= 14);  // ~15 periods of 19.2 s
    const double period = (up.back() - up.front()) / (up.size() - 1);
    // Tolerance 5e-4: the cubic term k_phi3 shifts the frequency by (3/8)(k_phi3/k44) a^2 =
    // 1.5e-4 at a = 1 deg (less as it decays); crossing interpolation and RK4 errors at dt = 0.05
    // are < 1e-6.
    CHECK(2.0 * kPi / period == Approx(wd).epsilon(5e-4));

    // Logarithmic decrement over one period, exp(-zeta omega_phi T_d): checks d44 is wired in.
    const Series peaks = positive_peaks(roll);
    REQUIRE(peaks.y.size() >= 10);
    const double ratio = peaks.y[9] / peaks.y[1];  // 8 periods apart
    // 1 % on the 8-period ratio: the cubic term perturbs the peak shape by ~1e-4.
    CHECK(ratio == Approx(std::exp(-zeta * wphi * 8.0 * 2.0 * kPi / wd)).epsilon(1e-2));
}

TEST_CASE("free decay, gm law (7.4): omega_phi = 0.3012 rad/s of Table 7.1", "[roll]") {
    ReducedShipParams p;
    p.roll_law = RollLaw::gm;
    const ReducedShip ship(p, head_seas(0.0));
    const double wphi = ship.natural_roll_frequency();
    CHECK(wphi == Approx(0.3012).margin(5e-5));  // Table 7.1 quotes 4 digits
    const double m = p.roll_inertia - p.added_inertia_roll;
    const double c = p.water_density * p.gravity * p.displacement * p.gm_mean;
    const double zeta = -p.roll_damping_linear / (2.0 * std::sqrt(c * m));  // 0.0328
    const double wd = wphi * std::sqrt(1.0 - zeta * zeta);

    const auto x0 = ship.initial_state(7.44, 0.0, 1.0 * kDegToRad);
    const Series roll = simulate_roll(ship, x0, hold(x0), 0.05, 300.0);
    const auto up = up_crossings(roll);
    REQUIRE(up.size() >= 13);
    const double period = (up.back() - up.front()) / (up.size() - 1);
    // 6e-4: cubic shift (3/8)(2.974e9 / 1.469e9)(1 deg)^2 = 2.3e-4; the quadratic damping
    // k_|p|p |p| is < 1 % of k_p at these rates and shifts the frequency only at second order.
    CHECK(2.0 * kPi / period == Approx(wd).epsilon(6e-4));
}
