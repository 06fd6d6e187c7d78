// Bridge reactions to faulty inputs (the firmware rows of the fault table in
// docs/faults.md): detection by the input monitor, the degraded source used,
// and no set-point jump when an input fails or returns.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>

#include "detune/bridge.h"
#include "fw_test_util.hpp"

using fwtest::kDeg;

namespace {

// A ship at 7.44 m/s, heading 0, rolling 4 deg at 0.317 rad/s; every sensor
// with a little noise (as real ones have: the freeze check relies on it).
struct Sea {
    std::mt19937_64 gen{11};
    std::normal_distribution<double> n{0.0, 1.0};
    double roll_amplitude = 4.0 * kDeg;
    dtn_bridge_inputs_t at(int64_t k) {
        const double t = 0.1 * static_cast<double>(k);
        dtn_bridge_inputs_t in;
        std::memset(&in, 0, sizeof in);
        in.utime_us = k * 100000LL;
        for (dtn_sample_header_t* h : {&in.mru.h, &in.gyro.h, &in.speedlog.h, &in.gnss.h, &in.shaft.h, &in.rudder.h}) {
            h->utime_us = in.utime_us;
            h->valid = true;
            h->fresh = true;
        }
        in.mru.roll = roll_amplitude * std::sin(0.317 * t) + 0.02 * kDeg * n(gen);
        in.mru.roll_rate = 0.01 * kDeg * n(gen);
        in.mru.yaw_rate = 0.01 * kDeg * n(gen);
        in.gyro.heading = 0.1 * kDeg * n(gen);
        in.speedlog.speed = 7.44 + 0.05 * n(gen);
        in.gnss.north = 7.44 * t + 1.5 * n(gen);
        in.gnss.sog = 7.44 + 0.05 * n(gen);
        in.gnss.cog = 0.3 * kDeg * n(gen);
        in.shaft.shaft_speed = 2.03 + 0.005 * n(gen);
        return in;
    }
};

struct Bridge {
    dtn_bridge_params_t p;
    dtn_bridge_state_t s;
    dtn_bridge_command_t cmd{}, prev{};
    dtn_bridge_status_t st{};
    double max_rudder_step = 0.0, max_shaft_step = 0.0;
    Bridge() { dtn_bridge_default_params(&p); }
    void step(const dtn_bridge_inputs_t& in) {
        prev = cmd;
        (void)dtn_bridge_step(&s, &p, &in, &cmd, &st);
        REQUIRE(std::isfinite(cmd.shaft_speed_setpoint));
        REQUIRE(std::isfinite(cmd.rudder_angle_setpoint));
        if (s.cycles > 1) {
            max_rudder_step =
                std::max(max_rudder_step, std::fabs(cmd.rudder_angle_setpoint - prev.rudder_angle_setpoint));
            max_shaft_step = std::max(max_shaft_step, std::fabs(cmd.shaft_speed_setpoint - prev.shaft_speed_setpoint));
        }
    }
    bool alarm(uint32_t a) const { return (st.alarms & a) != 0u; }
    bool fault(dtn_input_channel_t c, dtn_fault_kind_t k) const { return (st.input_faults[c] & (1u << k)) != 0u; }
    // Never a jump: every set-point within its rate limit, fault or not.
    void check_no_jumps() const {
        CHECK(max_rudder_step <= p.rudder_rate_max * p.dt * (1.0 + 1e-9));
        CHECK(max_shaft_step <= p.speed.n_dot_max * p.dt * (1.0 + 1e-9));
    }
};

}  // namespace

TEST_CASE("bridge faults: a clean noisy run raises no channel alarm") {
    Bridge b;
    Sea sea;
    sea.roll_amplitude = 1.0 * kDeg;  // below the 3 deg activation level
    REQUIRE(dtn_bridge_init(&b.s, &b.p) == DTN_OK);
    for (int64_t k = 0; k < 3000; ++k) {
        b.step(sea.at(k));
        REQUIRE((b.st.alarms & ~DTN_ALARM_SETPOINT_LIMIT) == 0u);
    }
    for (int c = 0; c < DTN_INPUT_COUNT; ++c) {
        CHECK(b.st.input_fault_count[c] == 0u);
    }
}

