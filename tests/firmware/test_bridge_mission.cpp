// The planned mission speed change (Chapter 9's speed cases): the MONITOR-mode
// speed set-point follows nominal_speed -> nominal_speed + change over the window.
#include <catch2/catch.hpp>

#include <cstring>

#include "detune/bridge.h"

TEST_CASE("bridge: the mission speed ramps from 9 to 12 m/s over 600-800 s") {
    dtn_bridge_params_t p;
    dtn_bridge_default_params(&p);
    p.detuning = DTN_DETUNING_NONE;
    p.nominal_speed = 9.0;
    p.mission_speed_change = 3.0;
    p.mission_change_start = 600.0;
    p.mission_change_duration = 200.0;
    for (auto& c : p.inputs.channel) c.freeze_time = 0.0;  // constant synthetic inputs
    dtn_bridge_state_t s;
    REQUIRE(dtn_bridge_init(&s, &p) == DTN_OK);
    dtn_bridge_command_t cmd{};
    dtn_bridge_status_t st{};
    for (int k = 0; k <= 9000; ++k) {
        dtn_bridge_inputs_t in;
        std::memset(&in, 0, sizeof in);
        in.utime_us = k * 100000LL;
        for (dtn_sample_header_t* h : {&in.mru.h, &in.gyro.h, &in.speedlog.h, &in.gnss.h}) {
            h->utime_us = in.utime_us;
            h->valid = h->fresh = true;
        }
        in.speedlog.speed = 9.0;
        in.gnss.sog = 9.0;
        REQUIRE(dtn_bridge_step(&s, &p, &in, &cmd, &st) == DTN_OK);
        const double t = 0.1 * k;
        // The ramp asks 0.015 m/s^2, below the 0.02 m/s^2 set-point rate limit: exact.
        const double expected = t < 600.0 ? 9.0 : (t > 800.0 ? 12.0 : 9.0 + 3.0 * (t - 600.0) / 200.0);
        REQUIRE(st.speed_setpoint == Approx(expected).margin(1e-9));
    }
    // An end speed outside the set-point limits is refused at init.
    p.mission_speed_change = 10.0;  // 19 m/s > u_d_max = 12 m/s
    CHECK(dtn_bridge_init(&s, &p) == DTN_ERR_RANGE);
}
