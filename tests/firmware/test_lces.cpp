// Extremum seeking with limit-cycle minimisation, thesis Section 7.5.4,
// Figures 7.15-7.18 (firmware/src/control/lces.c).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "detune/allocation.h"
#include "detune/l1_heading.h"
#include "detune/l1_speed.h"
#include "detune/lces.h"
#include "ship3dof.hpp"

using ship3::kDeg;

TEST_CASE("limit-cycle ES: init checks") {
    dtn_lces_params_t p;
    dtn_lces_default_params(&p);
    dtn_lces_state_t s;
    REQUIRE(dtn_lces_init(&s, &p) == DTN_OK);
    auto code = [&](auto mutate) {
        dtn_lces_params_t q = p;
        mutate(q);
        return dtn_lces_init(&s, &q);
    };
    CHECK(dtn_lces_init(nullptr, &p) == DTN_ERR_NULL);
    CHECK(code([](auto& q) { q.detector.dt = 0.05; }) == DTN_ERR_DT);
    CHECK(code([](auto& q) { q.amplitude_scale = 0.0; }) == DTN_ERR_RANGE);
    // The perturbation (0.02 rad/s x 1.5) must be slower than the detector's LP.
    CHECK(code([](auto& q) { q.detector.omega_l = 0.025; }) == DTN_ERR_TIME_SCALE);
    // Detector corners must sit below the roll frequency.
    CHECK(code([](auto& q) { q.omega_phi_min = 0.05; }) == DTN_ERR_TIME_SCALE);
    // The ES's own time-scale checks apply.
    CHECK(code([](auto& q) { q.es.omega_l = 0.02; }) == DTN_ERR_TIME_SCALE);
    CHECK(code([](auto& q) { q.es.inner_bandwidth = 0.02; }) == DTN_ERR_TIME_SCALE);
}

TEST_CASE("limit-cycle ES: minimises a static amplitude map, stops where it is flat") {
    // A synthetic roll: phi = A(theta_out) sin(0.3 t) with a resonance-like
    // amplitude map A = 10 deg * max(0, 1 - ((w - 0.58) / 0.05)^2), i.e. zero
    // below 0.53 rad/s. Started at 0.575 (A = 9.9 deg), the ES must descend
    // the side of the map and stop where A ~ 0, without any frequency model.
    dtn_lces_params_t p;
    dtn_lces_default_params(&p);
    p.es.theta_min = 0.3;
    p.es.theta_max = 0.7;
    dtn_lces_state_t s;
    REQUIRE(dtn_lces_init(&s, &p) == DTN_OK);
    dtn_lces_reset(&s, &p, 0.575);
    dtn_lces_output_t o{};
    double w = 0.575;
    auto amp = [](double x) {
        const double r = (x - 0.58) / 0.05;
        return 10.0 * kDeg * std::max(0.0, 1.0 - r * r);
    };
    double a_end = 0.0;
    for (int k = 0; k < 15000; ++k) {  // 1500 s
        const double phi = amp(w) * std::sin(0.3 * k * 0.1);
        REQUIRE(dtn_lces_step(&s, &p, phi, &o) == DTN_OK);
        w = o.omega_e_desired;
        if (k > 13000) a_end = std::max(a_end, amp(o.theta));
    }
    CHECK(o.theta < 0.545);  // off the resonant side: A(0.545) = 5.1 deg
    // It coasts on into the flat part while the detector, HP and LP still
    // remember the falling amplitude, then stops, not wound up to the bound:
    // within 0.05 rad/s below the edge of the map (0.53).
    CHECK(o.theta > 0.48);
    CHECK(a_end < 1.0 * kDeg);
}