TEST_CASE("bridge faults: frozen MRU is detected after its freeze time and holds the detuning") {
    Bridge b;
    Sea sea;
    b.p.supervisor.kind = DTN_ACTIVATION_TIME;
    b.p.supervisor.activate_time = 10.0;
    REQUIRE(dtn_bridge_init(&b.s, &b.p) == DTN_OK);
    dtn_bridge_inputs_t frozen{};
    double detected = -1.0, u_d_at_fault = 0.0;
    for (int64_t k = 0; k < 1500; ++k) {
        auto in = sea.at(k);
        const double t = 0.1 * static_cast<double>(k);
        if (k == 600) frozen = in;
        if (t >= 60.0 && t < 90.0) in.mru = frozen.mru, in.mru.h = sea.at(k).mru.h;  // same values, fresh stamps
        b.step(in);
        if (detected < 0.0 && b.alarm(DTN_ALARM_MRU_FAULT)) {
            detected = t;
            u_d_at_fault = b.st.speed_setpoint;
        }
        if (t > 63.0 && t < 90.0) {
            REQUIRE(b.fault(DTN_INPUT_MRU, DTN_FAULT_FROZEN));
            REQUIRE(b.alarm(DTN_ALARM_DETUNING_HELD));
            REQUIRE(b.st.speed_setpoint == u_d_at_fault);  // held, not ramped further
        }
    }
    // Freeze time 2 s from the first repeated sample at 60 s; the check runs each 0.1 s cycle.
    CHECK(detected == Approx(62.1).margin(0.1 + 1e-9));
    CHECK(b.st.input_fault_count[DTN_INPUT_MRU] == 1u);
    CHECK_FALSE(b.alarm(DTN_ALARM_MRU_FAULT));  // recovered
    CHECK(b.st.speed_setpoint < u_d_at_fault);  // and the ramp went on
    b.check_no_jumps();
}

TEST_CASE("bridge faults: stale MRU after 0.5 s, the yaw rate comes from the gyro") {
    Bridge b;
    Sea sea;
    REQUIRE(dtn_bridge_init(&b.s, &b.p) == DTN_OK);
    double detected = -1.0;
    for (int64_t k = 0; k < 1200; ++k) {
        auto in = sea.at(k);
        const double t = 0.1 * static_cast<double>(k);
        if (t >= 30.0 && t < 80.0) in.mru.h.fresh = false, in.mru.h.utime_us = 299 * 100000LL;  // silent MRU
        b.step(in);
        if (detected < 0.0 && b.fault(DTN_INPUT_MRU, DTN_FAULT_STALE)) detected = t;
        if (t > 31.0 && t < 80.0) {
            REQUIRE(b.alarm(DTN_ALARM_MRU_FAULT));
            REQUIRE_FALSE(b.alarm(DTN_ALARM_NO_HEADING));  // still steering on the gyro
        }
    }
    // Last sample at 29.9 s: stale when more than 0.5 s old, i.e. at 30.5 s (+ one cycle).
    CHECK(detected == Approx(30.5).margin(0.1 + 1e-9));
    CHECK_FALSE(b.alarm(DTN_ALARM_MRU_FAULT));
    b.check_no_jumps();
}

TEST_CASE("bridge faults: stale tachometer or rudder indicator after 1 s raises SHAFT_FAULT or RUDDER_FAULT") {
    for (auto ch : {DTN_INPUT_SHAFT, DTN_INPUT_RUDDER}) {
        INFO("channel " << ch);
        const uint32_t alarm = ch == DTN_INPUT_SHAFT ? DTN_ALARM_SHAFT_FAULT : DTN_ALARM_RUDDER_FAULT;
        Bridge b;
        Sea sea;
        REQUIRE(dtn_bridge_init(&b.s, &b.p) == DTN_OK);
        double detected = -1.0, cleared = -1.0;
        for (int64_t k = 0; k < 1200; ++k) {
            auto in = sea.at(k);
            const double t = 0.1 * static_cast<double>(k);
            dtn_sample_header_t& h = ch == DTN_INPUT_SHAFT ? in.shaft.h : in.rudder.h;
            if (t >= 30.0 && t < 80.0) h.fresh = false, h.utime_us = 299 * 100000LL;  // silent from 29.9 s
            b.step(in);
            if (detected < 0.0 && b.alarm(alarm)) detected = t;
            if (detected > 0.0 && cleared < 0.0 && t >= 80.0 && !b.alarm(alarm)) cleared = t;
            if (t > 31.0 && t < 80.0) REQUIRE(b.fault(ch, DTN_FAULT_STALE));
        }
        // Last sample at 29.9 s, stale when more than 1 s old: at 30.9 s (+ one cycle).
        CHECK(detected == Approx(30.9).margin(0.1 + 1e-9));
        CHECK(cleared == Approx(80.0).margin(0.1 + 1e-9));  // healthy again with the first sample back
        b.check_no_jumps();                                 // a lost indicator moves no set-point
    }
}

