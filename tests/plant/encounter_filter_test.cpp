// Wave phase (integral of the true omega_e) and the low-pass omega_e,f used by the Mathieu law.
#include <catch2/catch.hpp>
#include <cmath>

#include "test_helpers.hpp"

using namespace detune::plant;
using namespace detune::plant::test;
using S = ReducedShip;

namespace {
ReducedShipParams mathieu_params() {
    ReducedShipParams p;
    p.roll_law = RollLaw::mathieu;
    return p;
}
}  // namespace

TEST_CASE("omega_e,f converges to the true omega_e with the filter time constant", "[encounter]") {
    const ReducedShip ship(mathieu_params(), head_seas());
    auto x = ship.initial_state(7.44, 0.0, 0.0);
    const double we = ship.encounter_frequency(x);
    CHECK(x[S::OmegaEFiltered] == we);  // initialised to the initial omega_e
    x[S::OmegaEFiltered] = we - 0.05;
    Rk4<ReducedShip> rk;
    for (int i = 0; i < 1000; ++i) rk.step(ship, x, hold(x), i * 0.05, 0.05);  // T_f = 50 s
    // First-order lag: error e^{-1} of the initial one; RK4 relative error (1e-3)^4 / 120.
    CHECK(we - x[S::OmegaEFiltered] == Approx(0.05 * std::exp(-1.0)).epsilon(1e-9));
    for (int i = 1000; i < 5000; ++i) rk.step(ship, x, hold(x), i * 0.05, 0.05);  // 5 T_f total
    CHECK(we - x[S::OmegaEFiltered] == Approx(0.05 * std::exp(-5.0)).epsilon(1e-9));
}

TEST_CASE("omega_e,f lags a speed change and the wave phase follows the true omega_e", "[encounter]") {
    const ReducedShip ship(mathieu_params(), head_seas());
    auto x = ship.initial_state(7.44, 0.0, 0.0);
    Rk4<ReducedShip> rk;
    const double dt = 0.05;
    double phase_ref = 0.0;  // trapezoid of omega_e(u) along the trajectory
    double we_prev = ship.encounter_frequency(x);
    for (int i = 0; i < 6000; ++i) {  // 300 s of deceleration: shaft set-point to 1 rps
        rk.step(ship, x, {1.0, 0.0}, i * dt, dt);
        const double we = ship.encounter_frequency(x);
        phase_ref += 0.5 * dt * (we + we_prev);
        we_prev = we;
    }
    const double we = ship.encounter_frequency(x);
    CHECK(x[S::Surge] < 6.0);  // the ship has slowed down noticeably
    // Decelerating: the filtered value lags behind (is above) the true one.
    CHECK(x[S::OmegaEFiltered] > we);
    // Wave phase = integral of the true omega_e; trapezoid error ~ T dt^2 max|omega_e''| / 12
    // ~ 300 * 2.5e-3 * 1e-6 / 12 << 1e-6 rad.
    CHECK(x[S::WavePhase] == Approx(phase_ref).margin(1e-6));
}

TEST_CASE("restoring moment: each law uses its own phase argument", "[encounter][roll]") {
    ReducedShipParams p = mathieu_params();
    auto x = ReducedShip(p, head_seas()).initial_state(7.44, 0.0, 0.1);
    x[S::OmegaEFiltered] = 0.61;  // deliberately not omega_e
    x[S::WavePhase] = 1.234;
    const double t = 37.0, phi = 0.1;
    // (4.13): [k44 + k_phi_t cos(omega_e,f t + alpha_phi)] phi + k_phi3 phi^3, zeta0 = ref (2.5 m)
    const double mathieu = (p.k44 + p.k_phi_t * std::cos(0.61 * t + p.alpha_phi)) * phi + p.k_phi3 * phi * phi * phi;
    CHECK(ReducedShip(p, head_seas()).restoring_moment(x, t) == Approx(mathieu).epsilon(1e-14));
    // (4.12): uses the integrated phase instead.
    p.roll_law = RollLaw::timevarying;
    const double tv = (p.k44 + p.k_phi_t * std::cos(1.234 + p.alpha_phi)) * phi + p.k_phi3 * phi * phi * phi;
    CHECK(ReducedShip(p, head_seas()).restoring_moment(x, t) == Approx(tv).epsilon(1e-14));
    // (7.3)-(7.4): rho g nabla (GM_m + GM_a cos(phase)) phi + k_phi3 phi^3.
    p.roll_law = RollLaw::gm;
    const double gm = 1025.0 * 9.81 * 76468.0 * (1.91 + 0.84 * std::cos(1.234)) * phi + 2.9740e9 * phi * phi * phi;
    CHECK(ReducedShip(p, head_seas()).restoring_moment(x, t) == Approx(gm).epsilon(1e-14));
    // Amplitude scaling: half the reference wave halves the varying part.
    p.roll_law = RollLaw::timevarying;
    const double tv_half = (p.k44 + 0.5 * p.k_phi_t * std::cos(1.234 + p.alpha_phi)) * phi + p.k_phi3 * phi * phi * phi;
    CHECK(ReducedShip(p, head_seas(1.25)).restoring_moment(x, t) == Approx(tv_half).epsilon(1e-14));
}

TEST_CASE("direct wave moment (9.27) is off by default and enters when set", "[encounter][roll]") {
    ReducedShipParams p;
    const ReducedShip off(p, head_seas());
    auto x = off.initial_state(7.44, 0.0, 0.0);
    x[S::WavePhase] = 0.4;
    CHECK(off.wave_roll_moment(x, 0.0) == 0.0);
    p.k_wphi = 8.627e7;  // Table 9.1
    const ReducedShip on(p, head_seas());
    CHECK(on.wave_roll_moment(x, 0.0) == Approx(8.627e7 * std::sin(0.4 + 0.2741)).epsilon(1e-14));
    // Upright, at rest in roll: the only roll acceleration is the direct moment / m44.
    CHECK(on.derivative(x, hold(x), 0.0)[S::RollRate] ==
          Approx(8.627e7 * std::sin(0.4 + 0.2741) / 1.63e10).epsilon(1e-14));
}
