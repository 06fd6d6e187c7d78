// The composed bridge cycle (firmware/src/bridge/bridge.c).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "detune/bridge.h"
#include "fw_test_util.hpp"

using fwtest::kDeg;
using fwtest::kPi;

namespace {

dtn_bridge_inputs_t make_inputs(int64_t utime_us, double roll, double yaw_rate, double heading, double speed) {
    dtn_bridge_inputs_t in;
    std::memset(&in, 0, sizeof in);
    in.utime_us = utime_us;
    for (dtn_sample_header_t* h : {&in.mru.h, &in.gyro.h, &in.speedlog.h, &in.gnss.h, &in.shaft.h, &in.rudder.h}) {
        h->utime_us = utime_us;
        h->valid = true;
        h->fresh = true;
    }
    in.mru.roll = roll;
    in.mru.yaw_rate = yaw_rate;
    in.gyro.heading = heading;
    in.speedlog.speed = speed;
    in.gnss.sog = speed;  // a consistent GNSS, for the fallbacks
    in.gnss.cog = heading;
    // The tachometer reads the steady shaft speed of 7.44 m/s (the actuator monitor
    // compares it with the commands; only the nominal-condition test asserts no alarm).
    in.shaft.shaft_speed = 2.0278885439;
    return in;
}

struct Bridge {
    dtn_bridge_params_t p;
    dtn_bridge_state_t s;
    dtn_bridge_command_t cmd{};
    dtn_bridge_status_t st{};
    Bridge() {
        dtn_bridge_default_params(&p);
        // These tests feed noise-free, often constant signals, which a real
        // sensor never gives: freeze detection is tested on its own below.
        for (auto& c : p.inputs.channel) {
            c.freeze_time = 0.0;
        }
    }
    dtn_status_t init() { return dtn_bridge_init(&s, &p); }
    dtn_status_t step(const dtn_bridge_inputs_t& in) { return dtn_bridge_step(&s, &p, &in, &cmd, &st); }
};

bool all_finite(const dtn_bridge_command_t& c, const dtn_bridge_status_t& s) {
    const double v[] = {c.shaft_speed_setpoint, c.rudder_angle_setpoint, s.roll_amplitude,
                        s.omega_e_estimate,     s.omega_e_desired,       s.omega_0,
                        s.freq_ratio_estimate,  s.speed_setpoint,        s.heading_setpoint,
                        s.thrust_demand,        s.activation_time};
    for (double x : v) {
        if (!std::isfinite(x)) {
            return false;
        }
    }
    return true;
}

}  // namespace

TEST_CASE("bridge: defaults and status names") {
    Bridge b;
    REQUIRE(b.init() == DTN_OK);
    // sqrt(1.7533e9 / 1.63e10) = 0.32797 rad/s.
    CHECK(b.p.omega_phi == Approx(0.328).margin(5e-4));
    CHECK(b.p.dt == 0.1);
    CHECK(std::strcmp(dtn_status_name(DTN_OK), "ok") == 0);
    for (int c = 0; c <= 9; ++c) {
        CHECK(std::strlen(dtn_status_name(static_cast<dtn_status_t>(c))) > 0);
    }
    CHECK(std::strcmp(dtn_status_name(static_cast<dtn_status_t>(99)), "unknown status") == 0);
}

