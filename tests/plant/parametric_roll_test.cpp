// Parametric roll of the timevarying law (4.10) at constant speed (= Mathieu equation):
// growth inside the first instability tongue, decay outside.
#include <catch2/catch.hpp>
#include <cmath>

#include <Eigen/Dense>

#include "test_helpers.hpp"

using namespace detune::plant;
using namespace detune::plant::test;

namespace {

// Linear damped Mathieu equation m phi'' + d phi' + (k + kt cos(we t + a)) phi = 0, written
// independently of ReducedShip, to get the exact Floquet exponent from its monodromy matrix.
struct PlainMathieu {
    using State = Eigen::Matrix<double, 2, 1>;
    struct Input {};
    double m, d, k, kt, we, a;
    State derivative(const State& x, const Input&, double t) const {
        return State(x[1], -(d * x[1] + (k + kt * std::cos(we * t + a)) * x[0]) / m);
    }
};

// Largest real part of the Floquet exponents [1/s].
double floquet_exponent(const PlainMathieu& eq) {
    const double period = 2.0 * kPi / eq.we;
    const int n = 4000;  // RK4 with we dt = 1.6e-3: monodromy error ~ 1e-13
    Eigen::Matrix2d mono;
    for (int c = 0; c < 2; ++c) {
        PlainMathieu::State x = PlainMathieu::State::Unit(c);
        Rk4<PlainMathieu> rk;
        for (int i = 0; i < n; ++i) rk.step(eq, x, {}, i * period / n, period / n);
        mono.col(c) = x;
    }
    const auto mu = mono.eigenvalues();
    return std::log(std::max(std::abs(mu[0]), std::abs(mu[1]))) / period;
}

ReducedShipParams linear_params() {
    ReducedShipParams p;  // timevarying law by default
    p.k_phi3 = 0.0;       // linear: the envelope grows exponentially without saturating
    return p;
}

PlainMathieu plain(const ReducedShipParams& p, double we) {
    return PlainMathieu{p.m44, p.d44, p.k44, p.k_phi_t, we, p.alpha_phi};
}

}  // namespace

TEST_CASE("parametric roll grows inside the first tongue (omega_e/omega_phi = 1.935)", "[roll][parametric]") {
    const ReducedShipParams p = linear_params();
    const ReducedShip ship(p, head_seas(2.5));
    const auto x0 = ship.initial_state(7.44, 0.0, 0.1 * kDegToRad);
    const double we = ship.encounter_frequency(x0);
    const double wphi = ship.natural_roll_frequency();
    CHECK(we / wphi == Approx(1.9353).margin(1e-4));  // 0.63471 / 0.32797

    const Series roll = simulate_roll(ship, x0, hold(x0), 0.05, 400.0);
    // Skip 100 s so the decaying Floquet mode (relative e^{-2(lambda + mu) t} ~ 2e-3) is gone.
    const double rate = envelope_rate(roll, 100.0, 400.0);
    CHECK(rate > 0.0);

    // Exact Floquet exponent of the same equation, integrated independently. 0.1 % covers the
    // peak-fit error: parabola-refined peaks (~1e-5) and the residual decaying Floquet mode
    // (< 2e-3 in amplitude at t = 100 s, shrinking, worth ~1e-5/s in slope).
    const double lambda = floquet_exponent(plain(p, we));
    CHECK(rate == Approx(lambda).epsilon(1e-3));

    // Multiple scales (6.17)-(6.25): with iota = 2 k_phi_t / (m44 we^2), kappa = 4 k44/(m44 we^2),
    // sqrt(kappa) = 1 - iota sigma, gamma = d44 we / (2 k_phi_t), linearising (6.21)-(6.22)
    // about the beta fixed point gives da/dtau = [sqrt(1/(4 kappa) - sigma^2) - gamma] a with
    // slow time tau = iota T = iota we t / 2.
    const double iota = 2.0 * p.k_phi_t / (p.m44 * we * we);
    const double kappa = 4.0 * p.k44 / (p.m44 * we * we);
    const double sigma = (1.0 - std::sqrt(kappa)) / iota;
    const double gamma = p.d44 * we / (2.0 * p.k_phi_t);
    const double ms = (std::sqrt(1.0 / (4.0 * kappa) - sigma * sigma) - gamma) * iota * we / 2.0;
    CHECK(ms == Approx(0.02404).epsilon(1e-3));  // hand calculation
    // The estimate is first order in iota = 0.217. The O(iota) correction enters the tongue
    // position (sigma), not the growth rate at this detuning, so the remaining error is
    // O(iota^2) ~ 5 % (observed 0.6 %); 10 % tests sign and magnitude honestly.
    CHECK(rate == Approx(ms).epsilon(0.10));
}

