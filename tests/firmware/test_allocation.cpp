// Control allocation (7.32)-(7.40) from omega_e,d to (u_d, psi_d)
// (firmware/src/control/allocation.c).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "detune/angle.h"
#include "detune/allocation.h"
#include "detune/encounter.h"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

struct Fixture {
    dtn_allocation_params_t p;
    dtn_allocation_state_t s;
    dtn_sea_t sea{0.4353, 9.81, kPi};  // Table 7.1 omega_0, waves towards south
    Fixture() {
        dtn_allocation_default_params(&p);
        REQUIRE(dtn_allocation_init(&s, &p) == DTN_OK);
    }
    double kw() const { return sea.omega_0 * sea.omega_0 / sea.gravity; }
};

}  // namespace

TEST_CASE("allocation: init checks") {
    Fixture f;
    auto code = [&](auto mutate) {
        dtn_allocation_params_t q = f.p;
        mutate(q);
        return dtn_allocation_init(&f.s, &q);
    };
    CHECK(dtn_allocation_init(nullptr, &f.p) == DTN_ERR_NULL);
    CHECK(code([](auto& q) { q.dt = -0.1; }) == DTN_ERR_DT);
    CHECK(code([](auto& q) { q.w_u = NAN; }) == DTN_ERR_NOT_FINITE);
    CHECK(code([](auto& q) { q.w_psi = 0.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.u_min = 13.0; }) == DTN_ERR_ORDER);
    CHECK(code([](auto& q) { q.psi_dev_max = 4.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.dpsi_max = 2.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.max_iter = 0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.u_rate_max = 0.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.du_pref = 2.0; }) == DTN_ERR_RANGE);  // outside the trust region
}

TEST_CASE("allocation: B_e is the derivative of (7.16)") {
    Fixture f;
    // d omega_e = -k_w B_e^T [du, dpsi] (7.32)-(7.33): compare with central
    // differences of (7.16) at several headings (h = 1e-6: error ~ h^2).
    for (double psi : {0.0, 0.3, -0.7, 1.2, 2.5}) {
        const double u = 7.0, h = 1e-6;
        const double c = std::cos(f.sea.wave_direction - psi), s = std::sin(f.sea.wave_direction - psi);
        const double dwdu =
            (dtn_encounter_frequency(&f.sea, u + h, psi) - dtn_encounter_frequency(&f.sea, u - h, psi)) / (2 * h);
        const double dwdp =
            (dtn_encounter_frequency(&f.sea, u, psi + h) - dtn_encounter_frequency(&f.sea, u, psi - h)) / (2 * h);
        CHECK(dwdu == Approx(-f.kw() * c).margin(1e-9));
        CHECK(dwdp == Approx(-f.kw() * u * s).margin(1e-9));
    }
}

TEST_CASE("allocation: head seas uses speed only and inverts (7.16) exactly") {
    Fixture f;
    dtn_allocation_reset(&f.s, 7.5, 0.0, 0.0);
    dtn_allocation_output_t o;
    // 0.01 rad/s below the current omega_e: du = -0.01 / k_w = -0.518 m/s,
    // larger than the 0.002 m/s step of the rate limit, so it is rate limited.
    const double w = dtn_encounter_frequency(&f.sea, 7.5, 0.0) - 0.01;
    REQUIRE(dtn_allocation_step(&f.s, &f.p, &f.sea, w, 7.5, 0.0, &o) == DTN_OK);
    CHECK(o.du == Approx(-0.002).margin(1e-15));
    CHECK(o.dpsi == 0.0);  // B_e = [-1, 0]: heading has no first-order effect
    CHECK(o.speed_limited);
    CHECK(o.infeasible);
    CHECK(o.tau_v == Approx(0.01 / f.kw()).epsilon(1e-12));
    // Repeated steps walk u_d down at the rate limit until the target speed
    // is reached (the operating point held at 7.5 m/s: trust region 1 m/s).
    for (int k = 0; k < 400; ++k) {
        REQUIRE(dtn_allocation_step(&f.s, &f.p, &f.sea, w, 7.5, 0.0, &o) == DTN_OK);
    }
    CHECK(o.speed_setpoint == Approx(7.5 - 0.01 / f.kw()).margin(1e-12));
    CHECK_FALSE(o.infeasible);
    CHECK(o.omega_e_planned == Approx(w).margin(1e-14));  // linear in u: exact
}