TEST_CASE("bridge: init rejects bad params with the right code") {
    auto code = [](auto mutate) {
        Bridge b;
        mutate(b.p);
        return b.init();
    };
    Bridge b;
    CHECK(dtn_bridge_init(nullptr, &b.p) == DTN_ERR_NULL);
    CHECK(dtn_bridge_init(&b.s, nullptr) == DTN_ERR_NULL);
    CHECK(code([](auto& p) { p.dt = 0.0; }) == DTN_ERR_DT);
    CHECK(code([](auto& p) { p.speed.dt = 0.2; }) == DTN_ERR_DT);  // sub-module dt differs
    // ... for every sub-module dtn_bridge_set_dt sets, the Chapter 7 ones included.
    CHECK(code([](auto& p) { p.lces.detector.dt = 0.2; }) == DTN_ERR_DT);
    CHECK(code([](auto& p) { p.lces.es.dt = 0.2; }) == DTN_ERR_DT);
    CHECK(code([](auto& p) { p.l1_speed.dt = 0.2; }) == DTN_ERR_DT);
    CHECK(code([](auto& p) { p.l1_heading.dt = 0.2; }) == DTN_ERR_DT);
    // The ES objective (7.29) must put the resonance at the bridge's omega_phi (the defaults
    // do; dtn_bridge_derive_params keeps them so when omega_phi changes).
    CHECK(code([](auto& p) {
              p.detuning = DTN_DETUNING_ES;
              dtn_bridge_derive_params(&p);
          }) == DTN_OK);
    CHECK(code([](auto& p) {
              p.detuning = DTN_DETUNING_ES;
              dtn_bridge_derive_params(&p);
              p.es.cost.omega_phi = 0.3012;
          }) == DTN_ERR_RANGE);
    CHECK(code([](auto& p) { dtn_bridge_set_dt(&p, 0.05); }) == DTN_OK);
    CHECK(code([](auto& p) { p.omega_0 = NAN; }) == DTN_ERR_NOT_FINITE);
    CHECK(code([](auto& p) { p.omega_0 = 0.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& p) { p.gravity = -9.81; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& p) { p.detuning = static_cast<dtn_detuning_kind_t>(5); }) == DTN_ERR_RANGE);
    CHECK(code([](auto& p) { p.nominal_speed = 15.0; }) == DTN_ERR_RANGE);  // > u_d_max 12
    CHECK(code([](auto& p) { p.heading.k_d = 4.0; }) == DTN_ERR_RANGE);     // (7.44) unstable
    CHECK(code([](auto& p) { p.amplitude.omega_l = 40.0; }) == DTN_ERR_NYQUIST);
    CHECK(code([](auto& p) { p.amplitude.omega_l = 0.5; }) == DTN_ERR_TIME_SCALE);  // > omega_phi
    CHECK(code([](auto& p) { p.speed.n_min = 3.0; }) == DTN_ERR_ORDER);
    CHECK(code([](auto& p) { p.supervisor.activate_roll = -1.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& p) { p.ramp.eps = -1e-3; }) == DTN_ERR_TIME_SCALE);  // needs 0.045 m/s^2
    // Table 6.2 with omega_0 from lambda = 281 m: the ramp needs 0.0080004 m/s^2
    // against a 0.008 limit, inside the 5 % slack: accepted.
    CHECK(code([](auto& p) {
              p.omega_0 = std::sqrt(9.81 * 2.0 * kPi / 281.0);
              p.speed.u_dot_max = 0.008;
          }) == DTN_OK);
    CHECK(code([](auto& p) { p.speed.u_dot_max = 0.0075; }) == DTN_ERR_TIME_SCALE);  // 0.008 > 1.05 * 0.0075
    CHECK(code([](auto& p) { p.wave_direction = kPi / 2.0; }) == DTN_ERR_GEOMETRY);  // beam seas
    CHECK(code([](auto& p) {
              p.wave_direction = kPi / 2.0;
              p.detuning = DTN_DETUNING_NONE;  // monitor only: beam seas are fine
          }) == DTN_OK);
}

