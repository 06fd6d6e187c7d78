// The actuator monitor: the rudder and the shaft against models of (7.54) and (7.53).
#include <catch2/catch.hpp>

#include <cmath>

#include "detune/actuator_monitor.h"

namespace {
constexpr double kDeg = M_PI / 180.0;
}

TEST_CASE("actuator monitor: a healthy gear and shaft raise nothing, a stuck rudder is found") {
    dtn_actuator_monitor_params_t p;
    dtn_actuator_monitor_default_params(&p);
    dtn_actuator_monitor_state_t s;
    REQUIRE(dtn_actuator_monitor_init(&s, &p) == DTN_OK);
    // A healthy rudder that follows (7.54) exactly (simulated here at 10 substeps), a 10 deg
    // step command at t = 0 and back at 60 s; the shaft 2.0 -> 1.0 rev/s at 30 s.
    double rudder = 0.0, shaft = 2.0;
    for (int k = 0; k < 1200; ++k) {
        const double t = 0.1 * k;
        const double cmd = (t < 60.0) ? 10.0 * kDeg : 0.0, n_cmd = (t < 30.0) ? 2.0 : 1.0;
        REQUIRE(dtn_actuator_monitor_step(&s, &p, cmd, n_cmd, rudder, true, shaft, true) == DTN_OK);
        REQUIRE_FALSE(s.rudder_fault);
        REQUIRE_FALSE(s.shaft_fault);
        for (int i = 0; i < 10; ++i) {
            const double rate = std::max(-p.rudder_rate_max, std::min(p.rudder_rate_max, (cmd - rudder) / 5.0));
            rudder += rate * 0.01;
            shaft += (n_cmd - shaft) / 20.0 * 0.01;
        }
    }
    // The model and the plant agree to the Euler/substep discretisation error: far below 3 deg.
    CHECK(std::fabs(s.rudder_model - rudder) < 0.05 * kDeg);
    CHECK(std::fabs(s.shaft_model - shaft) < 0.005);

    // Now the gear sticks at 0 while 10 deg is commanded: the model, 10 (1 - e^(-t/5)) deg
    // (its rate, 2 deg/s at most, stays under the 2.3 deg/s limit), passes 3 deg at
    // -5 ln(0.7) = 1.78 s; 10 s of mismatch later, at 11.8 s, it is a fault.
    REQUIRE(dtn_actuator_monitor_init(&s, &p) == DTN_OK);
    double detected = -1.0;
    for (int k = 0; k < 300; ++k) {
        REQUIRE(dtn_actuator_monitor_step(&s, &p, 10.0 * kDeg, 2.0, 0.0, true, 2.0, true) == DTN_OK);
        if (detected < 0.0 && s.rudder_fault) detected = 0.1 * (k + 1);
    }
    CHECK(detected == Approx(-5.0 * std::log(0.7) + 10.0).margin(0.2));  // two 0.1 s cycles
    CHECK_FALSE(s.shaft_fault);
    // An invalid reading holds the timer (exactly: it neither grows nor resets); a fresh
    // agreeing one clears it. The command goes to 0 and the reading follows the model there.
    const double held_time = s.rudder_mismatch_time;
    REQUIRE(dtn_actuator_monitor_step(&s, &p, 0.0, 2.0, 0.0, false, 2.0, true) == DTN_OK);
    CHECK(s.rudder_mismatch_time == held_time);
    CHECK(s.rudder_fault);
    REQUIRE(dtn_actuator_monitor_step(&s, &p, 0.0, 2.0, s.rudder_model, true, 2.0, true) == DTN_OK);
    CHECK(s.rudder_mismatch_time == 0.0);
    CHECK_FALSE(s.rudder_fault);
    CHECK(dtn_actuator_monitor_step(&s, &p, NAN, 2.0, 0.0, true, 2.0, true) == DTN_ERR_INPUT);
    p.shaft_time = 0.0;
    CHECK(dtn_actuator_monitor_init(&s, &p) == DTN_ERR_RANGE);
}
