// Froude-Krylov heave force and pitch moment on a box barge in small regular head waves
// against the linear analytic result; convergence under mesh refinement; the fast cos/exp of
// the vertex loop against std::.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <vector>

#include "../../plant/src/fast_math.hpp"
#include "detune/plant/angle.hpp"
#include "detune/plant/panel_forces.hpp"
#include "test_helpers.hpp"

using namespace detune::plant;

namespace {
constexpr double kRho = 1025.0, kG = 9.81;
constexpr double L = 100.0, B = 20.0, D = 20.0, T = 10.0, kAmp = 0.01;

// Linear Froude-Krylov k_p (integral Psi n dA, outward n, body frame z down, origin on the
// waterline amidships) for zeta = a cos(w t + k x) (head seas, beta = pi):
//   k_p3 = rho g a B e^{-kT} (2/k) sin(kL/2) cos(wt),
//   k_p5 = rho g a B sin(wt) [e^{-kT} J - 2 I_z sin(kL/2)],
//   J = 2 (sin(kL/2)/k^2 - (L/2) cos(kL/2)/k),  I_z = (1 - e^{-kT}(1 + kT))/k^2
// (bottom: heave and pitch; bow and stern: pitch through the horizontal pressure force).
struct Fk {
    double heave_amp, pitch_amp;
};
Fk analytic(double k) {
    const double e = std::exp(-k * T), s = std::sin(k * L / 2), c = std::cos(k * L / 2);
    const double J = 2.0 * (s / (k * k) - 0.5 * L * c / k);
    const double Iz = (1.0 - e * (1.0 + k * T)) / (k * k);
    return {kRho * kG * kAmp * B * e * 2.0 / k * s, kRho * kG * kAmp * B * (e * J - 2.0 * Iz * s)};
}

// Relative error of the computed first-order heave force and pitch moment (both phases).
struct Err {
    double heave, pitch;
};
Err fk_error(double kL, int nx, PanelQuadrature quad = PanelQuadrature::linear) {
    const double k = kL / L;
    const RegularWave w = RegularWave::make(kAmp, 2.0 * kPi / k, kPi);
    const int nz = std::max(2, 2 * ((nx * 2 / 5 + 1) / 2));  // even: a grid line on the waterline
    const Mesh m = box_barge(L, B, D, nx, 2, nz, MeshFrame::z_up({L / 2, 0, T}));
    PanelForceOptions o;
    o.quadrature = quad;
    const PanelForceModel calm(m, WaveField::calm(), o), waves(m, WaveField::regular(w), o);
    const Eigen::Vector3d pn = Eigen::Vector3d::Zero();
    const Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    const Vector6d k0 = calm.evaluate(pn, R, 0.0);
    const double period = 2.0 * kPi / w.omega0();
    const Vector6d a = waves.evaluate(pn, R, 0.0) - k0;            // w t = 0
    const Vector6d b = waves.evaluate(pn, R, 0.25 * period) - k0;  // w t = pi/2
    const Fk f = analytic(k);
    return {std::hypot(a[2] - f.heave_amp, b[2]) / std::abs(f.heave_amp),
            std::hypot(a[4], b[4] - f.pitch_amp) / std::abs(f.pitch_amp)};
}
}  // namespace

TEST_CASE("Froude-Krylov: box barge heave and pitch within 2 % over kL 0.2-5", "[froude_krylov]") {
    // 64 panels along 100 m: k h <= 0.08, so the O((k h)^2) interpolation error is ~1e-3; the
    // second-order terms of a = 1 cm are O(k a) < 1e-3.
    for (double kL : {0.2, 0.5, 1.0, 2.0, 3.0, 4.0, 5.0}) {
        const Err e = fk_error(kL, 64);
        INFO("kL = " << kL << ": heave error " << e.heave << ", pitch error " << e.pitch);
        CHECK(e.heave < 0.02);
        CHECK(e.pitch < 0.02);
    }
}

TEST_CASE("Froude-Krylov: the error falls as O(h^2) under refinement", "[froude_krylov]") {
    const double kL = 5.0;
    std::vector<double> lh, lh_err, lp_err;
    for (int nx : {8, 16, 32, 64}) {
        const Err e = fk_error(kL, nx);
        std::printf("Froude-Krylov kL=5, nx=%3d: heave error %.3e, pitch error %.3e\n", nx, e.heave, e.pitch);
        lh.push_back(std::log(L / nx));
        lh_err.push_back(std::log(e.heave));
        lp_err.push_back(std::log(e.pitch));
    }
    const double oh = detune::plant::test::slope(lh, lh_err, -1e9, 1e9);
    const double op = detune::plant::test::slope(lh, lp_err, -1e9, 1e9);
    std::printf("Froude-Krylov observed order: heave %.2f, pitch %.2f\n", oh, op);
    // Linear interpolation of a smooth field: second order (allow 1.7-2.5 for the fit).
    CHECK(oh > 1.7);
    CHECK(oh < 2.5);
    CHECK(op > 1.7);
    CHECK(op < 2.5);
    // The thesis' corner-point rule also converges in force, but its moment is not exact for
    // the hydrostatic part; the calm part cancels in the difference, so check only heave.
    CHECK(fk_error(kL, 64, PanelQuadrature::corner_points).heave < 0.02);
}

TEST_CASE("fast cos/exp of the vertex loop match std:: to 1e-15", "[froude_krylov]") {
    double ec = 0.0, ee = 0.0;
    for (int i = -200000; i <= 200000; ++i) {
        const double x = i * 0.00123456789;  // |x| <= 247 rad
        ec = std::max(ec, std::abs(detail::fast_cos(x) - std::cos(x)));
    }
    for (int i = 0; i <= 200000; ++i) {
        const double x = -i * 0.0035;  // [-700, 0]
        ee = std::max(ee, std::abs(detail::fast_exp_nonpositive(x) - std::exp(x)) / std::exp(x));
    }
    CHECK(ec < 1e-15);
    CHECK(ee < 1e-15);
    CHECK(detail::nonnegative_part(-3.0) == 0.0);
    CHECK(detail::nonnegative_part(2.5) == 2.5);
    CHECK(!std::signbit(detail::nonnegative_part(-0.0)));
}
