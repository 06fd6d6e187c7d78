// The slow return to the mission after detuning (firmware/src/bridge/mission_return.c).
#include <catch2/catch.hpp>

#include <cmath>

#include "detune/encounter.h"
#include "detune/mission_return.h"
#include "fw_test_util.hpp"

using fwtest::kDeg;

namespace {

// Table 6.1 sea, head seas at psi = 0 (beta_w = pi): omega_e = omega_0 + k_w u cos(psi).
const dtn_sea_t kSea{0.4684, 9.81, M_PI};
constexpr double kOmegaPhi = 0.328;

struct Return {
    dtn_mission_return_params_t p;
    dtn_mission_return_state_t s;
    dtn_mission_return_output_t out{};
    Return() {
        dtn_mission_return_default_params(&p);
        p.enabled = true;
        p.omega_phi = kOmegaPhi;
        p.quiet_time = 10.0;
        REQUIRE(dtn_mission_return_init(&s, &p) == DTN_OK);
    }
    void step(double amplitude, double u_law, double psi_law, double u_mission = 7.44, double psi_mission = 0.0) {
        REQUIRE(dtn_mission_return_step(&s, &p, &kSea, amplitude, u_law, psi_law, u_mission, psi_mission, &out) ==
                DTN_OK);
    }
    double ratio() const {
        return dtn_encounter_frequency(&kSea, out.speed_setpoint, out.heading_setpoint) / kOmegaPhi;
    }
};

}  // namespace

TEST_CASE("mission return: init checks") {
    dtn_mission_return_params_t p;
    dtn_mission_return_default_params(&p);
    dtn_mission_return_state_t s;
    CHECK_FALSE(p.enabled);  // off unless asked for
    CHECK(dtn_mission_return_init(&s, &p) == DTN_OK);
    auto code = [&](auto change) {
        dtn_mission_return_params_t q = p;
        change(q);
        return dtn_mission_return_init(&s, &q);
    };
    CHECK(code([](auto& q) { q.dt = 0.0; }) == DTN_ERR_DT);
    CHECK(code([](auto& q) { q.ratio_margin = 1.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.speed_rate = 0.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.roll_abort = 0.5 * q.roll_quiet; }) == DTN_ERR_ORDER);
    CHECK(code([](auto& q) { q.omega_phi = NAN; }) == DTN_ERR_NOT_FINITE);
}

TEST_CASE("mission return: waits for quiet roll, then goes home only as far as the margin allows") {
    Return r;
    // Detuned below the band: 4.0 m/s at 20 deg off the mission heading -> ratio 1.65.
    const double u_law = 4.0, psi_law = 20.0 * kDeg;
    // A loud spell restarts the quiet clock: 9.9 s quiet, one cycle at 1.5 deg, then quiet.
    for (int k = 0; k < 99; ++k) r.step(0.5 * kDeg, u_law, psi_law);
    r.step(1.5 * kDeg, u_law, psi_law);
    CHECK_FALSE(r.out.in_control);
    CHECK(r.out.speed_setpoint == u_law);  // the law's set-points repeated while waiting
    int k_start = -1;
    double max_ratio = 0.0, max_du = 0.0, max_dpsi = 0.0, u_prev = u_law, psi_prev = psi_law;
    for (int k = 0; k < 20000; ++k) {
        r.step(0.5 * kDeg, u_law, psi_law);
        if (r.out.in_control && k_start < 0) k_start = k;
        if (!r.out.in_control) continue;
        max_ratio = std::max(max_ratio, r.ratio());
        max_du = std::max(max_du, std::fabs(r.out.speed_setpoint - u_prev));
        max_dpsi = std::max(max_dpsi, std::fabs(r.out.heading_setpoint - psi_prev));
        u_prev = r.out.speed_setpoint;
        psi_prev = r.out.heading_setpoint;
    }
    // 10 s of quiet at dt = 0.1 s: the return starts on the 100th quiet cycle (index 99).
    CHECK(k_start == 99);
    // Never closer to 2 omega_phi than the margin: ratio <= 1.75 (exact: the check is on
    // the next set-points before they are taken).
    CHECK(max_ratio <= 2.0 - r.p.ratio_margin);
    // The set-points move at their rates, no faster.
    // Relative slack for rounding only: towards() moves the speed by rate dt itself (one ulp
    // of u ~ 1e-15 m/s on a 5e-4 m/s step); the heading step passes through wrap_pi and
    // angle_diff, whose rounding on angles ~0.4 rad is ~1e-16 rad on a 1.7e-4 rad step.
    CHECK(max_du <= r.p.speed_rate * r.p.dt * (1.0 + 1e-12));
    CHECK(max_dpsi <= r.p.heading_rate * r.p.dt * (1.0 + 1e-9));
    // After 2000 s: the heading is home (20 deg at 0.1 deg/s takes 200 s), and the speed
    // has stopped where the margin holds it: ratio 1.75 <=> u = (1.75 omega_phi - omega_0) / k_w.
    CHECK(std::fabs(r.out.heading_setpoint) < 1e-9);
    const double k_w = kSea.omega_0 * kSea.omega_0 / kSea.gravity;
    const double u_edge = (1.75 * kOmegaPhi - kSea.omega_0) / k_w;
    CHECK(r.out.speed_setpoint == Approx(u_edge).margin(r.p.speed_rate * r.p.dt));  // within one step
    CHECK(r.out.margin_limited);
    CHECK_FALSE(r.out.home);  // the mission (7.44 m/s, ratio 1.94) is inside the band
}

TEST_CASE("mission return: a mission outside the band is reached; returning roll stops it") {
    Return r;
    for (int k = 0; k < 100; ++k) r.step(0.5 * kDeg, 3.0, 10.0 * kDeg, 4.0, 0.0);  // mission ratio 1.70
    REQUIRE(r.out.in_control);
    for (int k = 0; k < 4000; ++k) r.step(0.5 * kDeg, 3.0, 10.0 * kDeg, 4.0, 0.0);
    CHECK(r.out.home);  // speed set-point exactly the mission's 4.0 m/s, heading 0

    Return q;
    for (int k = 0; k < 150; ++k) q.step(0.5 * kDeg, 3.0, 10.0 * kDeg, 4.0, 0.0);
    const double u_held = q.out.speed_setpoint;
    q.step(2.5 * kDeg, 3.0, 10.0 * kDeg, 4.0, 0.0);  // above roll_abort (2 deg)
    CHECK(q.s.phase == DTN_RETURN_STOPPED);
    for (int k = 0; k < 100; ++k) q.step(0.5 * kDeg, 3.0, 10.0 * kDeg, 4.0, 0.0);
    CHECK(q.out.speed_setpoint == u_held);  // held, latched
    CHECK(dtn_mission_return_step(&q.s, &q.p, &kSea, NAN, 3.0, 0.0, 4.0, 0.0, &q.out) == DTN_ERR_INPUT);
}
