// Chapter 6 ramp detuning (6.10)-(6.12) (firmware/src/control/ramp.c).
#include <catch2/catch.hpp>

#include <cmath>

#include "detune/ramp.h"
#include "fw_test_util.hpp"

using fwtest::kPi;

TEST_CASE("ramp: init checks") {
    dtn_ramp_params_t p;
    dtn_ramp_state_t s;
    dtn_ramp_default_params(&p);
    CHECK(dtn_ramp_init(&s, &p) == DTN_OK);
    CHECK(dtn_ramp_init(nullptr, &p) == DTN_ERR_NULL);
    dtn_ramp_params_t q = p;
    q.dt = INFINITY;
    CHECK(dtn_ramp_init(&s, &q) == DTN_ERR_DT);
    q = p;
    q.eps = NAN;
    CHECK(dtn_ramp_init(&s, &q) == DTN_ERR_NOT_FINITE);
    q = p;
    q.duration = -1.0;
    CHECK(dtn_ramp_init(&s, &q) == DTN_ERR_RANGE);
    q = p;
    q.min_abs_cos = 0.0;
    CHECK(dtn_ramp_init(&s, &q) == DTN_ERR_RANGE);
    q = p;
    q.u_min = 13.0;
    CHECK(dtn_ramp_init(&s, &q) == DTN_ERR_ORDER);
}

TEST_CASE("ramp: scenario 1 of Table 6.2 from 7.44 to 5.14 m/s over 288 s") {
    dtn_ramp_params_t p;
    dtn_ramp_state_t s;
    dtn_ramp_default_params(&p);
    REQUIRE(dtn_ramp_init(&s, &p) == DTN_OK);
    const dtn_sea_t sea{0.4684, 9.81, kPi};  // head seas at psi = 0
    const double kw = 0.4684 * 0.4684 / 9.81;
    dtn_ramp_output_t out{};

    // Inactive: passes the nominal speed through.
    REQUIRE(dtn_ramp_step(&s, &p, &sea, false, 7.44, 0.0, &out) == DTN_OK);
    CHECK(out.speed_setpoint == 7.44);
    CHECK_FALSE(out.active);

    const double we0 = 0.4684 + kw * 7.44;  // (7.16) at the set-points, = 0.6348 rad/s
    for (int k = 0; k <= 4000; ++k) {
        // u_ref changes after activation: it must be ignored (latched omega_e,0).
        REQUIRE(dtn_ramp_step(&s, &p, &sea, true, 7.44 + 0.01 * k, 0.0, &out) == DTN_OK);
        const double t = k * p.dt;                            // t - t1
        const double we = we0 + p.eps * std::fmin(t, 288.0);  // (6.11)
        // The step count k dt is exact up to the rounding of 0.1: 1e-12.
        REQUIRE(out.omega_e_desired == Approx(we).margin(1e-12));
        // (6.12), head seas: u = (omega_e - omega_0) / k_w.
        REQUIRE(out.speed_setpoint == Approx((we - 0.4684) / kw).margin(1e-9));
        if (k == 0) {
            CHECK(out.speed_setpoint == Approx(7.44).margin(1e-12));
        }
        if (k == 1440) {  // half-way: linear in omega_e, hence in u
            CHECK(out.speed_setpoint == Approx(0.5 * (7.44 + 5.1364)).margin(1e-3));
        }
    }
    // End of the ramp: omega_e,1 = 0.6348 - 0.0515 = 0.5833 (Table 6.2: 0.5831)
    // and u = 5.1364 m/s (Table 6.2: 5.14, rounded to 0.01): within 0.02 m/s.
    CHECK(out.omega_e_desired == Approx(0.5831).margin(5e-4));
    CHECK(out.speed_setpoint == Approx(5.14).margin(0.02));
    // The deceleration is eps / k_w = 0.008 m/s^2 (Table 6.2, v1_max).
    CHECK(std::fabs(p.eps) / kw == Approx(0.008).epsilon(0.001));
    CHECK_FALSE(out.limited);
}

TEST_CASE("ramp: clamps to u_min and has no authority in beam seas and disarms when inactive") {
    dtn_ramp_params_t p;
    dtn_ramp_state_t s;
    dtn_ramp_default_params(&p);
    p.duration = 2000.0;  // would reach u = 7.44 - 16 m/s
    REQUIRE(dtn_ramp_init(&s, &p) == DTN_OK);
    const dtn_sea_t sea{0.4684, 9.81, kPi};
    dtn_ramp_output_t out{};
    for (int k = 0; k < 20000; ++k) {
        REQUIRE(dtn_ramp_step(&s, &p, &sea, true, 7.44, 0.0, &out) == DTN_OK);
    }
    CHECK(out.speed_setpoint == p.u_min);
    CHECK(out.limited);

    // Heading 90 deg off the waves: cos = 0 -> DTN_ERR_GEOMETRY, u held.
    const double held = out.speed_setpoint;
    CHECK(dtn_ramp_step(&s, &p, &sea, true, 7.44, kPi / 2.0, &out) == DTN_ERR_GEOMETRY);
    CHECK(out.speed_setpoint == held);
    CHECK(dtn_ramp_step(&s, &p, &sea, true, 7.44, NAN, &out) == DTN_ERR_INPUT);
    CHECK(out.speed_setpoint == held);

    // Inactive again: disarmed; the next activation latches a new omega_e,0.
    REQUIRE(dtn_ramp_step(&s, &p, &sea, false, 6.0, 0.0, &out) == DTN_OK);
    CHECK(out.speed_setpoint == 6.0);
    REQUIRE(dtn_ramp_step(&s, &p, &sea, true, 6.0, 0.0, &out) == DTN_OK);
    CHECK(out.speed_setpoint == Approx(6.0).margin(1e-12));
}