TEST_CASE("allocation: off head seas the split follows B_e and W_zeta") {
    Fixture f;
    dtn_allocation_params_t p = f.p;
    p.u_rate_max = 10.0;  // no rate limit, so the unconstrained split shows
    p.psi_rate_max = 10.0;
    REQUIRE(dtn_allocation_init(&f.s, &p) == DTN_OK);
    const double u = 7.0, psi = 20.0 * kDeg;  // 160 deg off the wave direction
    dtn_allocation_reset(&f.s, u, psi, psi);  // heading band centred here: not binding
    const double b0 = std::cos(kPi - psi), b1 = u * std::sin(kPi - psi);
    const double w = dtn_encounter_frequency(&f.sea, u, psi) - 0.005;
    const double tau = 0.005 / f.kw();
    dtn_allocation_output_t o;
    REQUIRE(dtn_allocation_step(&f.s, &p, &f.sea, w, u, psi, &o) == DTN_OK);
    // Min-norm solution with W = I: zeta = B tau / |B|^2 (inside the box).
    CHECK(o.du == Approx(b0 * tau / (b0 * b0 + b1 * b1)).epsilon(1e-12));
    CHECK(o.dpsi == Approx(b1 * tau / (b0 * b0 + b1 * b1)).epsilon(1e-12));
    CHECK(o.tau_achieved == Approx(tau).epsilon(1e-12));
    CHECK(o.dpsi > 0.0);  // turning further away from head seas lowers omega_e
    // The nonlinear (7.16) at the result is within the second-order term
    // k_w u dpsi^2 / 2 of the target.
    CHECK(o.omega_e_planned == Approx(w).margin(f.kw() * u * o.dpsi * o.dpsi));
}

TEST_CASE("allocation: heading band, trust region and rate limits always hold") {
    Fixture f;
    std::mt19937_64 rng(42);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    dtn_allocation_reset(&f.s, 7.0, 0.0, 0.0);
    double u_prev = 7.0, psi_prev = 0.0;
    double u = 7.0, psi = 0.0;
    int feasible = 0;
    for (int k = 0; k < 20000; ++k) {
        // The operating point wanders (ship lagging its set-points) and the
        // target jumps around, often out of reach.
        u = std::clamp(0.9 * u + 0.1 * u_prev + 0.05 * U(rng), 0.5, 14.0);
        psi = dtn_wrap_pi(0.9 * psi + 0.1 * psi_prev + 0.02 * U(rng));
        const double w = 0.55 + 0.08 * U(rng);
        dtn_allocation_output_t o;
        REQUIRE(dtn_allocation_step(&f.s, &f.p, &f.sea, w, u, psi, &o) == DTN_OK);
        REQUIRE_FALSE(o.max_iter_hit);
        // Rate limits (exact by construction; rounding of u + du - u_prev).
        REQUIRE(std::fabs(o.speed_setpoint - u_prev) <= f.p.u_rate_max * f.p.dt + 1e-12);
        REQUIRE(std::fabs(dtn_angle_diff(o.heading_setpoint, psi_prev)) <= f.p.psi_rate_max * f.p.dt + 1e-12);
        // Trust region around the operating point, unless the rate limit
        // forces the set-point further (it wins, by design).
        if (std::fabs(u_prev - u) <= f.p.du_max - f.p.u_rate_max * f.p.dt) {
            REQUIRE(std::fabs(o.du) <= f.p.du_max + 1e-12);
        }
        // Absolute limits, reached at the rate limit from wherever u_d was.
        if (u_prev >= f.p.u_min && u_prev <= f.p.u_max) {
            REQUIRE(o.speed_setpoint >= f.p.u_min - 1e-12);
            REQUIRE(o.speed_setpoint <= f.p.u_max + 1e-12);
        }
        if (std::fabs(psi_prev) <= f.p.psi_dev_max) {
            REQUIRE(std::fabs(o.heading_setpoint) <= f.p.psi_dev_max + 1e-12);
        }
        feasible += o.infeasible ? 0 : 1;
        u_prev = o.speed_setpoint;
        psi_prev = o.heading_setpoint;
    }
    CHECK(feasible > 0);
}

