// The single-precision firmware with epoch timestamps: a bridge computer's
// clock gives utime in microseconds since 1970 (1.7e15 us in 2026), where a
// float resolves only 134 s. The input monitor's timeouts (0.5-3 s) must
// still work: its time differences are taken before any conversion to
// dtn_real_t (firmware/src/bridge/input_monitor.c).
#include <catch2/catch.hpp>

#include <cstring>
#include <type_traits>

#include "detune/input_monitor.h"

static_assert(std::is_same<dtn_real_t, float>::value, "this test is built against detune_firmware_float");

TEST_CASE("embedded: float build: the MRU goes stale 0.5 s after its last sample at epoch timestamps") {
    dtn_input_monitor_params_t p;
    dtn_input_monitor_default_params(&p);
    REQUIRE(p.channel[DTN_INPUT_MRU].timeout == 0.5f);
    dtn_input_monitor_state_t s;
    REQUIRE(dtn_input_monitor_init(&s, &p) == DTN_OK);
    const int64_t t0 = 1765540000LL * 1000000LL;  // 2025-12-12, in us
    dtn_bridge_inputs_t in;
    std::memset(&in, 0, sizeof in);
    double stale_after = -1.0;      // s after the last MRU sample
    for (int k = 0; k < 40; ++k) {  // 4 s at 10 Hz; MRU samples for the first 1 s only
        const int64_t now = t0 + k * 100000LL;
        in.utime_us = now;
        const bool fresh = k <= 10;
        if (fresh) {
            in.mru.h.utime_us = now;
            in.mru.roll = 0.01f * static_cast<float>(k % 3);  // not frozen
        }
        in.mru.h.valid = true;
        in.mru.h.fresh = fresh;
        dtn_input_monitor_output_t out;
        REQUIRE(dtn_input_monitor_step(&s, &p, now, &in, &out) != DTN_ERR_NULL);
        if (stale_after < 0.0 && (out.faults[DTN_INPUT_MRU] & (1u << DTN_FAULT_STALE)) != 0u) {
            stale_after = 0.1 * (k - 10);
        }
    }
    // Stale on the first cycle more than 0.5 s after the last sample: 0.6 s (one 0.1 s cycle).
    // Before the fix the float build computed 0 s for every gap below 67 s and never said so.
    CHECK(stale_after == Approx(0.6).margin(1e-9));
}
