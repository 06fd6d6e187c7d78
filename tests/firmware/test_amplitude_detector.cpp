// Limit-cycle amplitude detector of Figure 7.18 (firmware/src/observers/).
#include <catch2/catch.hpp>

#include <cmath>

#include "detune/amplitude_detector.h"
#include "fw_test_util.hpp"

using fwtest::kDeg;

TEST_CASE("amplitude detector: init checks") {
    dtn_amplitude_detector_params_t p;
    dtn_amplitude_detector_state_t s;
    dtn_amplitude_detector_default_params(&p);
    CHECK(dtn_amplitude_detector_init(&s, &p) == DTN_OK);
    CHECK(dtn_amplitude_detector_init(&s, nullptr) == DTN_ERR_NULL);
    p.omega_h = 100.0;
    CHECK(dtn_amplitude_detector_init(&s, &p) == DTN_ERR_NYQUIST);
    dtn_amplitude_detector_default_params(&p);
    p.omega_l = -1.0;
    CHECK(dtn_amplitude_detector_init(&s, &p) == DTN_ERR_RANGE);
    dtn_amplitude_detector_default_params(&p);
    p.input_max = NAN;
    CHECK(dtn_amplitude_detector_init(&s, &p) == DTN_ERR_NOT_FINITE);
    dtn_amplitude_detector_default_params(&p);
    p.dt = 0.0;
    CHECK(dtn_amplitude_detector_init(&s, &p) == DTN_ERR_DT);
}

TEST_CASE("amplitude detector: 5 deg roll at 0.33 rad/s is read as 5 deg") {
    dtn_amplitude_detector_params_t p;
    dtn_amplitude_detector_state_t s;
    dtn_amplitude_detector_default_params(&p);
    REQUIRE(dtn_amplitude_detector_init(&s, &p) == DTN_OK);
    const double a = 5.0 * kDeg, w = 0.33, dt = p.dt;
    double lo = 1e9, hi = -1e9, a_at_100 = 0.0;
    for (int k = 0; k < 8000; ++k) {                               // 800 s
        const double phi = a * std::sin(w * k * dt) + 2.0 * kDeg;  // plus a 2 deg constant heel
        dtn_status_t st = DTN_ERR_NULL;
        const double A = dtn_amplitude_detector_step(&s, &p, phi, &st);
        REQUIRE(st == DTN_OK);
        if (k == 1000) {
            a_at_100 = A;
        }
        if (k >= 5000) {  // after 500 s: HP heel transient e^(-0.02*500) = 5e-5 of 2 deg
            lo = std::fmin(lo, A);
            hi = std::fmax(hi, A);
        }
    }
    // Expected error after settling, from the design (header):
    //   HP gain at 0.33 rad/s: 1/sqrt(1 + (0.02/0.33)^2) - 1 = -0.18 %;
    //   LP2 gain at the 2w = 0.66 rad/s ripple: 0.08^2/|0.08^2 - 0.66^2 + j 2 0.707 0.08 0.66|
    //     = 1.47 % of a^2/2, i.e. +-0.74 % on A (sqrt halves it).
    // So A in [0.9908, 1.0056] a; allow [0.985, 1.012] a for the Tustin warping
    // and the residual of the heel transient.
    CHECK(lo >= 0.985 * a);
    CHECK(hi <= 1.012 * a);
    // The ripple is really there and of the predicted size (+-0.74 % -> 1.5 % p-p).
    CHECK((hi - lo) / a == Approx(0.0147).epsilon(0.2));
    // After 100 s (1.4x the 70 s 2 %-settling time quoted) it is within 5 %.
    CHECK(a_at_100 == Approx(a).epsilon(0.05));
}

TEST_CASE("amplitude detector: NaN held and huge inputs finite and never negative") {
    dtn_amplitude_detector_params_t p;
    dtn_amplitude_detector_state_t s;
    dtn_amplitude_detector_default_params(&p);
    REQUIRE(dtn_amplitude_detector_init(&s, &p) == DTN_OK);
    double A = 0.0;
    for (int k = 0; k < 500; ++k) {
        A = dtn_amplitude_detector_step(&s, &p, 0.1 * std::sin(0.3 * k * 0.1), nullptr);
    }
    dtn_status_t st = DTN_OK;
    CHECK(dtn_amplitude_detector_step(&s, &p, NAN, &st) == A);
    CHECK(st == DTN_ERR_INPUT);
    for (int k = 0; k < 2000; ++k) {
        const double x = (k % 3 == 0) ? 1.7e308 : ((k % 3 == 1) ? -1.7e308 : 0.0);
        A = dtn_amplitude_detector_step(&s, &p, x, nullptr);
        REQUIRE(std::isfinite(A));
        REQUIRE(A >= 0.0);
        // Clipped to +-pi/2: the HP output is within 2 pi/2, its square
        // within pi^2, so the amplitude is bounded by sqrt(2) pi (plus LP overshoot).
        REQUIRE(A <= 2.0 * std::sqrt(2.0) * 3.1416);
    }
}
