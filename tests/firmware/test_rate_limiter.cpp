// Rate limiter and saturation (firmware/src/math/rate_limiter.c): both exact.
#include <catch2/catch.hpp>

#include <cmath>

#include "detune/rate_limiter.h"

TEST_CASE("rate limiter: init checks") {
    dtn_rate_limiter_state_t s;
    dtn_rate_limiter_params_t p;
    dtn_rate_limiter_default_params(&p);
    CHECK(dtn_rate_limiter_init(&s, &p) == DTN_OK);
    CHECK(dtn_rate_limiter_init(nullptr, &p) == DTN_ERR_NULL);
    p.dt = -0.1;
    CHECK(dtn_rate_limiter_init(&s, &p) == DTN_ERR_DT);
    p.dt = 0.1;
    p.rate_max = 0.0;
    CHECK(dtn_rate_limiter_init(&s, &p) == DTN_ERR_RANGE);
    p.rate_max = NAN;
    CHECK(dtn_rate_limiter_init(&s, &p) == DTN_ERR_NOT_FINITE);
}

TEST_CASE("rate limiter: moves by exactly rate_max dt per step and reports its rate") {
    // 0.25 and 0.5 are binary fractions: every step below is exact in double.
    dtn_rate_limiter_params_t p{0.5, 0.25};  // step_max = 0.125
    dtn_rate_limiter_state_t s;
    REQUIRE(dtn_rate_limiter_init(&s, &p) == DTN_OK);
    CHECK(dtn_rate_limiter_step(&s, 3.0) == 3.0);  // first input passes through
    CHECK(s.rate == 0.0);
    CHECK(dtn_rate_limiter_step(&s, 4.0) == 3.125);
    CHECK(s.rate == 0.25);
    CHECK(dtn_rate_limiter_step(&s, 4.0) == 3.25);
    CHECK(dtn_rate_limiter_step(&s, 3.0) == 3.125);
    CHECK(s.rate == -0.25);
    CHECK(dtn_rate_limiter_step(&s, 3.0625) == 3.0625);  // within reach: exact
    CHECK(s.rate == -0.125);
    CHECK(dtn_rate_limiter_step(&s, NAN) == 3.0625);  // held
    CHECK(s.rate == 0.0);
    dtn_rate_limiter_reset(&s, -1.0);
    CHECK(dtn_rate_limiter_step(&s, 10.0) == -0.875);
    // A long ramp: after n steps the output is start + n step_max, to rounding.
    double y = 0.0;
    for (int k = 0; k < 1000; ++k) {
        y = dtn_rate_limiter_step(&s, 1e6);
    }
    CHECK(y == Approx(-0.875 + 1000 * 0.125).margin(1e-9));
    CHECK(std::isfinite(dtn_rate_limiter_step(&s, 1.7e308)));
}

TEST_CASE("saturation: exact clamp and NaN maps to the lower bound") {
    CHECK(dtn_saturate(0.3, -1.0, 1.0) == 0.3);
    CHECK(dtn_saturate(1.0, -1.0, 1.0) == 1.0);
    CHECK(dtn_saturate(1.0000001, -1.0, 1.0) == 1.0);
    CHECK(dtn_saturate(-7.0, -1.0, 1.0) == -1.0);
    CHECK(dtn_saturate(INFINITY, -1.0, 1.0) == 1.0);
    CHECK(dtn_saturate(-INFINITY, -1.0, 1.0) == -1.0);
    CHECK(dtn_saturate(NAN, -1.0, 1.0) == -1.0);
    CHECK(dtn_saturate(2.0, 2.0, 2.0) == 2.0);
}
