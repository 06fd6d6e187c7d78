// Chapter 8 case study (Section 8.2, initial estimate (8.26)) with the firmware's EKF:
// omega_0 = 0.4684 rad/s, the ship accelerates from 5 to 5.66 m/s and rolls
// parametrically; roll, roll rate and speed are measured with noise. Plus what the
// thesis' filter needs and the extensions buy: the excitation phase, the dispersion
// constraint, the cubic spring, a later speed change, an oblique heading.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include "detune/ekf.h"
#include "observer_cases.hpp"

using namespace obstest;

namespace {

struct Run {
    std::vector<double> t, we, we_bound, w0, w0_bound, we_true, roll;

    // Mean of the true omega_e over [t0, t1].
    double true_mean(double t0, double t1) const {
        double s = 0.0;
        int n = 0;
        for (std::size_t i = 0; i < t.size(); ++i) {
            if (t[i] >= t0 && t[i] <= t1) {
                s += we_true[i];
                ++n;
            }
        }
        return s / n;
    }
    double max_rel(const std::vector<double>& v, double ref, double t0, double t1) const {
        double m = 0.0;
        for (std::size_t i = 0; i < t.size(); ++i) {
            if (t[i] >= t0 && t[i] <= t1) {
                m = std::fmax(m, std::fabs(v[i] - ref) / ref);
            }
        }
        return m;
    }
    double max_rel_track(double t0, double t1) const  // against the instantaneous truth
    {
        double m = 0.0;
        for (std::size_t i = 0; i < t.size(); ++i) {
            if (t[i] >= t0 && t[i] <= t1) {
                m = std::fmax(m, std::fabs(we[i] - we_true[i]) / we_true[i]);
            }
        }
        return m;
    }
    double at(const std::vector<double>& v, double tq) const {
        for (std::size_t i = 0; i < t.size(); ++i) {
            if (t[i] >= tq - 1e-9) {
                return v[i];
            }
        }
        return v.back();
    }
    double max_roll_deg(double t0, double t1) const {
        double m = 0.0;
        for (std::size_t i = 0; i < t.size(); ++i) {
            if (t[i] >= t0 && t[i] < t1) {
                m = std::fmax(m, std::fabs(roll[i]));
            }
        }
        return m / kDeg;
    }
};

// The EKF with the Section 8.2 ship's model: (8.2) with the Table 7.1 coefficients and
// the cubic spring of the simulated ship, alpha = 0 (the excitation phase at t = 0, where
// the simulation starts), the surge model of (8.3) with the case's m11, d11.
dtn_ekf_params_t ch8_params(dtn_ekf_phase_model_t model) {
    const Ch8Ship ship;
    dtn_ekf_params_t p;
    dtn_ekf_default_params(&p);
    p.phase_model = model;
    p.m44 = ship.m44;
    p.d44 = ship.d44;
    p.gamma2 = ship.gamma2;
    p.gamma1 = ship.gamma1;
    p.alpha = 0.0;
    p.k3 = ship.k3;
    // The case's linear surge (8.3) as a ship model: m - a11 = m11, and a linear damping
    // x_u = -d11 with no ITTC line (S = 0), whose secant at any speed is d11 exactly.
    p.ship.mass = ship.m11;
    p.ship.added_mass = 0.0;
    p.ship.x_u = -ship.d11;
    p.ship.wetted_surface = 0.0;
    return p;  // x0 = (8.26), P0, Qc, Rc: the defaults (see ekf.c)
}

Run run(const dtn_ekf_params_t& p, Ch8Case& c, double t_end, double heading = NAN) {
    dtn_ekf_state_t s;
    REQUIRE(dtn_ekf_init(&s, &p) == DTN_OK);
    Run r;
    r.t.push_back(0.0);
    r.we.push_back(s.out.x[DTN_EKF_OMEGA_E]);
    r.we_bound.push_back(s.out.bound[DTN_EKF_OMEGA_E]);
    r.w0.push_back(s.out.x[DTN_EKF_OMEGA_0]);
    r.w0_bound.push_back(s.out.bound[DTN_EKF_OMEGA_0]);
    r.we_true.push_back(kOmega0 + kWaveNumber * 5.0);
    r.roll.push_back(2.0 * kPi / 90.0);
    const long n = std::lround(t_end / p.dt);
    for (long k = 1; k <= n; ++k) {
        const Ch8Sample m = c.next();
        dtn_ekf_input_t in{};
        in.roll = m.roll_meas;
        in.roll_rate = m.rate_meas;
        in.speed = m.speed_meas;
        in.roll_fresh = true;
        in.roll_rate_fresh = true;
        in.speed_fresh = m.speed_fresh;
        in.tau_surge = m.tau_surge;
        in.heading_valid = std::isfinite(heading);
        in.heading = std::isfinite(heading) ? heading : 0.0;
        dtn_ekf_output_t o;
        REQUIRE(dtn_ekf_step(&s, &p, &in, &o) == DTN_OK);
        r.t.push_back(m.t);
        r.we.push_back(o.x[DTN_EKF_OMEGA_E]);
        r.we_bound.push_back(o.bound[DTN_EKF_OMEGA_E]);
        r.w0.push_back(o.x[DTN_EKF_OMEGA_0]);
        r.w0_bound.push_back(o.bound[DTN_EKF_OMEGA_0]);
        r.we_true.push_back(m.omega_e_true);
        r.roll.push_back(m.roll);
    }
    return r;
}

}  // namespace

