// The heading roll law (5.1) of the reduced ship: its moments against the closed form of (5.1)
// with (5.6)-(5.9), and at constant speed and heading the same roll as the timevarying law
// (4.10) + (9.27) with the coefficients the functions take at that heading.
#include <catch2/catch.hpp>
#include <cmath>

#include "detune/plant/angle.hpp"
#include "detune/plant/reduced_ship.hpp"
#include "test_helpers.hpp"

using namespace detune::plant;
using namespace detune::plant::test;

namespace {

SineSum sines(int terms, const double (&abc)[9]) {
    SineSum f;
    f.terms = terms;
    for (int j = 0; j < terms; ++j) {
        f.a[j] = abc[3 * j];
        f.b[j] = abc[3 * j + 1];
        f.c[j] = abc[3 * j + 2];
    }
    return f;
}

// Heading functions of the size and shape of Figures 5.1-5.4 (not identified values: any
// smooth functions serve the comparison).
HeadingRollParams test_functions() {
    HeadingRollParams h;
    h.kappa1 = 1.40e9;
    h.kappa4 = 2.0e9;
    h.kappa2 = sines(3, {6.0e8, 1.3, 0.9, 1.5e8, 3.1, -0.4, 4.0e7, 5.2, 0.3});
    h.kappa3 = sines(2, {0.8, 1.7, 0.2, 0.3, 3.9, 1.1, 0, 0, 0});
    h.kappa5 = sines(2, {2.6e8, 1.0, 0.0, 1.0e7, 3.0, 0.0, 0, 0, 0});
    h.kappa6 = sines(2, {0.9, 1.1, 0.6, 0.2, 2.7, -0.5, 0, 0, 0});
    h.reference_wave_amplitude = 2.5;
    return h;
}

// Closed form of (5.6): the three terms written out.
double kappa2_closed(double psi) {
    return 6.0e8 * std::sin(1.3 * psi + 0.9) + 1.5e8 * std::sin(3.1 * psi - 0.4) + 4.0e7 * std::sin(5.2 * psi + 0.3);
}

// Closed form of (5.7): the two terms written out.
double kappa3_closed(double psi) {
    return 0.8 * std::sin(1.7 * psi + 0.2) + 0.3 * std::sin(3.9 * psi + 1.1);
}

}  // namespace