TEST_CASE("limit-cycle ES: hold_amplitude holds theta on a decaying roll the perturbation does not cause") {
    // Outside the band the roll dies out whatever the perturbation does: a
    // synthetic phi = 1.8 deg e^(-t/150 s) sin(0.3 t), independent of theta.
    // The filters see a falling amplitude, which the demodulation turns into
    // a spurious gradient (the thesis' scheme moves theta on it); below
    // hold_amplitude = 2 deg theta must stay where it was.
    auto drift = [](double hold) {
        dtn_lces_params_t p;
        dtn_lces_default_params(&p);
        p.es.theta_min = 0.3;
        p.es.theta_max = 0.7;
        p.hold_amplitude = hold;
        dtn_lces_state_t s;
        REQUIRE(dtn_lces_init(&s, &p) == DTN_OK);
        dtn_lces_reset(&s, &p, 0.55);
        dtn_lces_output_t o{};
        double max_dev = 0.0, max_setpoint_dev = 0.0;
        for (int k = 0; k < 6000; ++k) {  // 600 s
            const double t = k * 0.1;
            REQUIRE(dtn_lces_step(&s, &p, 1.8 * kDeg * std::exp(-t / 150.0) * std::sin(0.3 * t), &o) == DTN_OK);
            max_dev = std::max(max_dev, std::fabs(o.theta - 0.55));
            max_setpoint_dev = std::max(max_setpoint_dev, std::fabs(o.omega_e_desired - 0.55));
        }
        return std::make_pair(max_dev, max_setpoint_dev);
    };
    const auto free_run = drift(0.0);
    const auto held = drift(2.0 * kDeg);
    INFO("theta drift without hold " << free_run.first << " rad/s, with hold " << held.first);
    // Measured: 0.0147 rad/s without the hold (0.05 of omega_e / omega_phi at 0.29 rad/s,
    // a third of the way back across the 6-DOF hull's 1.90-2.06 band).
    CHECK(free_run.first > 1.0e-3);
    CHECK(held.first == 0.0);  // held exactly: no gradient step is taken
    // The perturbation goes on around the held theta (a = 0.008 rad/s).
    CHECK(held.second == Approx(0.008).epsilon(1e-3));
    // The hold is a parameter like the others: negative or non-finite is refused.
    dtn_lces_params_t p;
    dtn_lces_default_params(&p);
    dtn_lces_state_t s;
    p.hold_amplitude = -1e-3;
    CHECK(dtn_lces_init(&s, &p) == DTN_ERR_RANGE);
    p.hold_amplitude = NAN;
    CHECK(dtn_lces_init(&s, &p) == DTN_ERR_NOT_FINITE);
}