TEST_CASE("bridge: init says which parameter it refused") {
    // One mutation per check: the status and the parameter (group) init reports in
    // state.refused, from which the SIL names the scenario keys (bridge_params.cpp).
    struct Case {
        const char* what;
        void (*mutate)(dtn_bridge_params_t&);
        dtn_status_t status;
        dtn_bridge_param_t refused;
    };
    const Case cases[] = {
        {"defaults", [](dtn_bridge_params_t&) {}, DTN_OK, DTN_BRIDGE_PARAM_NONE},
        {"dt 0", [](dtn_bridge_params_t& p) { p.dt = 0.0; }, DTN_ERR_DT, DTN_BRIDGE_PARAM_DT},
        {"speed dt", [](dtn_bridge_params_t& p) { p.speed.dt = 0.2; }, DTN_ERR_DT, DTN_BRIDGE_PARAM_DT},
        {"mission start < 0", [](dtn_bridge_params_t& p) { p.mission_change_start = -1.0; }, DTN_ERR_RANGE,
         DTN_BRIDGE_PARAM_MISSION},
        {"nominal heading NaN", [](dtn_bridge_params_t& p) { p.nominal_heading = NAN; }, DTN_ERR_NOT_FINITE,
         DTN_BRIDGE_PARAM_NOMINAL},
        {"omega_0 NaN", [](dtn_bridge_params_t& p) { p.omega_0 = NAN; }, DTN_ERR_NOT_FINITE, DTN_BRIDGE_PARAM_SEA},
        {"gravity < 0", [](dtn_bridge_params_t& p) { p.gravity = -9.81; }, DTN_ERR_RANGE, DTN_BRIDGE_PARAM_SEA},
        {"omega_phi 0", [](dtn_bridge_params_t& p) { p.omega_phi = 0.0; }, DTN_ERR_RANGE, DTN_BRIDGE_PARAM_OMEGA_PHI},
        {"fused ratio 0", [](dtn_bridge_params_t& p) { p.fused_bound_ratio = 0.0; }, DTN_ERR_RANGE,
         DTN_BRIDGE_PARAM_ESTIMATE_SOURCE},
        {"command mode 7", [](dtn_bridge_params_t& p) { p.command_mode = static_cast<dtn_command_mode_t>(7); },
         DTN_ERR_RANGE, DTN_BRIDGE_PARAM_COMMAND_MODE},
        {"detuning 5", [](dtn_bridge_params_t& p) { p.detuning = static_cast<dtn_detuning_kind_t>(5); }, DTN_ERR_RANGE,
         DTN_BRIDGE_PARAM_DETUNING},
        {"amplitude Nyquist", [](dtn_bridge_params_t& p) { p.amplitude.omega_l = 40.0; }, DTN_ERR_NYQUIST,
         DTN_BRIDGE_PARAM_AMPLITUDE},
        {"activation roll < 0", [](dtn_bridge_params_t& p) { p.supervisor.activate_roll = -1.0; }, DTN_ERR_RANGE,
         DTN_BRIDGE_PARAM_SUPERVISOR},
        {"shaft order", [](dtn_bridge_params_t& p) { p.speed.n_min = 3.0; }, DTN_ERR_ORDER, DTN_BRIDGE_PARAM_SPEED},
        {"heading unstable", [](dtn_bridge_params_t& p) { p.heading.k_d = 4.0; }, DTN_ERR_RANGE,
         DTN_BRIDGE_PARAM_HEADING},
        {"rudder rate 0", [](dtn_bridge_params_t& p) { p.rudder_rate_max = 0.0; }, DTN_ERR_RANGE,
         DTN_BRIDGE_PARAM_RUDDER_RATE},
        {"GNSS heading SOG < 0", [](dtn_bridge_params_t& p) { p.gnss_heading_min_sog = -1.0; }, DTN_ERR_RANGE,
         DTN_BRIDGE_PARAM_GNSS_HEADING_SOG},
        {"nominal speed 15 > u_d_max 12", [](dtn_bridge_params_t& p) { p.nominal_speed = 15.0; }, DTN_ERR_RANGE,
         DTN_BRIDGE_PARAM_SPEED_RANGE},
        {"mission ends at -1 m/s", [](dtn_bridge_params_t& p) { p.mission_speed_change = -8.44; }, DTN_ERR_RANGE,
         DTN_BRIDGE_PARAM_SPEED_RANGE},
        {"detector corner above omega_phi", [](dtn_bridge_params_t& p) { p.amplitude.omega_l = 0.5; },
         DTN_ERR_TIME_SCALE, DTN_BRIDGE_PARAM_DETECTOR_CORNERS},
        {"ES objective omega_phi",
         [](dtn_bridge_params_t& p) {
             p.detuning = DTN_DETUNING_ES;
             dtn_bridge_derive_params(&p);
             p.es.cost.omega_phi = 0.3012;
         },
         DTN_ERR_RANGE, DTN_BRIDGE_PARAM_OBJECTIVE_OMEGA_PHI},
        {"beam seas", [](dtn_bridge_params_t& p) { p.wave_direction = kPi / 2.0; }, DTN_ERR_GEOMETRY,
         DTN_BRIDGE_PARAM_RAMP_GEOMETRY},
        {"ramp too fast", [](dtn_bridge_params_t& p) { p.ramp.eps = -1e-3; }, DTN_ERR_TIME_SCALE,
         DTN_BRIDGE_PARAM_RAMP_RATE},
    };
    for (const Case& c : cases) {
        INFO(c.what);
        Bridge b;
        c.mutate(b.p);
        b.s.refused = DTN_BRIDGE_PARAM_COUNT;  // init must overwrite it, refusing or not
        CHECK(b.init() == c.status);
        CHECK(b.s.refused == c.refused);
    }
    // Every parameter has a name; out of range is "?".
    for (int i = 0; i < DTN_BRIDGE_PARAM_COUNT; ++i) {
        CHECK(std::string(dtn_bridge_param_name(static_cast<dtn_bridge_param_t>(i))) != "?");
    }
    CHECK(std::string(dtn_bridge_param_name(DTN_BRIDGE_PARAM_SPEED)) == "speed");
    CHECK(std::string(dtn_bridge_param_name(DTN_BRIDGE_PARAM_COUNT)) == "?");
}