TEST_CASE("ch8: the (8.26) case with the thesis' EKF (phase omega_e t)") {
    Ch8Case c(1);
    const Run r = run(ch8_params(DTN_EKF_PHASE_TIME), c, 1000.0);
    const double mean = r.true_mean(400.0, 1000.0);
    // 5.66 m/s: omega_e = 0.4684 + 0.022365 * 5.66 = 0.5950; the wave surge averages out.
    CHECK(mean == Approx(0.5950).margin(2e-4));
    // The resonance is there and lasts (Figure 8.1: heavy parametric roll).
    CHECK(r.max_roll_deg(150, 1000) > 15.0);
    CHECK(r.max_roll_deg(900, 1000) > 15.0);
    const double e_we = r.max_rel(r.we, mean, 500.0, 1000.0);
    const double e_w0 = r.max_rel(r.w0, kOmega0, 500.0, 1000.0);
    std::printf(
        "ch8 (thesis phase model): max |omega_e - mean| / mean over 500-1000 s = %.3f %%, "
        "max |omega_0 - 0.4684| / 0.4684 = %.3f %%; 3-sigma bound of omega_e %.4f -> %.4f "
        "(500 s) -> %.4f (1000 s) rad/s, of omega_0 %.4f -> %.4f rad/s\n",
        100 * e_we, 100 * e_w0, r.at(r.we_bound, 0), r.at(r.we_bound, 500), r.at(r.we_bound, 1000), r.at(r.w0_bound, 0),
        r.at(r.w0_bound, 1000));
    // Issue 4: within 2 % of the true mean within 500 s, omega_0 within 5 % while the
    // resonance lasts. (It does better: 0.2 % and 0.1 %.)
    CHECK(e_we < 0.02);
    CHECK(e_w0 < 0.05);
    CHECK(r.max_rel(r.w0, kOmega0, 200.0, 1000.0) < 0.05);
    // The confidence bound (8.25) shrinks: from 3 sqrt(4e-3) = 0.19 rad/s to below 1 % of
    // omega_e by 100 s and stays there.
    CHECK(r.at(r.we_bound, 0.0) == Approx(0.1897).epsilon(1e-3));
    double worst_late = 0.0;
    for (std::size_t i = 0; i < r.t.size(); ++i) {
        if (r.t[i] >= 100.0) {
            worst_late = std::fmax(worst_late, r.we_bound[i]);
        }
    }
    CHECK(worst_late < 0.01 * mean);
    CHECK(r.at(r.we_bound, 1000.0) < r.at(r.we_bound, 50.0));
    CHECK(r.at(r.w0_bound, 1000.0) < 0.01 * r.at(r.w0_bound, 0.0));
}

