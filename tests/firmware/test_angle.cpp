// Angle wrap to (-pi, pi] and angle difference (firmware/src/math/angle.c).
#include <catch2/catch.hpp>

#include <cmath>

#include "detune/angle.h"
#include "fw_test_util.hpp"

using fwtest::kPi;

TEST_CASE("angle: wrap to the half-open interval from -pi to pi at the edges") {
    // The interval is half-open: +pi stays +pi, -pi maps to +pi.
    CHECK(dtn_wrap_pi(kPi) == kPi);
    CHECK(dtn_wrap_pi(-kPi) == kPi);
    CHECK(dtn_wrap_pi(0.0) == 0.0);
    CHECK(dtn_wrap_pi(1.0) == 1.0);
    CHECK(dtn_wrap_pi(-1.0) == -1.0);
    // 3 pi and -3 pi are pi modulo 2 pi; fmod of the rounded doubles is exact,
    // leaving only the rounding of 3 pi itself (~4.4e-16).
    CHECK(dtn_wrap_pi(3.0 * kPi) == Approx(kPi).margin(1e-15));
    CHECK(dtn_wrap_pi(-3.0 * kPi) == Approx(kPi).margin(1e-15));
    CHECK(dtn_wrap_pi(2.0 * kPi) == Approx(0.0).margin(1e-15));
    CHECK(dtn_wrap_pi(kPi + 0.1) == Approx(-kPi + 0.1).margin(1e-15));
    CHECK(dtn_wrap_pi(-kPi - 0.1) == Approx(kPi - 0.1).margin(1e-15));
    CHECK(dtn_wrap_pi(7.0 * 2.0 * kPi + 0.5) == Approx(0.5).margin(1e-14));
}

TEST_CASE("angle: huge and non-finite angles") {
    for (double a : {1e6, -1e6, 1e15, 1e300, -1e300, 1.7976931348623157e308}) {
        const double w = dtn_wrap_pi(a);
        CHECK(w > -kPi);
        CHECK(w <= kPi);
        // Same angle: sin and cos agree. For |a| = 1e6 the double 2 pi's
        // rounding (2.4e-16) times a/(2 pi) turns is ~4e-11; beyond ~1e15 the
        // input's own spacing exceeds 2 pi and only the range can be checked.
        if (std::fabs(a) <= 1e6) {
            CHECK(std::sin(w) == Approx(std::sin(a)).margin(1e-9));
            CHECK(std::cos(w) == Approx(std::cos(a)).margin(1e-9));
        }
    }
    CHECK(dtn_wrap_pi(NAN) == 0.0);
    CHECK(dtn_wrap_pi(INFINITY) == 0.0);
}

TEST_CASE("angle: difference is the shortest signed rotation") {
    const double d = fwtest::kDeg;
    CHECK(dtn_angle_diff(10 * d, 5 * d) == Approx(5 * d).margin(1e-15));
    CHECK(dtn_angle_diff(-179 * d, 179 * d) == Approx(2 * d).margin(1e-14));
    CHECK(dtn_angle_diff(179 * d, -179 * d) == Approx(-2 * d).margin(1e-14));
    CHECK(dtn_angle_diff(kPi, -kPi) == Approx(0.0).margin(1e-15));
    CHECK(dtn_angle_diff(1e300, 1e300) == 0.0);
}