TEST_CASE("limit-cycle ES: closed loop with the L1 controllers (Section 7.5.5)") {
    // Section 7.5.5: u0 = 7 m/s, psi0 = 0, head seas, activation at 3 deg;
    // the L1 speed and heading controllers of Sections 7.5.2-7.5.3 with the
    // Figure 7.14 yaw disturbance (0.0005 rad/s^2 at 0.1 rad/s), the
    // allocation with psi_dev_max = 25 deg (Figure 7.21).
    ship3::Ship sh;
    sh.x[0] = 7.0;
    sh.x[1] = sh.steady_shaft(7.0);
    sh.yaw_disturbance = [](double t) { return 0.0005 * std::sin(0.1 * t); };
    const dtn_sea_t sea{sh.P.omega0, sh.P.g, sh.P.beta};
    dtn_lces_params_t lp;
    dtn_lces_default_params(&lp);
    dtn_allocation_params_t ap;
    dtn_allocation_default_params(&ap);
    dtn_allocation_state_t al;
    REQUIRE(dtn_allocation_init(&al, &ap) == DTN_OK);
    REQUIRE(dtn_allocation_reachable(&ap, &sea, 0.0, &lp.es.theta_min, &lp.es.theta_max) == DTN_OK);
    dtn_lces_state_t lc;
    REQUIRE(dtn_lces_init(&lc, &lp) == DTN_OK);
    dtn_l1_speed_params_t sp;
    dtn_l1_speed_default_params(&sp);
    dtn_l1_speed_state_t ss;
    REQUIRE(dtn_l1_speed_init(&ss, &sp) == DTN_OK);
    dtn_l1_speed_reset(&ss, &sp, 7.0, -sh.P.xuu(7.0) * 49.0);  // bumpless at the cruise thrust
    dtn_l1_heading_params_t hp;
    dtn_l1_heading_default_params(&hp);
    dtn_l1_heading_state_t hs;
    REQUIRE(dtn_l1_heading_init(&hs, &hp) == DTN_OK);

    bool active = false;
    double t_act = -1.0, u_d = 7.0, psi_d = 0.0;
    double phi_late = 0.0, ratio_late = 0.0, psi_max = 0.0, psid_max = 0.0, n_lo = 1e9, n_hi = -1e9, d_max = 0.0;
    double du_max = 0.0, dpsi_max = 0.0;
    const double dt = 0.1;
    for (int k = 0; k < 12000; ++k) {  // 1200 s
        const double t = k * dt;
        if (!active) {
            const double A = dtn_lces_observe(&lc, &lp, sh.phi(), nullptr);
            if (A > 3.0 * kDeg) {
                active = true;
                t_act = t;
                dtn_lces_reset(&lc, &lp, sh.omega_e());
                dtn_allocation_reset(&al, u_d, psi_d, 0.0);
            }
        } else {
            dtn_lces_output_t lo;
            REQUIRE(dtn_lces_step(&lc, &lp, sh.phi(), &lo) == DTN_OK);
            dtn_allocation_output_t ao;
            REQUIRE(dtn_allocation_step(&al, &ap, &sea, lo.omega_e_desired, sh.u(), sh.psi(), &ao) == DTN_OK);
            du_max = std::max(du_max, std::fabs(ao.speed_setpoint - u_d));
            dpsi_max = std::max(dpsi_max, std::fabs(ao.heading_setpoint - psi_d));
            u_d = ao.speed_setpoint;
            psi_d = ao.heading_setpoint;
        }
        dtn_l1_speed_output_t so;
        REQUIRE(dtn_l1_speed_step(&ss, &sp, u_d, sh.u(), sh.x[1], &so) == DTN_OK);
        dtn_l1_heading_output_t ho;
        REQUIRE(dtn_l1_heading_step(&hs, &hp, psi_d, sh.psi(), sh.r(), sh.x[6], &ho) == DTN_OK);
        n_lo = std::min(n_lo, so.shaft_speed_setpoint);
        n_hi = std::max(n_hi, so.shaft_speed_setpoint);
        d_max = std::max(d_max, std::fabs(ho.rudder_setpoint));
        psi_max = std::max(psi_max, std::fabs(sh.psi()));
        psid_max = std::max(psid_max, std::fabs(psi_d));
        if (active && t > t_act + 600.0) {
            phi_late = std::max(phi_late, std::fabs(sh.phi()));
            ratio_late = std::max(ratio_late, sh.omega_e() / sh.P.omega_phi());
        }
        for (int i = 0; i < 2; ++i) sh.step(0.5 * dt, so.shaft_speed_setpoint, ho.rudder_setpoint);
    }
    REQUIRE(active);
    CHECK(t_act < 120.0);
    CHECK(phi_late < 2.0 * kDeg);  // roll below 2 deg from 600 s after activation on
    CHECK(ratio_late < 1.785);     // out of the band (lower edge, Floquet of (7.4))
    CHECK(psid_max <= ap.psi_dev_max + 1e-12);
    // The ship's heading exceeds the set-point band only by the L1 tracking
    // error under the disturbance (0.38 deg in the Figure 7.14 test): set
    // psi_dev_max that much below a hard heading limit.
    CHECK(psi_max <= ap.psi_dev_max + 0.6 * kDeg);
    CHECK(du_max <= ap.u_rate_max * dt * (1.0 + 1e-9));
    CHECK(dpsi_max <= ap.psi_rate_max * dt * (1.0 + 1e-9));
    CHECK(n_lo >= sp.n_min);
    CHECK(n_hi <= sp.n_max);
    CHECK(d_max <= hp.delta_max);
}

TEST_CASE("limit-cycle ES: non-finite roll is rejected") {
    dtn_lces_params_t p;
    dtn_lces_default_params(&p);
    dtn_lces_state_t s;
    REQUIRE(dtn_lces_init(&s, &p) == DTN_OK);
    dtn_lces_reset(&s, &p, 0.58);
    dtn_lces_output_t o{};
    REQUIRE(dtn_lces_step(&s, &p, 0.01, &o) == DTN_OK);
    const double last = o.omega_e_desired;
    CHECK(dtn_lces_step(&s, &p, NAN, &o) == DTN_ERR_INPUT);
    CHECK(o.omega_e_desired == last);
    for (double v : {-1e300, 0.0, 1e300}) {
        REQUIRE(dtn_lces_step(&s, &p, v, &o) == DTN_OK);
        CHECK(std::isfinite(o.omega_e_desired));
    }
}