TEST_CASE("allocation: reachable encounter frequencies") {
    Fixture f;
    double lo = 0.0, hi = 0.0;
    REQUIRE(dtn_allocation_reachable(&f.p, &f.sea, 0.0, &lo, &hi) == DTN_OK);
    // Head seas, heading band +-25 deg: cos in [cos 25, 1] (sign flipped by beta = pi).
    CHECK(lo == Approx(0.4353 + f.kw() * 3.0 * std::cos(25 * kDeg)).epsilon(1e-12));
    CHECK(hi == Approx(0.4353 + f.kw() * 12.0).epsilon(1e-12));
    // Beam seas (psi_ref = 90 deg): cos(beta - psi) ranges over [-sin 25, sin 25].
    REQUIRE(dtn_allocation_reachable(&f.p, &f.sea, kPi / 2, &lo, &hi) == DTN_OK);
    CHECK(lo == Approx(0.4353 - f.kw() * 12.0 * std::sin(25 * kDeg)).epsilon(1e-12));
    CHECK(hi == Approx(0.4353 + f.kw() * 12.0 * std::sin(25 * kDeg)).epsilon(1e-12));
    // Brute force over a grid of the band agrees.
    for (double psi_ref : {0.0, 0.4, 1.5, 2.9, -2.0}) {
        REQUIRE(dtn_allocation_reachable(&f.p, &f.sea, psi_ref, &lo, &hi) == DTN_OK);
        double blo = 1e9, bhi = -1e9;
        for (int i = 0; i <= 200; ++i)
            for (int j = 0; j <= 200; ++j) {
                const double u = f.p.u_min + (f.p.u_max - f.p.u_min) * i / 200.0;
                const double psi = psi_ref - f.p.psi_dev_max + 2 * f.p.psi_dev_max * j / 200.0;
                const double w = dtn_encounter_frequency(&f.sea, u, psi);
                blo = std::min(blo, w);
                bhi = std::max(bhi, w);
            }
        CHECK(lo <= blo + 1e-12);
        CHECK(hi >= bhi - 1e-12);
        CHECK(lo == Approx(blo).margin(1e-4));  // grid resolution of the heading
        CHECK(hi == Approx(bhi).margin(1e-4));
    }
}

TEST_CASE("allocation: non-finite input is rejected, the set-points held") {
    Fixture f;
    dtn_allocation_reset(&f.s, 7.0, 0.1, 0.0);
    dtn_allocation_output_t o;
    CHECK(dtn_allocation_step(&f.s, &f.p, &f.sea, NAN, 7.0, 0.0, &o) == DTN_ERR_INPUT);
    CHECK(o.speed_setpoint == 7.0);
    CHECK(o.heading_setpoint == Approx(0.1).margin(1e-15));
    CHECK(dtn_allocation_step(&f.s, &f.p, &f.sea, 0.5, INFINITY, 0.0, &o) == DTN_ERR_INPUT);
    dtn_sea_t bad = f.sea;
    bad.omega_0 = NAN;
    CHECK(dtn_allocation_step(&f.s, &f.p, &bad, 0.5, 7.0, 0.0, &o) == DTN_ERR_INPUT);
    CHECK(dtn_allocation_step(nullptr, &f.p, &f.sea, 0.5, 7.0, 0.0, &o) == DTN_ERR_NULL);
    // Extreme finite inputs give finite set-points.
    for (double w : {-1e300, 0.0, 1e300}) {
        for (double u : {-1e300, 0.0, 1e300}) {
            REQUIRE(dtn_allocation_step(&f.s, &f.p, &f.sea, w, u, 1e300, &o) == DTN_OK);
            CHECK(std::isfinite(o.speed_setpoint));
            CHECK(std::isfinite(o.heading_setpoint));
        }
    }
}