TEST_CASE("bridge: before the first samples it holds the nominal set-points") {
    Bridge b;
    REQUIRE(b.init() == DTN_OK);
    dtn_bridge_inputs_t in;
    std::memset(&in, 0, sizeof in);  // nothing valid
    for (int k = 0; k < 20; ++k) {
        in.utime_us = 1000000 + k * 100000;
        REQUIRE(b.step(in) == DTN_OK);
        CHECK((b.st.alarms & DTN_ALARM_NO_MRU) != 0u);
        CHECK((b.st.alarms & DTN_ALARM_NO_SPEED) != 0u);
        CHECK((b.st.alarms & DTN_ALARM_NO_HEADING) != 0u);
        CHECK((b.st.alarms & DTN_ALARM_INPUT_REJECTED) == 0u);
        CHECK(b.cmd.shaft_speed_setpoint == b.s.nominal_shaft_speed);
        CHECK(b.cmd.rudder_angle_setpoint == 0.0);
        CHECK(b.cmd.mode == DTN_MODE_MONITOR);
        CHECK(b.st.speed_setpoint == 7.44);
        CHECK(all_finite(b.cmd, b.st));
    }
    // The nominal shaft speed is the steady state of the nominal speed: the
    // speed controller's inversion with u' = 0 (2.028 rps by hand, see the
    // speed-controller test).
    CHECK(b.s.nominal_shaft_speed == dtn_speed_controller_steady_shaft_speed(&b.p.speed, 7.44));
    CHECK(b.s.nominal_shaft_speed == Approx(2.028).epsilon(2e-3));
    CHECK(b.s.time_s == Approx(1.9).margin(1e-9));  // clock starts at the first cycle
}

TEST_CASE("bridge: at the nominal condition it commands the steady-state shaft speed") {
    Bridge b;
    REQUIRE(b.init() == DTN_OK);
    for (int k = 0; k < 3000; ++k) {
        const auto in = make_inputs(k * 100000LL, 0.0, 0.0, 0.0, 7.44);
        REQUIRE(b.step(in) == DTN_OK);
        // u = u_d, u_d' = 0: (7.41) asks exactly for the drag, which inverts to
        // n_ss; the rate limiter starts there, so it holds it from the first cycle.
        REQUIRE(b.cmd.shaft_speed_setpoint == Approx(b.s.nominal_shaft_speed).margin(1e-12));
        REQUIRE(b.cmd.rudder_angle_setpoint == Approx(0.0).margin(1e-15));
    }
    CHECK(b.st.alarms == 0u);
    CHECK(b.st.mode == DTN_MODE_MONITOR);
    // Status: (7.16) with the measured 7.44 m/s head seas = 0.634796 rad/s, ratio / 0.32797.
    const double we = 0.4684 + 0.4684 * 0.4684 / 9.81 * 7.44;
    CHECK(b.st.omega_e_estimate == Approx(we).epsilon(1e-12));
    CHECK(b.st.omega_e_desired == Approx(we).epsilon(1e-12));
    CHECK(b.st.freq_ratio_estimate == Approx(we / std::sqrt(1.7533e9 / 1.63e10)).epsilon(1e-12));
    CHECK(b.st.omega_0 == 0.4684);
    CHECK(b.st.thrust_demand == Approx(b.s.nominal_thrust).epsilon(1e-12));
    CHECK(b.st.thrust_demand == Approx(9790.0 * 7.44 * 7.44).epsilon(1e-3));  // 5.42e5 N
    CHECK(b.st.activation_time < 0.0);
}