TEST_CASE("parametric roll decays outside the tongue (omega_e/omega_phi = 1.6)", "[roll][parametric]") {
    const ReducedShipParams p = linear_params();
    const ReducedShip ship(p, head_seas(2.5));
    const RegularWave& w = ship.wave();
    const double wphi = ship.natural_roll_frequency();
    const double u = (1.6 * wphi - w.omega0()) / w.wave_number();  // 2.522 m/s
    const auto x0 = ship.initial_state(u, 0.0, 1.0 * kDegToRad);
    CHECK(ship.encounter_frequency(x0) / wphi == Approx(1.6).epsilon(1e-12));

    const Series roll = simulate_roll(ship, x0, hold(x0), 0.05, 600.0);
    const double rate = envelope_rate(roll, 0.0, 600.0);
    // Outside the tongue phi = e^{-mu t} y(t) with y a bounded (quasi-periodic) solution of an
    // undamped Hill equation, so the Floquet exponent is exactly -mu = -d44 / (2 m44).
    const double mu = p.d44 / (2.0 * p.m44);  // 7.6e-3 1/s
    CHECK(floquet_exponent(plain(p, ship.encounter_frequency(x0))) == Approx(-mu).epsilon(1e-6));
    // The quasi-periodic beating of y modulates the peaks by O(10 %), worth ~ +-0.1/600 s in
    // slope after the fit: 10 % of mu.
    CHECK(rate == Approx(-mu).epsilon(0.1));
    const Series pk = positive_peaks(roll);
    CHECK(pk.y.back() < 0.05 * pk.y.front());  // e^{-mu 600} = 0.01, beating allows x5
}

TEST_CASE("mathieu law with settled omega_e,f reproduces the timevarying law at constant speed", "[roll][parametric]") {
    // At constant u and psi, integral(omega_e dt) = omega_e t, so (4.10) and (4.11) coincide (4.1.1).
    ReducedShipParams tv;  // with the cubic term: saturating parametric roll
    ReducedShipParams ma = tv;
    ma.roll_law = RollLaw::mathieu;
    const ReducedShip a(tv, head_seas(2.5)), b(ma, head_seas(2.5));
    const auto x0 = a.initial_state(7.44, 0.0, 0.5 * kDegToRad);
    const Series ra = simulate_roll(a, x0, hold(x0), 0.05, 600.0);
    const Series rb = simulate_roll(b, x0, hold(x0), 0.05, 600.0);
    double max_roll = 0.0, max_diff = 0.0;
    for (std::size_t i = 0; i < ra.y.size(); ++i) {
        max_roll = std::max(max_roll, std::abs(ra.y[i]));
        max_diff = std::max(max_diff, std::abs(ra.y[i] - rb.y[i]));
    }
    CHECK(max_roll > 10.0 * kDegToRad);  // fully developed parametric roll (Figure 4.1: ~20 deg)
    CHECK(max_roll < 40.0 * kDegToRad);  // bounded by k_phi3
    // Only round-off differs (omega_e t vs. its RK4 integral, both exact for a constant): the
    // unstable growth amplifies 1e-16 by e^{0.024 t}, so 1e-9 rad is generous.
    CHECK(max_diff < 1e-9);
}
