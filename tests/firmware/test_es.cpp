// Extremum seeking on omega_e,d, thesis Section 7.4 / Figure 7.7
// (firmware/src/control/es.c).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "detune/allocation.h"
#include "detune/es.h"
#include "detuning_loop.hpp"
#include "ship3dof.hpp"

using ship3::kDeg;

TEST_CASE("extremum seeking: cost (7.29)-(7.31) and its gradient") {
    dtn_detuning_cost_params_t c;
    dtn_detuning_cost_default_params(&c);
    REQUIRE(dtn_detuning_cost_check(&c) == DTN_OK);
    const double we0 = 0.4353 + 0.4353 * 0.4353 / 9.81 * 7.5;  // u0 = 7.5 m/s, head seas
    // At 2 omega_phi: J1 = c1 = 1 plus J2.
    const double w2 = 2.0 * 0.3012;
    CHECK(dtn_detuning_cost(&c, w2, we0) == Approx(1.0 + 46.0 * (w2 - we0) * (w2 - we0)).epsilon(1e-14));
    // Gradient against a central difference (h = 1e-6: truncation ~ J''' h^2 ~ 1e-8).
    for (double w : {0.45, 0.5, 0.518, 0.55, 0.58, 0.6, 0.65}) {
        const double h = 1e-6;
        const double fd = (dtn_detuning_cost(&c, w + h, we0) - dtn_detuning_cost(&c, w - h, we0)) / (2 * h);
        CHECK(dtn_detuning_cost_gradient(&c, w, we0) == Approx(fd).epsilon(1e-6).margin(1e-6));
    }
    // The default minimum sits at ratio 1.72 (header): gradient zero near
    // 0.518 rad/s, negative below, positive above (up to the penalty peak).
    CHECK(dtn_detuning_cost_gradient(&c, 0.510, we0) < 0.0);
    CHECK(dtn_detuning_cost_gradient(&c, 0.526, we0) > 0.0);
    CHECK(dtn_detuning_cost_gradient(&c, we0, we0) > 0.0);
    // Finite far away (the clip keeps exp and the square finite).
    CHECK(std::isfinite(dtn_detuning_cost(&c, 1e300, we0)));
    dtn_detuning_cost_params_t q = c;
    q.c2 = 0.0;
    CHECK(dtn_detuning_cost_check(&q) == DTN_ERR_RANGE);
    q = c;
    q.w1 = q.w2 = 0.0;
    CHECK(dtn_detuning_cost_check(&q) == DTN_ERR_RANGE);
    q = c;
    q.omega_phi = NAN;
    CHECK(dtn_detuning_cost_check(&q) == DTN_ERR_NOT_FINITE);
}

TEST_CASE("extremum seeking: init checks, time-scale separation") {
    dtn_es_params_t p;
    dtn_es_default_params(&p);
    dtn_es_state_t s;
    REQUIRE(dtn_es_init(&s, &p) == DTN_OK);
    auto code = [&](auto mutate) {
        dtn_es_params_t q = p;
        mutate(q);
        return dtn_es_init(&s, &q);
    };
    CHECK(dtn_es_init(nullptr, &p) == DTN_ERR_NULL);
    CHECK(code([](auto& q) { q.dt = 0.0; }) == DTN_ERR_DT);
    CHECK(code([](auto& q) { q.gain = NAN; }) == DTN_ERR_NOT_FINITE);
    CHECK(code([](auto& q) { q.gain = 0.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.amplitude = -0.01; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.omega = 40.0; }) == DTN_ERR_NYQUIST);
    CHECK(code([](auto& q) { q.theta_min = 1.0; }) == DTN_ERR_ORDER);
    CHECK(code([](auto& q) { q.amplitude = 0.5; }) == DTN_ERR_RANGE);  // 2a > theta range
    // Perturbation not slower than the inner loop: 0.04 * 1.25 > 0.045.
    CHECK(code([](auto& q) { q.inner_bandwidth = 0.045; }) == DTN_ERR_TIME_SCALE);
    CHECK(code([](auto& q) { q.inner_bandwidth = 0.05; }) == DTN_OK);  // exactly at the margin
    // Filters not slower than the perturbation.
    CHECK(code([](auto& q) { q.omega_h = 0.035; }) == DTN_ERR_TIME_SCALE);
    CHECK(code([](auto& q) { q.omega_l = 0.04; }) == DTN_ERR_TIME_SCALE);
    CHECK(code([](auto& q) { q.time_scale_ratio = 0.9; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.time_scale_ratio = 3.0; }) == DTN_ERR_TIME_SCALE);
}

