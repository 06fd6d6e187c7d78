// libFuzzer target: the bridge input path into dtn_bridge_step().
// Input bytes -> a configuration (detuning law, activation, nominal speed and
// heading, chosen among valid ones) -> a sequence of up to kMaxCycles
// dtn_bridge_inputs_t, each field of each sample either carried over, a
// "nasty" value (NaN, +-Inf, +-DBL_MAX, +-1e300, denormals, -0, values just
// outside the physical ranges) or a raw 8-byte double, timestamps that step
// forward, jump, repeat or go backwards, valid/fresh flags in any
// combination -> dtn_bridge_step on each. Property (the bridge's contract):
// every command and every status value is finite, the shaft set-point is in
// [0, 2.5] rev/s and the rudder set-point within +-35 deg, the mode is
// MONITOR or ACTIVE; and ASan/UBSan see nothing.
//
// Timestamps are drawn from [0, INT64_MAX] (cycle and samples), which is
// what the LCM adapter hands the firmware for sensor samples (it drops a
// message with utime < 0). With DTN_FUZZ_ANY_UTIME=1 in the environment they
// cover the whole int64 range, negatives included: then the input monitor's
// `now - last_usable_utime` (input_monitor.c) overflows (signed, UB) -- a
// finding for the bridge, reported; the CI run keeps to the adapter's range.
#include <fuzzer/FuzzedDataProvider.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "detune/bridge.h"