TEST_CASE("bridge: MONITOR -> ACTIVE at activate_time and then the ramp slows the ship") {
    Bridge b;
    b.p.supervisor.kind = DTN_ACTIVATION_TIME;
    b.p.supervisor.activate_time = 300.0;
    REQUIRE(b.init() == DTN_OK);
    const int64_t t0 = 5000000000LL;  // the bridge clock starts at the first cycle
    int first_active = -1;
    for (int k = 0; k <= 4000; ++k) {
        const auto in = make_inputs(t0 + k * 100000LL, 0.0, 0.0, 0.0, 7.44);
        REQUIRE(b.step(in) == DTN_OK);
        if (first_active < 0 && b.cmd.mode == DTN_MODE_ACTIVE) {
            first_active = k;
        }
        REQUIRE(b.st.mode == b.cmd.mode);
        if (k == 3999) {
            // 100 s into the ramp: omega_e,d fell by eps 99.9 s; with the speed
            // rate limit (0.02) above the ramp's 0.008 m/s^2 the set-point is
            // exactly (6.12): 7.44 - 0.0079985 * 99.9 m/s.
            const double kw = 0.4684 * 0.4684 / 9.81;
            CHECK(b.st.omega_e_desired == Approx(0.4684 + kw * 7.44 + b.p.ramp.eps * 99.9).margin(1e-9));
            CHECK(b.st.speed_setpoint == Approx(7.44 + b.p.ramp.eps * 99.9 / kw).margin(1e-9));
        }
    }
    CHECK(first_active == 3000);  // t = 300.0 s exactly
    CHECK(b.st.activation_time == 300.0);
    CHECK(b.st.heading_setpoint == Approx(0.0).margin(1e-15));  // the ramp does not turn
    // The measured speed was held at 7.44 while u_d fell, so the controller
    // asks for less thrust than the drag: the shaft set-point is below n_ss.
    CHECK(b.cmd.shaft_speed_setpoint < b.s.nominal_shaft_speed - 0.1);
}

TEST_CASE("bridge: roll activation from the amplitude detector and NONE only alarms") {
    for (auto kind : {DTN_DETUNING_RAMP, DTN_DETUNING_NONE}) {
        Bridge b;
        b.p.detuning = kind;
        REQUIRE(b.init() == DTN_OK);
        double t_act = -1.0;
        bool alarm = false;
        for (int k = 0; k < 6000; ++k) {
            // 5 deg roll at 0.317 rad/s (half the encounter frequency); the
            // detector passes the 3 deg level after ~15 s.
            const double t = k * 0.1;
            const auto in = make_inputs(k * 100000LL, 5.0 * kDeg * std::sin(0.317 * t), 0.0, 0.0, 7.44);
            REQUIRE(b.step(in) == DTN_OK);
            alarm = alarm || (b.st.alarms & DTN_ALARM_PARAMETRIC_ROLL);
            if (t_act < 0.0 && b.st.mode == DTN_MODE_ACTIVE) {
                t_act = b.st.activation_time;
            }
        }
        CHECK(alarm);
        CHECK(b.st.roll_amplitude == Approx(5.0 * kDeg).epsilon(0.015));  // see the detector test
        if (kind == DTN_DETUNING_RAMP) {
            // Activation when the LP2 (0.08 rad/s, zeta 0.707) has risen to
            // (3/5)^2 = 36 % of a^2/2: its step response gets there in 10-30 s.
            CHECK(t_act > 5.0);
            CHECK(t_act < 40.0);
        } else {
            CHECK(t_act < 0.0);
            CHECK(b.st.mode == DTN_MODE_MONITOR);
            CHECK(b.st.speed_setpoint == 7.44);
        }
    }
}