TEST_CASE("heading law: relative heading, moments of (5.1) and the side of the waves", "[roll][heading]") {
    ReducedShipParams p;
    p.roll_law = RollLaw::heading;
    p.heading = test_functions();
    const ReducedShip ship(p, head_seas(2.5));  // waves travel towards 180 deg
    auto x = ship.initial_state(6.0, 30.0 * kDegToRad, 0.2);
    x[ReducedShip::WavePhase] = 1.234;
    const double psi = 30.0 * kDegToRad;
    CHECK(ship.relative_heading(x) == Approx(psi).epsilon(1e-12));
    // Closed form of the spring and the right-hand side of (5.1), zeta0 = reference amplitude.
    const double spring =
        (1.40e9 + kappa2_closed(psi) * std::cos(1.234 + kappa3_closed(psi))) * 0.2 + 2.0e9 * 0.2 * 0.2 * 0.2;
    CHECK(ship.restoring_moment(x, 0.0) == Approx(spring).epsilon(1e-13));
    const double k5 = 2.6e8 * std::sin(psi) + 1.0e7 * std::sin(3.0 * psi);
    const double k6 = 0.9 * std::sin(1.1 * psi + 0.6) + 0.2 * std::sin(2.7 * psi - 0.5);
    CHECK(ship.wave_roll_moment(x, 0.0) == Approx(k5 * std::sin(1.234 + k6)).epsilon(1e-13));
    CHECK(ship.natural_roll_frequency() == Approx(std::sqrt(1.40e9 / p.m44)).epsilon(1e-15));

    // Waves from port (psi = -30 deg): the mirrored ship, same spring, opposite direct moment.
    auto y = x;
    y[ReducedShip::Heading] = -30.0 * kDegToRad;
    CHECK(ship.relative_heading(y) == Approx(-psi).epsilon(1e-12));
    CHECK(ship.restoring_moment(y, 0.0) == Approx(spring).epsilon(1e-13));
    CHECK(ship.wave_roll_moment(y, 0.0) == Approx(-k5 * std::sin(1.234 + k6)).epsilon(1e-13));

    // Beyond the fitted range (following seas, 150 deg off head seas) the functions are
    // evaluated at psi_max = 90 deg.
    auto z = x;
    z[ReducedShip::Heading] = 150.0 * kDegToRad;
    auto w = x;
    w[ReducedShip::Heading] = 90.0 * kDegToRad;
    CHECK(ship.restoring_moment(z, 0.0) == Approx(ship.restoring_moment(w, 0.0)).epsilon(1e-15));
    CHECK(ship.wave_roll_moment(z, 0.0) == Approx(ship.wave_roll_moment(w, 0.0)).epsilon(1e-15));

    // Half the wave amplitude halves kappa2 and kappa5 (they are proportional to zeta0).
    const ReducedShip half(p, head_seas(1.25));
    const double spring_half =
        (1.40e9 + 0.5 * kappa2_closed(psi) * std::cos(1.234 + kappa3_closed(psi))) * 0.2 + 2.0e9 * 0.008;
    CHECK(half.restoring_moment(x, 0.0) == Approx(spring_half).epsilon(1e-13));
    CHECK(half.wave_roll_moment(x, 0.0) == Approx(0.5 * k5 * std::sin(1.234 + k6)).epsilon(1e-13));
}

TEST_CASE("heading law at constant u, psi = timevarying law with the coefficients at psi", "[roll][heading]") {
    // Parametric roll at 7 m/s, 20 deg off head seas (omega_e/omega_phi = 1.96 for
    // kappa1 = 1.40e9), with the direct moment of (5.1) acting too; 600 s.
    const double u = 7.0;
    for (const double psi_deg : {20.0, -20.0, 60.0}) {
        const double psi = psi_deg * kDegToRad;
        const double a = std::abs(psi);
        ReducedShipParams hp;
        hp.roll_law = RollLaw::heading;
        hp.heading = test_functions();
        ReducedShipParams tp;  // (4.10) + (9.27) with the functions' values at |psi|
        tp.roll_law = RollLaw::timevarying;
        tp.k44 = hp.heading->kappa1;
        tp.k_phi3 = hp.heading->kappa4;
        tp.k_phi_t = hp.heading->kappa2(a);
        tp.alpha_phi = hp.heading->kappa3(a);
        tp.k_wphi = hp.heading->kappa5(a);
        tp.alpha_wphi = hp.heading->kappa6(a);
        if (psi < 0.0) {  // waves from port: the direct moment changes sign, sin(x + pi) = -sin(x)
            tp.alpha_wphi += kPi;
        }
        const ReducedShip hs(hp, head_seas(2.5)), ts(tp, head_seas(2.5));
        const auto x0 = hs.initial_state(u, psi, 2.0 * kDegToRad);
        const Series rh = simulate_roll(hs, x0, hold(x0), 0.05, 600.0);
        const Series rt = simulate_roll(ts, ts.initial_state(u, psi, 2.0 * kDegToRad), hold(x0), 0.05, 600.0);
        double max_diff = 0.0, max_roll = 0.0;
        for (std::size_t i = 0; i < rh.y.size(); ++i) {
            max_diff = std::max(max_diff, std::abs(rh.y[i] - rt.y[i]));
            max_roll = std::max(max_roll, std::abs(rh.y[i]));
        }
        INFO("psi " << psi_deg << " deg: max roll " << max_roll / kDegToRad << " deg, max difference " << max_diff
                    << " rad");
        // The two laws evaluate the same expression in a different order: rounding only (measured
        // 3e-15 rad); 1e-12 rad leaves room for the growth of rounding through the instability
        // while any wrong coefficient, sign or side would show at the 1e-3 rad level.
        CHECK(max_diff < 1e-12);
        // The case is not trivial: measured 40 deg (parametric, +-20 deg) and 13 deg (60 deg).
        CHECK(max_roll > 10.0 * kDegToRad);
    }
}