namespace {

bool g_any_utime = false;  // DTN_FUZZ_ANY_UTIME=1: negative timestamps too

// A timestamp in [0, INT64_MAX], or any int64 with DTN_FUZZ_ANY_UTIME.
std::int64_t utime(std::int64_t t) {
    if (g_any_utime) return t;
    return t < 0 ? (t == INT64_MIN ? 0 : -t) : t;
}

constexpr int kMaxCycles = 3000;                                      // 300 s of bridge time at 10 Hz
constexpr double kShaftMax = 2.5;                                     // rev/s, speed controller default n_max
constexpr double kRudderMax = 35.0 * 3.14159265358979323846 / 180.0;  // heading controller delta_max

double nasty(FuzzedDataProvider& in) {
    static const double kValues[] = {std::numeric_limits<double>::quiet_NaN(),
                                     -std::numeric_limits<double>::quiet_NaN(),
                                     std::numeric_limits<double>::infinity(),
                                     -std::numeric_limits<double>::infinity(),
                                     DBL_MAX,
                                     -DBL_MAX,
                                     1e300,
                                     -1e300,
                                     1e38,
                                     4e38,
                                     -4e38,
                                     DBL_MIN,
                                     -DBL_MIN,
                                     5e-324,
                                     0.0,
                                     -0.0,
                                     1e-30,
                                     1.0,
                                     -1.0,
                                     3.14159265358979,
                                     -3.14159265358979,
                                     6.3,
                                     100.0,
                                     -100.0,
                                     7.44,
                                     25.0,
                                     2.6,
                                     -0.7};
    return kValues[in.ConsumeIntegralInRange<std::size_t>(0, sizeof kValues / sizeof kValues[0] - 1)];
}

// A value for one field: 0 keep, 1 small change of a plausible value, 2 nasty, 3 raw bits.
dtn_real_t value(FuzzedDataProvider& in, dtn_real_t old, double typical, double scale) {
    switch (in.ConsumeIntegralInRange<int>(0, 3)) {
        case 0:
            return old;
        case 1:
            return static_cast<dtn_real_t>(typical + scale * (in.ConsumeProbability<double>() - 0.5));
        case 2:
            return static_cast<dtn_real_t>(nasty(in));
        default: {
            const std::uint64_t bits = in.ConsumeIntegral<std::uint64_t>();
            double d;
            std::memcpy(&d, &bits, sizeof d);
            return static_cast<dtn_real_t>(d);
        }
    }
}

void header(FuzzedDataProvider& in, dtn_sample_header_t& h, std::int64_t now) {
    const std::uint8_t f = in.ConsumeIntegral<std::uint8_t>();
    h.valid = (f & 1) != 0 || (f & 6) == 6;
    h.fresh = (f & 2) != 0;
    switch ((f >> 3) & 3) {
        case 0:
            h.utime_us = now;
            break;
        case 1:
            h.utime_us = utime(now - in.ConsumeIntegralInRange<std::int64_t>(0, 5000000));
            break;
        case 2:
            break;  // keep (frozen timestamp)
        default:
            h.utime_us = utime(in.ConsumeIntegral<std::int64_t>());
            break;
    }
}

[[noreturn]] void fail(const char* what, int cycle, double v) {
    std::fprintf(stderr, "bridge fuzz: cycle %d: %s = %.17g\n", cycle, what, v);
    std::abort();
}

void check_finite(const char* what, int cycle, dtn_real_t v) {
    if (!std::isfinite(static_cast<double>(v))) fail(what, cycle, static_cast<double>(v));
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    const char* e = std::getenv("DTN_FUZZ_ANY_UTIME");
    g_any_utime = e != nullptr && e[0] == '1';
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    FuzzedDataProvider in(data, size);
    dtn_bridge_params_t p;
    dtn_bridge_default_params(&p);
    const std::uint8_t cfg = in.ConsumeIntegral<std::uint8_t>();
    p.detuning = (cfg & 1) ? DTN_DETUNING_RAMP : DTN_DETUNING_NONE;
    p.supervisor.kind = (cfg & 2) ? DTN_ACTIVATION_TIME : DTN_ACTIVATION_ROLL;
    p.supervisor.activate_time = static_cast<dtn_real_t>(in.ConsumeIntegralInRange<int>(0, 200));
    p.nominal_speed = static_cast<dtn_real_t>(in.ConsumeFloatingPointInRange<double>(0.0, 12.0));
    p.nominal_heading = static_cast<dtn_real_t>(in.ConsumeFloatingPointInRange<double>(-0.6, 0.6));
    dtn_bridge_state_t s;
    if (dtn_bridge_init(&s, &p) != DTN_OK) return 0;  // an invalid configuration is refused: fine

    dtn_bridge_inputs_t x{};
    std::int64_t now = utime(in.ConsumeIntegralInRange<std::int64_t>(-1000000, 1000000000));
    for (int cycle = 0; cycle < kMaxCycles && in.remaining_bytes() > 0; ++cycle) {
        // Cycle time: mostly +0.1 s, sometimes a jump, a repeat or a step back.
        switch (in.ConsumeIntegralInRange<int>(0, 7)) {
            case 0:
                now += in.ConsumeIntegralInRange<std::int64_t>(-10000000, 10000000);
                break;
            case 1:
                break;
            case 2:
                now = in.ConsumeIntegral<std::int64_t>() / 4;  // avoid signed overflow in the += below
                break;
            default:
                now += 100000;
                break;
        }
        now = utime(now);
        x.utime_us = now;
        const std::uint8_t which = in.ConsumeIntegral<std::uint8_t>();  // which samples change this cycle
        if (which & 1) {
            header(in, x.mru.h, now);
            x.mru.roll = value(in, x.mru.roll, 0.0, 1.0);
            x.mru.pitch = value(in, x.mru.pitch, 0.0, 0.2);
            x.mru.heave = value(in, x.mru.heave, 0.0, 5.0);
            x.mru.roll_rate = value(in, x.mru.roll_rate, 0.0, 0.5);
            x.mru.pitch_rate = value(in, x.mru.pitch_rate, 0.0, 0.2);
            x.mru.yaw_rate = value(in, x.mru.yaw_rate, 0.0, 0.05);
        }
        if (which & 2) {
            header(in, x.gyro.h, now);
            x.gyro.heading = value(in, x.gyro.heading, 0.0, 7.0);
        }
        if (which & 4) {
            header(in, x.speedlog.h, now);
            x.speedlog.speed = value(in, x.speedlog.speed, 7.0, 4.0);
        }
        if (which & 8) {
            header(in, x.gnss.h, now);
            x.gnss.north = value(in, x.gnss.north, 1000.0, 2000.0);
            x.gnss.east = value(in, x.gnss.east, 0.0, 100.0);
            x.gnss.sog = value(in, x.gnss.sog, 7.0, 4.0);
            x.gnss.cog = value(in, x.gnss.cog, 0.0, 7.0);
        }
        if (which & 16) {
            header(in, x.shaft.h, now);
            x.shaft.shaft_speed = value(in, x.shaft.shaft_speed, 1.5, 2.0);
        }
        if (which & 32) {
            header(in, x.rudder.h, now);
            x.rudder.angle = value(in, x.rudder.angle, 0.0, 1.2);
        }
        if (which & 64) {  // nothing new arrived since the last cycle
            for (dtn_sample_header_t* h : {&x.mru.h, &x.gyro.h, &x.speedlog.h, &x.gnss.h, &x.shaft.h, &x.rudder.h})
                h->fresh = false;
        }

        dtn_bridge_command_t c;
        dtn_bridge_status_t st;
        std::memset(&c, 0xff, sizeof c);  // every field must be written (NaN pattern otherwise)
        std::memset(&st, 0xff, sizeof st);
        (void)dtn_bridge_step(&s, &p, &x, &c, &st);

        const double n = static_cast<double>(c.shaft_speed_setpoint);
        const double d = static_cast<double>(c.rudder_angle_setpoint);
        check_finite("shaft_speed_setpoint", cycle, c.shaft_speed_setpoint);
        check_finite("rudder_angle_setpoint", cycle, c.rudder_angle_setpoint);
        if (n < 0.0 || n > kShaftMax) fail("shaft_speed_setpoint outside [0, 2.5] rev/s", cycle, n);
        if (std::fabs(d) > kRudderMax * (1.0 + 1e-6)) fail("rudder_angle_setpoint outside +-35 deg", cycle, d);
        if (c.mode != DTN_MODE_MONITOR && c.mode != DTN_MODE_ACTIVE) fail("command mode", cycle, c.mode);
        check_finite("status.roll_amplitude", cycle, st.roll_amplitude);
        check_finite("status.omega_e_estimate", cycle, st.omega_e_estimate);
        check_finite("status.omega_e_desired", cycle, st.omega_e_desired);
        check_finite("status.freq_ratio_estimate", cycle, st.freq_ratio_estimate);
        check_finite("status.speed_setpoint", cycle, st.speed_setpoint);
        check_finite("status.heading_setpoint", cycle, st.heading_setpoint);
        check_finite("status.thrust_demand", cycle, st.thrust_demand);
        check_finite("status.activation_time", cycle, st.activation_time);
    }
    return 0;
}