TEST_CASE("extremum seeking: a static quadratic map converges to its minimum") {
    // J = 50 (theta_out - theta*)^2 through no dynamics: averaging gives
    // theta' = -k (a/2) J' (theta), J'' = 100, rate k a J''/2 = 0.03*0.008*50 = 0.012 1/s;
    // far away the rate limit 2e-4 rad/s^2 applies.
    dtn_es_params_t p;
    dtn_es_default_params(&p);
    dtn_es_state_t s;
    REQUIRE(dtn_es_init(&s, &p) == DTN_OK);
    const double target = 0.52;
    dtn_es_reset(&s, &p, 0.58, 0.58);
    dtn_es_output_t o{};
    double out = 0.58;
    double lo = 1e9, hi = -1e9;
    for (int k = 0; k < 20000; ++k) {  // 2000 s
        REQUIRE(dtn_es_step_cost(&s, &p, 50.0 * (out - target) * (out - target), false, &o) == DTN_OK);
        out = o.omega_e_desired;
        REQUIRE(std::fabs(o.omega_e_desired - o.theta) <= p.amplitude * (1.0 + 1e-12));
        if (k >= 15000) {
            lo = std::min(lo, o.theta);
            hi = std::max(hi, o.theta);
        }
    }
    // For a quadratic the averaged system has no bias; what is left is the
    // ripple of the LP at 2 omega, k dt * |LP(2w)| * (a^2 J''/4 ... ) < a/10.
    CHECK(lo >= target - 0.1 * p.amplitude);
    CHECK(hi <= target + 0.1 * p.amplitude);

    // The output is the estimate plus a sin(omega t): an integer period of
    // 2 pi / (0.04 * 0.1) = 1570.8 steps is not exact, so the accumulator is used.
    CHECK(s.period_steps == 0);
    dtn_es_params_t q = p;
    q.omega = 2.0 * 3.14159265358979323846 / (1600 * 0.1);  // 1600 steps per period
    REQUIRE(dtn_es_init(&s, &q) == DTN_OK);
    CHECK(s.period_steps == 1600);
}

TEST_CASE("extremum seeking: non-finite input is rejected and the output held") {
    dtn_es_params_t p;
    dtn_es_default_params(&p);
    dtn_es_state_t s;
    REQUIRE(dtn_es_init(&s, &p) == DTN_OK);
    dtn_es_reset(&s, &p, 0.58, 0.58);
    dtn_es_output_t o{};
    REQUIRE(dtn_es_step(&s, &p, 0.58, &o) == DTN_OK);
    const dtn_es_state_t before = s;
    const double last = o.omega_e_desired;
    CHECK(dtn_es_step(&s, &p, NAN, &o) == DTN_ERR_INPUT);
    CHECK(dtn_es_step_cost(&s, &p, INFINITY, false, &o) == DTN_ERR_INPUT);
    CHECK(o.omega_e_desired == last);
    CHECK(s.theta == before.theta);
    CHECK(s.phase == before.phase);
    // Any finite input gives a finite output.
    for (double w : {-1e300, -1.0, 0.0, 1e-300, 1e300}) {
        REQUIRE(dtn_es_step(&s, &p, w, &o) == DTN_OK);
        CHECK(std::isfinite(o.omega_e_desired));
        CHECK(o.theta >= p.theta_min);
        CHECK(o.theta <= p.theta_max);
    }
}

namespace {

struct EsLaw {
    dtn_es_params_t ep;
    dtn_es_state_t es;
    dtn_allocation_params_t ap;
    dtn_allocation_state_t al;
    dtn_sea_t sea;
    double omega_e0 = 0.0;
    std::vector<double> theta, omega_e_d;
    explicit EsLaw(const ship3::Ship& sh) {
        sea = {sh.P.omega0, sh.P.g, sh.P.beta};
        dtn_es_default_params(&ep);
        dtn_allocation_default_params(&ap);
        REQUIRE(dtn_allocation_init(&al, &ap) == DTN_OK);
        // The estimate is kept to what the allocation can reach (anti-windup).
        REQUIRE(dtn_allocation_reachable(&ap, &sea, 0.0, &ep.theta_min, &ep.theta_max) == DTN_OK);
        REQUIRE(dtn_es_init(&es, &ep) == DTN_OK);
        omega_e0 = sh.P.omega_e(sh.u(), sh.psi());
    }
    void operator()(bool first, const ship3::Ship& sh, double, double& u_d, double& psi_d) {
        if (first) {
            dtn_es_reset(&es, &ep, sh.omega_e(), omega_e0);
            dtn_allocation_reset(&al, u_d, psi_d, 0.0);
        }
        dtn_es_output_t eo;
        REQUIRE(dtn_es_step(&es, &ep, sh.omega_e(), &eo) == DTN_OK);
        dtn_allocation_output_t ao;
        REQUIRE(dtn_allocation_step(&al, &ap, &sea, eo.omega_e_desired, sh.u(), sh.psi(), &ao) == DTN_OK);
        REQUIRE_FALSE(ao.max_iter_hit);
        u_d = ao.speed_setpoint;
        psi_d = ao.heading_setpoint;
        theta.push_back(eo.theta);
        omega_e_d.push_back(eo.omega_e_desired);
    }
};

}  // namespace