TEST_CASE("heading law without functions = timevarying law of the same coefficients", "[roll][heading]") {
    // No heading functions loaded (plant.heading_file empty): the heading law takes k44,
    // k_phi_t, alpha_phi, k_phi3, k_wphi, alpha_wphi and reference_wave_amplitude from the
    // params, here all changed from their defaults (k44 = 1.5e9 as in the review's
    // reproduction, where the heading law ran the Table 6.1 k44 = 1.7533e9 instead).
    ReducedShipParams tp;
    tp.roll_law = RollLaw::timevarying;
    tp.k44 = 1.5e9;
    tp.k_phi_t = 6.0e8;
    tp.alpha_phi = 0.4;
    tp.k_phi3 = 2.0e9;
    tp.k_wphi = 5.0e7;
    tp.alpha_wphi = 0.1;
    tp.reference_wave_amplitude = 2.0;
    ReducedShipParams hp = tp;
    hp.roll_law = RollLaw::heading;
    REQUIRE_FALSE(hp.heading.has_value());
    const ReducedShip hs(hp, head_seas(2.5)), ts(tp, head_seas(2.5));
    CHECK(hs.natural_roll_frequency() == ts.natural_roll_frequency());
    for (const double psi_deg : {0.0, 20.0, 60.0}) {  // waves from ahead or starboard
        INFO("psi " << psi_deg << " deg");
        auto x = hs.initial_state(6.0, psi_deg * kDegToRad, 0.2);
        x[ReducedShip::WavePhase] = 1.234;
        // SineSum::constant(v)(psi) = v sin(0 psi + pi/2) is v exactly, so the moments are the
        // same expressions in the same order: equal to the last bit.
        CHECK(hs.restoring_moment(x, 0.0) == ts.restoring_moment(x, 0.0));
        CHECK(hs.wave_roll_moment(x, 0.0) == ts.wave_roll_moment(x, 0.0));
    }
    // Waves from port: the spring is the same, the direct moment mirrored (as for fitted
    // functions, (5.8) is identified for one side).
    auto y = hs.initial_state(6.0, -20.0 * kDegToRad, 0.2);
    y[ReducedShip::WavePhase] = 1.234;
    CHECK(hs.restoring_moment(y, 0.0) == ts.restoring_moment(y, 0.0));
    CHECK(hs.wave_roll_moment(y, 0.0) == -ts.wave_roll_moment(y, 0.0));

    // Parametric roll at 7 m/s in head seas (omega_e/omega_phi = 2.13 with k44 = 1.5e9), 600 s:
    // the same roll.
    const auto x0 = hs.initial_state(7.0, 0.0, 2.0 * kDegToRad);
    const Series rh = simulate_roll(hs, x0, hold(x0), 0.05, 600.0);
    const Series rt = simulate_roll(ts, x0, hold(x0), 0.05, 600.0);
    double max_diff = 0.0, max_roll = 0.0;
    for (std::size_t i = 0; i < rh.y.size(); ++i) {
        max_diff = std::max(max_diff, std::abs(rh.y[i] - rt.y[i]));
        max_roll = std::max(max_roll, std::abs(rh.y[i]));
    }
    INFO("max roll " << max_roll / kDegToRad << " deg, max difference " << max_diff << " rad");
    CHECK(max_diff == 0.0);
    CHECK(max_roll > 10.0 * kDegToRad);

    // Functions that are set are validated; an empty set is refused by name.
    hp.heading = HeadingRollParams{};
    CHECK_THROWS_WITH(ReducedShip(hp, head_seas(2.5)), Catch::Contains("heading.kappa1"));
}
