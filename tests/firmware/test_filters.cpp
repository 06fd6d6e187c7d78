// Tustin-with-prewarp filters (firmware/src/math/filters.c) against the
// continuous transfer functions they discretise.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>

#include "detune/filters.h"
#include "fw_test_util.hpp"

using fwtest::kPi;
using cd = std::complex<double>;

namespace {

// Frequency of the Tustin-warped continuous response the discrete filter has
// at w: H_d(e^{jwT}) = H_c(j K tan(wT/2)), K = wc / tan(wc T / 2).
double warped(double w, double wc, double dt) {
    return wc / std::tan(0.5 * wc * dt) * std::tan(0.5 * w * dt);
}

}  // namespace

TEST_CASE("filters: init rejects bad params with the right code") {
    dtn_filter1_state_t s;
    dtn_filter1_params_t p;
    dtn_filter1_default_params(&p);
    CHECK(dtn_lowpass1_init(&s, &p) == DTN_OK);
    CHECK(dtn_lowpass1_init(nullptr, &p) == DTN_ERR_NULL);
    CHECK(dtn_highpass1_init(&s, nullptr) == DTN_ERR_NULL);
    p.dt = 0.0;
    CHECK(dtn_lowpass1_init(&s, &p) == DTN_ERR_DT);
    p.dt = NAN;
    CHECK(dtn_highpass1_init(&s, &p) == DTN_ERR_DT);
    p.dt = 0.1;
    p.omega_c = INFINITY;
    CHECK(dtn_lowpass1_init(&s, &p) == DTN_ERR_NOT_FINITE);
    p.omega_c = 0.0;
    CHECK(dtn_lowpass1_init(&s, &p) == DTN_ERR_RANGE);
    p.omega_c = kPi / 0.1;  // exactly Nyquist
    CHECK(dtn_lowpass1_init(&s, &p) == DTN_ERR_NYQUIST);
    p.omega_c = 0.99 * kPi / 0.1;
    CHECK(dtn_highpass1_init(&s, &p) == DTN_OK);

    dtn_lowpass2_state_t s2;
    dtn_lowpass2_params_t p2;
    dtn_lowpass2_default_params(&p2);
    CHECK(dtn_lowpass2_init(&s2, &p2) == DTN_OK);
    p2.zeta = 0.0;
    CHECK(dtn_lowpass2_init(&s2, &p2) == DTN_ERR_RANGE);
    p2.zeta = NAN;
    CHECK(dtn_lowpass2_init(&s2, &p2) == DTN_ERR_NOT_FINITE);
    p2.zeta = 0.7;
    p2.omega_n = 40.0;  // > pi / 0.1 = 31.4 rad/s
    CHECK(dtn_lowpass2_init(&s2, &p2) == DTN_ERR_NYQUIST);
}

TEST_CASE("filters: first-order low-pass step response and exact DC gain") {
    const double dt = 0.1, wc = 0.1;
    dtn_filter1_params_t p{dt, wc};
    dtn_filter1_state_t s;
    REQUIRE(dtn_lowpass1_init(&s, &p) == DTN_OK);
    double max_err_shifted = 0.0, max_err = 0.0, y = 0.0;
    for (int k = 0; k < 3000; ++k) {
        y = dtn_filter1_step(&s, 1.0);
        const double t = k * dt;
        max_err = std::fmax(max_err, std::fabs(y - (1.0 - std::exp(-wc * t))));
        max_err_shifted = std::fmax(max_err_shifted, std::fabs(y - (1.0 - std::exp(-wc * (t + 0.5 * dt)))));
    }
    // Tustin is the trapezoidal rule: a step at k = 0 is seen as a ramp over
    // the preceding sample, i.e. a step half a sample earlier. Against the
    // plain continuous response the error is therefore <= (dt/2) max|y'| =
    // wc dt / 2 = 5e-3; against the response shifted by dt/2 only the
    // O((wc dt)^2) = 1e-4 trapezoidal error remains (bounded by (wc dt)^2 / 4).
    CHECK(max_err <= 0.5 * wc * dt * 1.01);
    CHECK(max_err_shifted <= 0.25 * (wc * dt) * (wc * dt));
    // DC gain is exactly 1: after 300 s (30 time constants, e^-30 = 1e-13) y = 1.
    CHECK(y == Approx(1.0).margin(1e-12));
}