TEST_CASE("ch8: the phase-state EKF locks whatever the excitation phase at start") {
    // The filter is told alpha = e while the ship's excitation starts at phase 0: an
    // unknown wave phase. 0.5 % after 500 s for every e (observed: < 0.1 %).
    for (double e : {-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0}) {
        Ch8Case c(2);
        dtn_ekf_params_t p = ch8_params(DTN_EKF_PHASE_STATE);
        p.alpha = e;
        const Run r = run(p, c, 800.0);
        const double mean = r.true_mean(400.0, 800.0);
        INFO("initial phase error " << e << " rad");
        CHECK(r.max_rel(r.we, mean, 500.0, 800.0) < 0.005);
        CHECK(r.max_rel(r.w0, kOmega0, 500.0, 800.0) < 0.005);
    }
}

TEST_CASE("ch8: the thesis' phase model needs the excitation phase at start") {
    // Same as above with the thesis' omega_e t. The estimate must absorb a phase error e
    // as omega_e + e / t: with |e| = 1 rad it is still within 0.5 % at 500 s, with
    // |e| = 2-3 rad it is 2.7-5 % off (and converges only as 1/t).
    for (double e : {-1.0, 1.0}) {
        Ch8Case c(2);
        dtn_ekf_params_t p = ch8_params(DTN_EKF_PHASE_TIME);
        p.alpha = e;
        const Run r = run(p, c, 500.0);
        INFO("initial phase error " << e << " rad");
        CHECK(std::fabs(r.at(r.we, 500.0) - 0.5950) / 0.5950 < 0.005);
    }
    for (double e : {-3.0, -2.0, 3.0}) {
        Ch8Case c(2);
        dtn_ekf_params_t p = ch8_params(DTN_EKF_PHASE_TIME);
        p.alpha = e;
        const Run r = run(p, c, 500.0);
        INFO("initial phase error " << e << " rad");
        CHECK(std::fabs(r.at(r.we, 500.0) - 0.5950) / 0.5950 > 0.02);
    }
}

TEST_CASE("ch8: without the dispersion constraint omega_0 is not observable at constant speed") {
    // (8.5) carries (8.4) only differentiated: after the acceleration the speed is
    // constant and nothing informs omega_0 (Figure 8.2: a wide, slowly converging bound).
    Ch8Case c(1);
    dtn_ekf_params_t p = ch8_params(DTN_EKF_PHASE_TIME);
    p.dispersion_constraint = false;
    const Run r = run(p, c, 1000.0);
    // omega_e itself is still found from the roll.
    CHECK(r.max_rel(r.we, r.true_mean(400, 1000), 500.0, 1000.0) < 0.02);
    // omega_0's bound stays near its prior (0.19 rad/s): > 0.1 rad/s at 1000 s, against
    // 1e-3 with the constraint.
    CHECK(r.at(r.w0_bound, 1000.0) > 0.1);
}

TEST_CASE("ch8: a linear roll model (8.2) on a ship with a cubic spring goes astray") {
    // Why the filter's model carries k3: at 20 deg the cubic term is half the linear
    // spring, and the linear model explains the roll with a wrong omega_e.
    Ch8Case c(1);
    dtn_ekf_params_t p = ch8_params(DTN_EKF_PHASE_TIME);
    p.k3 = 0.0;
    const Run r = run(p, c, 1000.0);
    CHECK(std::fabs(r.at(r.we, 1000.0) - 0.5950) / 0.5950 > 0.10);
}