TEST_CASE("bridge faults: a rudder or shaft that does not follow its command raises RUDDER_FAULT or SHAFT_FAULT") {
    // The actuator monitor's path (firmware/src/bridge/actuator_monitor.c), not the input
    // monitor's: the indicator and the tachometer stay fresh, noisy and in range. They agree
    // with the commands (~0 deg, ~2.03 rev/s) until 20 s, then read 5 deg and 1.5 rev/s: the
    // residuals, 5 deg and 0.53 rev/s, are beyond the 3 deg and 0.15 rev/s tolerances at
    // once, so the faults come their 10 s and 30 s later, at 30 s and 50 s (+ one 0.1 s cycle).
    Bridge b;
    Sea sea;
    REQUIRE(dtn_bridge_init(&b.s, &b.p) == DTN_OK);
    double rudder_at = -1.0, shaft_at = -1.0;
    for (int64_t k = 0; k < 600; ++k) {
        auto in = sea.at(k);
        const double t = 0.1 * static_cast<double>(k);
        if (t >= 20.0) {
            in.rudder.angle = 5.0 * kDeg + 0.05 * kDeg * sea.n(sea.gen);
            in.shaft.shaft_speed = 1.5 + 0.005 * sea.n(sea.gen);
        }
        b.step(in);
        if (rudder_at < 0.0 && b.alarm(DTN_ALARM_RUDDER_FAULT)) rudder_at = t;
        if (shaft_at < 0.0 && b.alarm(DTN_ALARM_SHAFT_FAULT)) shaft_at = t;
        REQUIRE(b.st.input_faults[DTN_INPUT_RUDDER] == 0u);  // the samples themselves are fine
        REQUIRE(b.st.input_faults[DTN_INPUT_SHAFT] == 0u);
    }
    CHECK(rudder_at == Approx(30.0).margin(0.1 + 1e-9));
    CHECK(shaft_at == Approx(50.0).margin(0.1 + 1e-9));
}

TEST_CASE("bridge faults: lost speed log -> GNSS speed, lost both -> shaft held") {
    Bridge b;
    Sea sea;
    REQUIRE(dtn_bridge_init(&b.s, &b.p) == DTN_OK);
    double detected = -1.0, shaft_held = 0.0;
    for (int64_t k = 0; k < 2000; ++k) {
        auto in = sea.at(k);
        const double t = 0.1 * static_cast<double>(k);
        if (t >= 20.0 && t < 150.0) in.speedlog.h.fresh = false, in.speedlog.h.utime_us = 199 * 100000LL;
        if (t >= 60.0 && t < 100.0) in.gnss.h.fresh = false, in.gnss.h.utime_us = 599 * 100000LL;
        b.step(in);
        if (detected < 0.0 && b.alarm(DTN_ALARM_SPEEDLOG_FAULT)) detected = t;
        if (t > 24.0 && t < 60.0) {
            REQUIRE(b.alarm(DTN_ALARM_SPEED_FROM_GNSS));
            REQUIRE_FALSE(b.alarm(DTN_ALARM_NO_SPEED));
            REQUIRE(b.s.measured_speed == in.gnss.sog);
        }
        if (t >= 63.2 && t < 100.0) {  // GNSS stale too (3 s timeout): no speed at all
            REQUIRE(b.alarm(DTN_ALARM_NO_SPEED));
            if (shaft_held == 0.0) shaft_held = b.cmd.shaft_speed_setpoint;
            REQUIRE(b.cmd.shaft_speed_setpoint == shaft_held);
        }
    }
    CHECK(detected == Approx(22.9).margin(0.1 + 1e-9));  // last sample 19.9 s + 3 s timeout
    CHECK_FALSE(b.alarm(DTN_ALARM_SPEEDLOG_FAULT | DTN_ALARM_NO_SPEED | DTN_ALARM_SPEED_FROM_GNSS));
    b.check_no_jumps();
}

TEST_CASE("bridge faults: lost gyro -> GNSS course, lost both -> rudder to midships at its rate limit") {
    Bridge b;
    Sea sea;
    REQUIRE(dtn_bridge_init(&b.s, &b.p) == DTN_OK);
    for (int64_t k = 0; k < 2000; ++k) {
        auto in = sea.at(k);
        const double t = 0.1 * static_cast<double>(k);
        in.gyro.heading += 5.0 * kDeg;  // heading error: the autopilot puts on rudder
        in.gnss.cog += 5.0 * kDeg;
        if (t >= 20.0 && t < 150.0) in.gyro.h.fresh = false, in.gyro.h.utime_us = 199 * 100000LL;
        if (t >= 60.0 && t < 150.0) in.gnss.h.fresh = false, in.gnss.h.utime_us = 599 * 100000LL;
        b.step(in);
        if (t > 21.1 && t < 60.0) {
            REQUIRE(b.alarm(DTN_ALARM_GYRO_FAULT));
            REQUIRE(b.alarm(DTN_ALARM_HEADING_FROM_GNSS));
            REQUIRE_FALSE(b.alarm(DTN_ALARM_NO_HEADING));
        }
        if (t > 63.1 && t < 150.0) REQUIRE(b.alarm(DTN_ALARM_NO_HEADING));
        if (t > 100.0 && t < 150.0) REQUIRE(b.cmd.rudder_angle_setpoint == 0.0);  // at midships after <= 15 s
    }
    b.check_no_jumps();
}