TEST_CASE("extremum seeking: closed loop with the 3-DOF ship leaves the resonant band") {
    // Table 7.1 ship at u0 = 7.5 m/s, psi0 = 0, head seas: ratio 1.926, in the
    // band (1.785, 2.20) of the linearised (7.4) (Floquet, 2 zeta omega_phi =
    // 0.0198 1/s). A small yaw disturbance (2e-5 rad/s^2 at 0.1 rad/s,
    // +-0.1 deg of heading) stands for the waves' yaw moment and breaks the
    // head-sea symmetry of the allocation (B_e = [-1, 0] at psi = 0).
    auto make = [] {
        ship3::Ship sh;
        loop3::start(sh, 7.5);
        sh.yaw_disturbance = [](double t) { return 2e-5 * std::sin(0.1 * t); };
        return sh;
    };
    ship3::Ship free_ship = make();
    const loop3::Record unc = loop3::run(free_ship, 1000.0, nullptr);
    CHECK(unc.max_abs(0.0, 1000.0, &loop3::Sample::phi) > 15.0 * kDeg);  // parametric roll

    ship3::Ship sh = make();
    EsLaw law(sh);
    const loop3::Record rec = loop3::run(
        sh, 1100.0, [&](bool f, const ship3::Ship& s, double A, double& u, double& p) { law(f, s, A, u, p); });
    const double ta = rec.t_activation;
    REQUIRE(ta > 0.0);
    CHECK(ta < 120.0);  // 1 deg grows to a 3 deg amplitude in about 75 s
    // Roll back below 2 deg within 600 s of activation and staying there.
    CHECK(rec.max_abs(ta + 600.0, ta + 1000.0, &loop3::Sample::phi) < 2.0 * kDeg);
    // The true frequency ratio leaves the band (lower edge 1.785) and stays
    // out over the last 400 s, perturbation included.
    CHECK(rec.max_of(ta + 600.0, ta + 1000.0, &loop3::Sample::ratio) < 1.785);
    // The estimate settles near the cost's minimum (ratio 1.72): within
    // +-0.06 of ratio, the hunting seen with the ship's inner-loop lag.
    const double th_end = law.theta.back() / sh.P.omega_phi();
    CHECK(th_end == Approx(1.72).margin(0.06));
    // Limits: heading set-point inside the allocation's band, ship within a
    // degree of it; set-point rates; actuator commands inside their limits.
    CHECK(rec.max_abs(0.0, 1100.0, &loop3::Sample::psi_d) <= law.ap.psi_dev_max + 1e-12);
    CHECK(rec.max_abs(0.0, 1100.0, &loop3::Sample::psi) <= law.ap.psi_dev_max + 1.0 * kDeg);
    double du = 0.0, dpsi = 0.0;
    for (std::size_t i = 1; i < rec.s.size(); ++i) {
        if (rec.s[i - 1].t < ta) continue;
        du = std::max(du, std::fabs(rec.s[i].u_d - rec.s[i - 1].u_d));
        dpsi = std::max(dpsi, std::fabs(rec.s[i].psi_d - rec.s[i - 1].psi_d));
    }
    CHECK(du <= law.ap.u_rate_max * 0.1 * (1.0 + 1e-9));
    CHECK(dpsi <= law.ap.psi_rate_max * 0.1 * (1.0 + 1e-9));
    CHECK(rec.min_of(0.0, 1100.0, &loop3::Sample::u_d) >= law.ap.u_min);
    CHECK(rec.max_of(0.0, 1100.0, &loop3::Sample::n_d) <= 2.5);
    CHECK(rec.min_of(0.0, 1100.0, &loop3::Sample::n_d) >= 0.0);
    CHECK(rec.max_abs(0.0, 1100.0, &loop3::Sample::delta_d) <= 35.0 * kDeg + 1e-12);
}