TEST_CASE("filters: first-order low-pass frequency response") {
    const double dt = 0.1, wc = 2.0 * kPi / (200 * dt);  // corner with a 200-sample period
    dtn_filter1_params_t p{dt, wc};
    dtn_filter1_state_t s;
    REQUIRE(dtn_lowpass1_init(&s, &p) == DTN_OK);
    auto step = [&](double u) { return dtn_filter1_step(&s, u); };
    // Settle 300 s = 94 time constants, so the transient (e^-94) is gone.
    SECTION("at the corner: exactly -3 dB and -45 deg (prewarp point)") {
        const auto gp = fwtest::frequency_response(step, wc, dt, 3000, 200);
        // Exact by construction; only rounding remains (~1e-13).
        CHECK(gp.gain == Approx(1.0 / std::sqrt(2.0)).margin(1e-9));
        CHECK(gp.phase == Approx(-kPi / 4.0).margin(1e-9));
    }
    SECTION("at 2 wc and 4 wc: the continuous response within the warping error") {
        for (int m : {100, 50}) {
            REQUIRE(dtn_lowpass1_init(&s, &p) == DTN_OK);
            const double w = 2.0 * kPi / (m * dt);
            const auto gp = fwtest::frequency_response(step, w, dt, 3000, static_cast<std::size_t>(m));
            const cd hc = wc / (cd(0.0, w) + wc);
            const cd hd = wc / (cd(0.0, warped(w, wc, dt)) + wc);
            // The discrete filter is exactly the warped continuous one...
            CHECK(gp.gain == Approx(std::abs(hd)).margin(1e-9));
            CHECK(gp.phase == Approx(std::arg(hd)).margin(1e-9));
            // ...which differs from the unwarped one by a relative frequency
            // error rel = (w^2 - wc^2) dt^2 / 12 (2.5e-4 at 2 wc, 1.2e-3 at 4 wc);
            // |H| ~ 1/w there, so the gain moves by up to rel, the phase by
            // w wc / (w^2 + wc^2) rel. Allow 1.2x the first-order estimate.
            const double rel = (w * w - wc * wc) * dt * dt / 12.0;
            CHECK(gp.gain == Approx(std::abs(hc)).epsilon(1.2 * rel));
            CHECK(gp.phase == Approx(std::arg(hc)).margin(1.2 * rel * w * wc / (w * w + wc * wc)));
        }
    }
}

TEST_CASE("filters: first-order high-pass corner and phase and zero DC gain") {
    const double dt = 0.1, wc = 2.0 * kPi / (400 * dt);
    dtn_filter1_params_t p{dt, wc};
    dtn_filter1_state_t s;
    REQUIRE(dtn_highpass1_init(&s, &p) == DTN_OK);
    auto step = [&](double u) { return dtn_filter1_step(&s, u); };
    const auto gp = fwtest::frequency_response(step, wc, dt, 4000, 400);
    CHECK(gp.gain == Approx(1.0 / std::sqrt(2.0)).margin(1e-9));  // -3 dB exactly (prewarp)
    CHECK(gp.phase == Approx(kPi / 4.0).margin(1e-9));            // +45 deg exactly

    const double w = 2.0 * kPi / (40 * dt);  // 10 wc
    REQUIRE(dtn_highpass1_init(&s, &p) == DTN_OK);
    const auto g2 = fwtest::frequency_response(step, w, dt, 4000, 40);
    const cd hc = cd(0.0, w) / (cd(0.0, w) + wc);
    // Relative warping (w dt)^2 / 12 = 2.1e-3 moves the phase by
    // wc w/(w^2+wc^2) * 2.1e-3 = 2e-4 rad and the gain by (wc/w)^2 * 2.1e-3 = 2e-5.
    CHECK(g2.gain == Approx(std::abs(hc)).epsilon(1e-4));
    CHECK(g2.phase == Approx(std::arg(hc)).margin(5e-4));

    // DC gain exactly 0: a constant input decays to 0 (e^(-wc t), t = 500 s -> 4e-35).
    REQUIRE(dtn_highpass1_init(&s, &p) == DTN_OK);
    double y = 1.0;
    for (int k = 0; k < 5000; ++k) {
        y = dtn_filter1_step(&s, 3.0);
    }
    CHECK(y == Approx(0.0).margin(1e-12));
    // reset puts it in that steady state at once.
    dtn_filter1_reset(&s, 3.0);
    CHECK(dtn_filter1_step(&s, 3.0) == Approx(0.0).margin(1e-15));
}