TEST_CASE("bridge faults: out-of-range and non-finite samples are refused and counted") {
    Bridge b;
    Sea sea;
    REQUIRE(dtn_bridge_init(&b.s, &b.p) == DTN_OK);
    for (int64_t k = 0; k < 100; ++k) {
        auto in = sea.at(k);
        if (k == 50) in.mru.roll = 80.0 * kDeg;  // beyond +-60 deg: a broken unit, not a ship
        if (k == 60) in.speedlog.speed = NAN;
        if (k == 70) in.gnss.sog = -1.0;
        b.step(in);
        if (k == 50) {
            CHECK(b.fault(DTN_INPUT_MRU, DTN_FAULT_RANGE));
            CHECK(b.alarm(DTN_ALARM_INPUT_REJECTED));
            CHECK(b.s.measured_roll != 80.0 * kDeg);
        }
        if (k == 60) CHECK(b.fault(DTN_INPUT_SPEEDLOG, DTN_FAULT_NOT_FINITE));
        if (k == 70) CHECK(b.fault(DTN_INPUT_GNSS, DTN_FAULT_RANGE));
    }
    CHECK(b.st.input_fault_count[DTN_INPUT_MRU] == 1u);
    CHECK(b.st.input_fault_count[DTN_INPUT_SPEEDLOG] == 1u);
    CHECK(b.st.input_fault_count[DTN_INPUT_GNSS] == 1u);
    CHECK(b.st.alarms == 0u);  // one refused sample does not make a channel unhealthy
}

TEST_CASE("bridge faults: lost MRU holds every law's set-points where the law left them") {
    // The held set-point is the law's own last one, not the speed controller's (which the
    // L1 loops of es_lcm bypass): with es_lcm the speed set-point must not jump back to the
    // nominal 7.44 m/s, i.e. into the resonance the law was leaving.
    for (auto law : {DTN_DETUNING_RAMP, DTN_DETUNING_ES, DTN_DETUNING_ES_LCM, DTN_DETUNING_MPC}) {
        INFO("law " << law);
        Bridge b;
        Sea sea;
        b.p.detuning = law;
        b.p.speed_law = dtn_bridge_default_speed_law(law);  // as the SIL's bridge.speed_law = "auto"
        dtn_bridge_derive_params(&b.p);                     // as the SIL does: the seekers' time scales and bounds
        REQUIRE(dtn_bridge_init(&b.s, &b.p) == DTN_OK);
        double held = -1.0, held_heading = 0.0;
        for (int64_t k = 0; k < 4000; ++k) {
            auto in = sea.at(k);
            const double t = 0.1 * static_cast<double>(k);
            if (t >= 300.0 && t < 350.0) in.mru.h.fresh = false, in.mru.h.utime_us = 2999 * 100000LL;
            b.step(in);
            if (t >= 301.0 && t < 350.0) {
                REQUIRE(b.alarm(DTN_ALARM_DETUNING_HELD));
                // The law's psi_d (the status reports the reference model's output, which
                // keeps converging on it).
                if (held < 0.0) held = b.st.speed_setpoint, held_heading = b.s.heading_setpoint;
                REQUIRE(b.st.speed_setpoint == held);
                REQUIRE(b.s.heading_setpoint == held_heading);
            }
        }
        CHECK(b.st.activation_time > 0.0);  // active before the outage (4 deg > 3 deg)
        // The law had moved the set-point, and that was held (measured at 300 s: 2.24, 0.99,
        // 0.68 m/s below the nominal for ramp, es, es_lcm; 0.12 m/s and 0.48 deg for the MPC,
        // which slows least because it also turns); 0.1 m/s is twice the speed log's noise.
        INFO("held speed set-point " << held << " m/s, heading " << held_heading * 180.0 / M_PI << " deg");
        CHECK(std::fabs(held - 7.44) > 0.1);
        b.check_no_jumps();
    }
}