TEST_CASE("bridge: non-finite samples are ignored and flagged with the last value held") {
    Bridge b;
    REQUIRE(b.init() == DTN_OK);
    for (int k = 0; k < 10; ++k) {
        REQUIRE(b.step(make_inputs(k * 100000LL, 0.01, 0.001, 0.1, 7.0)) == DTN_OK);
    }
    // A refused sample is flagged and counted; the channel keeps its last value
    // until its timeout (speed log 3 s) says it is stale.
    auto in = make_inputs(10 * 100000LL, 0.01, 0.001, 0.1, NAN);
    CHECK(b.step(in) == DTN_ERR_INPUT);
    CHECK((b.st.alarms & DTN_ALARM_INPUT_REJECTED) != 0u);
    CHECK((b.st.input_faults[DTN_INPUT_SPEEDLOG] & (1u << DTN_FAULT_NOT_FINITE)) != 0u);
    CHECK(b.st.input_fault_count[DTN_INPUT_SPEEDLOG] == 1u);
    CHECK((b.st.alarms & (DTN_ALARM_NO_SPEED | DTN_ALARM_NO_MRU)) == 0u);
    CHECK(b.s.measured_speed == 7.0);  // held
    in = make_inputs(11 * 100000LL, INFINITY, 0.001, -INFINITY, 7.0);
    CHECK(b.step(in) == DTN_ERR_INPUT);
    CHECK((b.st.input_faults[DTN_INPUT_MRU] & (1u << DTN_FAULT_NOT_FINITE)) != 0u);
    CHECK((b.st.input_faults[DTN_INPUT_GYRO] & (1u << DTN_FAULT_NOT_FINITE)) != 0u);
    CHECK((b.st.alarms & (DTN_ALARM_NO_MRU | DTN_ALARM_NO_HEADING | DTN_ALARM_NO_SPEED)) == 0u);
    CHECK(b.s.measured_roll == 0.01);
    CHECK(b.s.measured_heading == 0.1);
    CHECK(all_finite(b.cmd, b.st));
    // Recovery: the next clean cycle clears the alarms.
    CHECK(b.step(make_inputs(12 * 100000LL, 0.01, 0.001, 0.1, 7.0)) == DTN_OK);
    CHECK((b.st.alarms & (DTN_ALARM_INPUT_REJECTED | DTN_ALARM_NO_MRU | DTN_ALARM_NO_HEADING | DTN_ALARM_NO_SPEED)) ==
          0u);
    // A clock going backwards keeps the previous time, and samples stamped
    // before the last accepted ones are refused as time going backwards.
    const double t = b.s.time_s;
    CHECK(b.step(make_inputs(0, 0.01, 0.001, 0.1, 7.0)) == DTN_ERR_INPUT);
    CHECK(b.s.time_s == t);
    CHECK((b.st.input_faults[DTN_INPUT_MRU] & (1u << DTN_FAULT_TIME_BACKWARDS)) != 0u);
}

TEST_CASE("bridge: NaN Inf and huge inputs never give a non-finite or out-of-limit command") {
    const double nasty[] = {NAN,
                            INFINITY,
                            -INFINITY,
                            std::numeric_limits<double>::max(),
                            -std::numeric_limits<double>::max(),
                            1e300,
                            -1e300,
                            std::numeric_limits<double>::denorm_min(),
                            0.0,
                            -0.0,
                            7.44,
                            0.1,
                            -3.0,
                            1e6};
    const int64_t times[] = {0,  100000, std::numeric_limits<int64_t>::max(), std::numeric_limits<int64_t>::min(),
                             -5, 42};
    std::mt19937 rng(12345u);  // fixed seed: the test is deterministic
    std::uniform_int_distribution<int> pick(0, static_cast<int>(sizeof nasty / sizeof nasty[0]) - 1);
    std::uniform_int_distribution<int> coin(0, 3);
    for (auto kind : {DTN_ACTIVATION_ROLL, DTN_ACTIVATION_TIME}) {
        Bridge b;
        b.p.supervisor.kind = kind;
        b.p.supervisor.activate_time = 1.0;
        REQUIRE(b.init() == DTN_OK);
        int64_t utime = 0;
        for (int k = 0; k < 20000; ++k) {
            utime = (k % 500 == 499) ? times[k / 500 % 6] : utime + 100000;
            auto in = make_inputs(utime, nasty[pick(rng)], nasty[pick(rng)], nasty[pick(rng)], nasty[pick(rng)]);
            in.mru.h.valid = coin(rng) != 0;
            in.gyro.h.valid = coin(rng) != 0;
            in.speedlog.h.valid = coin(rng) != 0;
            in.mru.pitch = nasty[pick(rng)];  // unused fields may hold anything
            in.gnss.sog = nasty[pick(rng)];
            const dtn_status_t st = b.step(in);
            REQUIRE((st == DTN_OK || st == DTN_ERR_INPUT));
            REQUIRE(all_finite(b.cmd, b.st));
            REQUIRE(b.cmd.shaft_speed_setpoint >= b.p.speed.n_min);
            REQUIRE(b.cmd.shaft_speed_setpoint <= b.p.speed.n_max);
            REQUIRE(std::fabs(b.cmd.rudder_angle_setpoint) <= b.p.heading.delta_max);
            REQUIRE(b.st.speed_setpoint >= b.p.speed.u_d_min);
            REQUIRE(b.st.speed_setpoint <= b.p.speed.u_d_max);
            REQUIRE(b.st.heading_setpoint > -kPi);
            REQUIRE(b.st.heading_setpoint <= kPi);
            REQUIRE(b.s.time_s >= 0.0);
        }
    }
}