TEST_CASE("ch8: omega_e follows a later speed change (dispersion constraint)") {
    // At 600 s the ship is ordered to 3.5 m/s (omega_e 0.595 -> 0.547). Both phase models
    // track the instantaneous omega_e within 1 % from 800 s (observed 0.2 % / 0.05 %):
    // omega_0 is known by then, and (8.4) maps the measured speed to omega_e.
    for (auto model : {DTN_EKF_PHASE_TIME, DTN_EKF_PHASE_STATE}) {
        Ch8Case c(1, 5.66, 600.0, 3.5);
        const Run r = run(ch8_params(model), c, 1500.0);
        INFO("phase model " << model);
        CHECK(r.at(r.we_true, 1400.0) == Approx(0.547).margin(2e-3));
        CHECK(r.max_rel_track(800.0, 1500.0) < 0.01);
        CHECK(r.max_rel(r.w0, kOmega0, 800.0, 1500.0) < 0.01);
    }
}

TEST_CASE("ch8: heading-aware form (7.16) with the heading measured") {
    // Bow seas 30 deg off the bow: beta_w - psi = 150 deg, omega_e = omega_0 +
    // k_w u cos(30 deg) = 0.578 rad/s at 5.66 m/s (still parametric: ratio 1.92).
    const double rel = 150.0 * kDeg;
    dtn_ekf_params_t p = ch8_params(DTN_EKF_PHASE_STATE);
    const double psi = p.wave_direction - rel;
    Ch8Case c1(3);
    c1.relative_heading_cos = std::cos(rel);
    const Run with = run(p, c1, 800.0, psi);
    Ch8Case c2(3);
    c2.relative_heading_cos = std::cos(rel);
    const Run without = run(p, c2, 800.0);  // head-sea form (8.4)
    // omega_e comes from the roll either way.
    CHECK(with.max_rel(with.we, with.true_mean(400, 800), 500.0, 800.0) < 0.005);
    CHECK(without.max_rel(without.we, without.true_mean(400, 800), 500.0, 800.0) < 0.005);
    // omega_0: right with (7.16); with (8.4) it solves 0.578 = w0 + w0^2 u / g, w0 = 0.458.
    CHECK(with.max_rel(with.w0, kOmega0, 500.0, 800.0) < 0.005);
    CHECK(without.at(without.w0, 800.0) == Approx(0.4580).margin(2e-3));
}

TEST_CASE("ch8: without a surge-force model, tau_1c = d11 x (last speed-log reading) will do") {
    // The bridge may not know tau_1c of (8.23). Feeding the steady-state force of the last
    // measured speed makes the model's u_dot ~ 0 between speed-log readings; omega_e and
    // omega_0 are as good as with the true force (observed 0.1 % / 0.1 %), also through
    // the speed change at 600 s.
    Ch8Case c(1, 5.66, 600.0, 3.5);
    const dtn_ekf_params_t p = ch8_params(DTN_EKF_PHASE_STATE);
    dtn_ekf_state_t s;
    REQUIRE(dtn_ekf_init(&s, &p) == DTN_OK);
    double last_speed = 5.0, worst_we = 0.0, worst_w0 = 0.0;
    for (long k = 1; k <= 15000; ++k) {
        const Ch8Sample m = c.next();
        if (m.speed_fresh) {
            last_speed = m.speed_meas;
        }
        dtn_ekf_input_t in{};
        in.roll = m.roll_meas;
        in.roll_rate = m.rate_meas;
        in.speed = m.speed_meas;
        in.roll_fresh = in.roll_rate_fresh = true;
        in.speed_fresh = m.speed_fresh;
        in.tau_surge = -p.ship.x_u * last_speed;  // d11 u
        dtn_ekf_output_t o;
        REQUIRE(dtn_ekf_step(&s, &p, &in, &o) == DTN_OK);
        if ((m.t >= 500.0 && m.t <= 600.0) || m.t >= 800.0) {
            worst_we = std::fmax(worst_we, std::fabs(o.x[DTN_EKF_OMEGA_E] - m.omega_e_true) / m.omega_e_true);
            worst_w0 = std::fmax(worst_w0, std::fabs(o.x[DTN_EKF_OMEGA_0] - kOmega0) / kOmega0);
        }
    }
    CHECK(worst_we < 0.01);
    CHECK(worst_w0 < 0.005);
}