TEST_CASE("filters: second-order low-pass at and off its natural frequency and at DC") {
    const double dt = 0.1, zeta = 0.5;
    const double wn = 2.0 * kPi / (300 * dt);  // 0.209 rad/s, 300-sample period
    dtn_lowpass2_params_t p{dt, wn, zeta};
    dtn_lowpass2_state_t s;
    REQUIRE(dtn_lowpass2_init(&s, &p) == DTN_OK);
    auto step = [&](double u) { return dtn_lowpass2_step(&s, u); };
    // Settle 400 s: envelope e^(-zeta wn t) = e^-42.
    const auto gp = fwtest::frequency_response(step, wn, dt, 4000, 300);
    // H(j wn) = 1 / (2 j zeta): gain 1/(2 zeta) = 1, phase -90 deg, exact at the prewarp point.
    CHECK(gp.gain == Approx(1.0 / (2.0 * zeta)).margin(1e-9));
    CHECK(gp.phase == Approx(-kPi / 2.0).margin(1e-9));

    const double w = 2.0 * kPi / (60 * dt);  // 5 wn
    REQUIRE(dtn_lowpass2_init(&s, &p) == DTN_OK);
    const auto g2 = fwtest::frequency_response(step, w, dt, 4000, 60);
    const cd jw(0.0, w);
    const cd hc = wn * wn / (jw * jw + 2.0 * zeta * wn * jw + wn * wn);
    // Relative frequency warping (w^2 - wn^2) dt^2 / 12 = 9e-4; the gain
    // falls ~ w^-2 here, so its relative error is ~2x that: allow 3e-3.
    CHECK(g2.gain == Approx(std::abs(hc)).epsilon(3e-3));
    CHECK(g2.phase == Approx(std::arg(hc)).margin(1e-3));

    // Step: DC gain exactly 1; response = the continuous one shifted by dt/2
    // (trapezoidal rule, see the first-order test) within O((wn dt)^2).
    REQUIRE(dtn_lowpass2_init(&s, &p) == DTN_OK);
    const double wd = wn * std::sqrt(1.0 - zeta * zeta);
    double max_err = 0.0, y = 0.0;
    for (int k = 0; k < 6000; ++k) {
        y = dtn_lowpass2_step(&s, 1.0);
        const double t = (k + 0.5) * dt;
        const double yc = 1.0 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
        max_err = std::fmax(max_err, std::fabs(y - yc));
    }
    CHECK(max_err <= (wn * dt) * (wn * dt));  // 4.4e-4
    CHECK(y == Approx(1.0).margin(1e-12));
    dtn_lowpass2_reset(&s, -2.0);
    CHECK(dtn_lowpass2_step(&s, -2.0) == Approx(-2.0).margin(1e-12));
}

TEST_CASE("filters: non-finite input is ignored and huge input gives a finite output") {
    dtn_filter1_params_t p{0.1, 0.5};
    dtn_filter1_state_t s;
    REQUIRE(dtn_lowpass1_init(&s, &p) == DTN_OK);
    const double y1 = dtn_filter1_step(&s, 2.0);
    CHECK(dtn_filter1_step(&s, NAN) == y1);  // held exactly
    CHECK(dtn_filter1_step(&s, INFINITY) == y1);
    CHECK(std::isfinite(dtn_filter1_step(&s, 1.7e308)));
    dtn_lowpass2_params_t p2{0.1, 0.5, 0.7};
    dtn_lowpass2_state_t s2;
    REQUIRE(dtn_lowpass2_init(&s2, &p2) == DTN_OK);
    for (int k = 0; k < 100; ++k) {
        CHECK(std::isfinite(dtn_lowpass2_step(&s2, (k % 2) ? 1.7e308 : -1.7e308)));
    }
}
