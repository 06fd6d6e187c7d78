// MONITOR -> ACTIVE supervisor (firmware/src/bridge/supervisor.c).
#include <catch2/catch.hpp>

#include <cmath>

#include "detune/supervisor.h"
#include "fw_test_util.hpp"

using fwtest::kDeg;

TEST_CASE("supervisor: init checks and defaults") {
    dtn_supervisor_params_t p;
    dtn_supervisor_state_t s;
    dtn_supervisor_default_params(&p);
    CHECK(p.activate_roll == Approx(3.0 * kDeg).epsilon(1e-12));
    CHECK(dtn_supervisor_init(&s, &p) == DTN_OK);
    CHECK_FALSE(s.active);
    CHECK(s.activation_time < 0.0);
    CHECK(dtn_supervisor_init(&s, nullptr) == DTN_ERR_NULL);
    dtn_supervisor_params_t q = p;
    q.activate_roll = 0.0;
    CHECK(dtn_supervisor_init(&s, &q) == DTN_ERR_RANGE);
    q = p;
    q.activate_time = NAN;
    CHECK(dtn_supervisor_init(&s, &q) == DTN_ERR_NOT_FINITE);
    q = p;
    q.kind = static_cast<dtn_activation_kind_t>(7);
    CHECK(dtn_supervisor_init(&s, &q) == DTN_ERR_RANGE);
}

TEST_CASE("supervisor: roll activation is latched and timed") {
    dtn_supervisor_params_t p;
    dtn_supervisor_state_t s;
    dtn_supervisor_default_params(&p);
    REQUIRE(dtn_supervisor_init(&s, &p) == DTN_OK);
    dtn_supervisor_output_t out{};
    REQUIRE(dtn_supervisor_step(&s, &p, true, 10.0, 2.9 * kDeg, &out) == DTN_OK);
    CHECK_FALSE(out.active);
    CHECK_FALSE(out.parametric_roll_alarm);
    CHECK(out.activation_time < 0.0);
    // Exactly at the level: not above it, no activation.
    REQUIRE(dtn_supervisor_step(&s, &p, true, 10.1, p.activate_roll, &out) == DTN_OK);
    CHECK_FALSE(out.active);
    REQUIRE(dtn_supervisor_step(&s, &p, true, 10.2, 3.1 * kDeg, &out) == DTN_OK);
    CHECK(out.active);
    CHECK(out.just_activated);
    CHECK(out.parametric_roll_alarm);
    CHECK(out.activation_time == 10.2);
    // Latched: the roll decays, the mode stays, the time is kept; the alarm clears.
    REQUIRE(dtn_supervisor_step(&s, &p, true, 500.0, 0.0, &out) == DTN_OK);
    CHECK(out.active);
    CHECK_FALSE(out.just_activated);
    CHECK_FALSE(out.parametric_roll_alarm);
    CHECK(out.activation_time == 10.2);
    // A NaN amplitude is reported and changes nothing.
    CHECK(dtn_supervisor_step(&s, &p, true, 501.0, NAN, &out) == DTN_ERR_INPUT);
    CHECK(out.active);
}

TEST_CASE("supervisor: time activation and detuning NONE never activates") {
    dtn_supervisor_params_t p;
    dtn_supervisor_state_t s;
    dtn_supervisor_default_params(&p);
    p.kind = DTN_ACTIVATION_TIME;
    p.activate_time = 300.0;
    REQUIRE(dtn_supervisor_init(&s, &p) == DTN_OK);
    dtn_supervisor_output_t out{};
    // A large roll does not activate the time kind, but raises the alarm.
    REQUIRE(dtn_supervisor_step(&s, &p, true, 299.9, 10.0 * kDeg, &out) == DTN_OK);
    CHECK_FALSE(out.active);
    CHECK(out.parametric_roll_alarm);
    REQUIRE(dtn_supervisor_step(&s, &p, true, 300.0, 0.0, &out) == DTN_OK);
    CHECK(out.active);
    CHECK(out.activation_time == 300.0);

    dtn_supervisor_default_params(&p);
    REQUIRE(dtn_supervisor_init(&s, &p) == DTN_OK);
    for (int k = 0; k < 100; ++k) {
        REQUIRE(dtn_supervisor_step(&s, &p, false, k * 10.0, 20.0 * kDeg, &out) == DTN_OK);
        CHECK_FALSE(out.active);
        CHECK(out.parametric_roll_alarm);
        CHECK(out.activation_time < 0.0);
    }
}
