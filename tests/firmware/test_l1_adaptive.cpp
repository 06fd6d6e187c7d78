// L1 adaptive speed (7.56)-(7.64) and heading (7.65)-(7.74) controllers
// (firmware/src/control/l1_adaptive.c): tracking tests of Figures 7.13 and
// 7.14 against the 3-DOF ship with actuator dynamics, unknown parameters
// starting at zero.
//
// Frequencies: the thesis writes "0.02 s^-1" and "0.05 s^-1"; read as rad/s.
// In Hz the 5 deg heading sinusoid at 0.314 rad/s would need a yaw
// acceleration of 5 deg * 0.314^2 = 8.6e-3 rad/s^2, i.e. 7 rad of rudder for
// k_n/t_n = 1.24e-3 1/s^2 (stops at 0.61 rad), and the 0.25 m/s speed
// sinusoid at 0.126 rad/s a thrust swing of 2.6 MN through a 20 s shaft lag:
// neither is trackable; at rad/s Figure 7.14's rudder (+-35 deg) and Figure
// 7.13's thrust (0-3 MN) come out as printed.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "detune/bridge.h"
#include "detune/l1_heading.h"
#include "detune/l1_speed.h"
#include "detune/rate_limiter.h"
#include "ship3dof.hpp"

using ship3::kDeg;

TEST_CASE("L1: projection operator and Lyapunov solution") {
    // Inside the inner set Proj(th, y) = y; in the boundary layer the outward
    // part is scaled by 1 - f; inward motion is never changed.
    CHECK(dtn_l1_proj(0.0, 5.0, -1.0, 1.0, 0.1) == 5.0);
    CHECK(dtn_l1_proj(0.9, 5.0, -1.0, 1.0, 0.1) == 5.0);  // f = 0 at h_in = 0.9
    // th = 0.95: f = (0.9025 - 0.81) / (1 - 0.81) = 0.48684
    CHECK(dtn_l1_proj(0.95, 5.0, -1.0, 1.0, 0.1) == Approx(5.0 * (1.0 - 0.0925 / 0.19)).epsilon(1e-12));
    CHECK(dtn_l1_proj(0.95, -5.0, -1.0, 1.0, 0.1) == -5.0);
    CHECK(dtn_l1_proj(1.0, 5.0, -1.0, 1.0, 0.1) == 0.0);  // f = 1 on the bound
    CHECK(dtn_l1_proj(-1.0, -5.0, -1.0, 1.0, 0.1) == 0.0);
    // A^T P + P A = -q I for the heading's A_m.
    double P[2][2];
    const double a1 = -0.01, a2 = -0.14, q = 1e-3;
    dtn_l1_lyapunov2(a1, a2, q, P);
    const double A[2][2] = {{0.0, 1.0}, {a1, a2}};
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
            double v = 0.0;
            for (int k = 0; k < 2; ++k) v += A[k][i] * P[k][j] + P[i][k] * A[k][j];
            CHECK(v == Approx(i == j ? -q : 0.0).margin(1e-15));
        }
    CHECK(P[0][0] > 0.0);
    CHECK(P[0][0] * P[1][1] - P[0][1] * P[1][0] > 0.0);  // positive definite
}

TEST_CASE("L1: init checks") {
    dtn_l1_speed_params_t sp;
    dtn_l1_speed_default_params(&sp);
    dtn_l1_speed_state_t ss;
    REQUIRE(dtn_l1_speed_init(&ss, &sp) == DTN_OK);
    auto scode = [&](auto mutate) {
        dtn_l1_speed_params_t q = sp;
        mutate(q);
        return dtn_l1_speed_init(&ss, &q);
    };
    CHECK(dtn_l1_speed_init(nullptr, &sp) == DTN_ERR_NULL);
    CHECK(scode([](auto& q) { q.dt = 0.0; }) == DTN_ERR_DT);
    CHECK(scode([](auto& q) { q.a_m = 0.05; }) == DTN_ERR_RANGE);  // not Hurwitz
    CHECK(scode([](auto& q) { q.gamma = NAN; }) == DTN_ERR_NOT_FINITE);
    CHECK(scode([](auto& q) { q.theta0 = 1e6; }) == DTN_ERR_RANGE);  // outside its bounds
    CHECK(scode([](auto& q) { q.sigma_min = 1e7; }) == DTN_ERR_ORDER);
    // k dt too large for the discrete filter loop (pole at -(k + omega_n)).
    CHECK(scode([](auto& q) { q.k = 30.0; }) == DTN_ERR_TIME_SCALE);
    // Gamma P so large that the 10 ms substeps cannot integrate the adaptation.
    CHECK(scode([](auto& q) { q.q = 1e12; }) == DTN_ERR_TIME_SCALE);

    dtn_l1_heading_params_t hp;
    dtn_l1_heading_default_params(&hp);
    dtn_l1_heading_state_t hs;
    REQUIRE(dtn_l1_heading_init(&hs, &hp) == DTN_OK);
    auto hcode = [&](auto mutate) {
        dtn_l1_heading_params_t q = hp;
        mutate(q);
        return dtn_l1_heading_init(&hs, &q);
    };
    CHECK(hcode([](auto& q) { q.a_m2 = 0.1; }) == DTN_ERR_RANGE);
    CHECK(hcode([](auto& q) { q.omega_min = 1.0; }) == DTN_ERR_ORDER);
    CHECK(hcode([](auto& q) { q.omega0 = 1.0; }) == DTN_ERR_RANGE);
    CHECK(hcode([](auto& q) { q.delta_rate_max = 0.0; }) == DTN_ERR_RANGE);
    CHECK(hcode([](auto& q) { q.delta_rate_max = INFINITY; }) == DTN_ERR_NOT_FINITE);
    // omega_max k = 0.1 * 2500: the discrete loop at dt = 0.1 s is unstable.
    CHECK(hcode([](auto& q) { q.omega_max = 0.1; }) == DTN_ERR_TIME_SCALE);
    // q = 1 (the thesis' "arbitrary" Q = I): adaptation at ~190 rad/s, too fast for 10 ms.
    CHECK(hcode([](auto& q) { q.q = 1.0; }) == DTN_ERR_TIME_SCALE);
    CHECK(hcode([](auto& q) {
              q.q = 1.0;
              q.substeps = 1000;
          }) == DTN_OK);  // 0.1 ms substeps
}

TEST_CASE("L1 speed: Figure 7.13 tracking with the surge model and the 20 s shaft lag") {
    ship3::Ship sh;
    sh.x[0] = 7.0;
    sh.x[1] = sh.steady_shaft(7.0);
    sh.x[2] = 0.0;  // no roll: surge only
    dtn_l1_speed_params_t p;
    dtn_l1_speed_default_params(&p);
    dtn_l1_speed_state_t s;
    REQUIRE(dtn_l1_speed_init(&s, &p) == DTN_OK);
    // No reset: the estimates and the filter start at zero, so the first
    // demand is tau_m alone (-30 MN) and the ship first slows down, as in the
    // thesis ("the initial speed decrease is due to the reference offset and
    // the unknown parameters").
    const double dt = p.dt;
    double u_ref = 7.0;  // the ideal closed loop (7.56) with theta, sigma cancelled: u' = a_m (u - u_d)
    double e_ref = 0.0, e_track = 0.0, e_pred = 0.0, e_ref_free = 0.0, n_lo = 1e9, n_hi = -1e9;
    double theta_err = 0.0;
    for (int k = 0; k < 10000; ++k) {
        const double t = k * dt;
        const double u_d = 7.0 + 0.25 * std::sin(0.02 * t) + std::clamp((t - 472.0) * 0.01, 0.0, 2.0);
        dtn_l1_speed_output_t o;
        REQUIRE(dtn_l1_speed_step(&s, &p, u_d, sh.u(), sh.x[1], &o) == DTN_OK);
        n_lo = std::min(n_lo, o.shaft_speed_setpoint);
        n_hi = std::max(n_hi, o.shaft_speed_setpoint);
        if (t > 100.0) {
            e_track = std::max(e_track, std::fabs(sh.u() - u_d));
            e_ref = std::max(e_ref, std::fabs(sh.u() - u_ref));
            e_pred = std::max(e_pred, std::fabs(o.u_hat - sh.u()));
            if (t < 560.0 || t > 800.0) e_ref_free = std::max(e_ref_free, std::fabs(sh.u() - u_ref));
        }
        if (t > 900.0) {  // thetah estimates x_|u|u |u| once the shaft works off its stop
            theta_err = std::max(theta_err, std::fabs(o.theta_hat / (sh.P.xuu(sh.u()) * sh.u()) - 1.0));
        }
        u_ref += dt * p.a_m * (u_ref - u_d);
        for (int i = 0; i < 2; ++i) sh.step(0.5 * dt, o.shaft_speed_setpoint, 0.0);
    }
    // Bounds asserted (measured: 0.54, 0.33, 0.11, 0.0007 m/s; see below):
    //   |u - u_d| <= 0.6 m/s after the first 100 s: the a_m = -0.05 1/s design
    //     itself lags the 0.01 m/s^2 ramp by 0.01/0.05 = 0.2 m/s, and on the
    //     ramp (560-800 s) the shaft is at its 2.5 rev/s stop;
    //   |u - u_ref| <= 0.4 m/s against the ideal reference system, over the
    //     whole run, and <= 0.15 m/s where the shaft is off its stop;
    //   |uh - u| <= 0.01 m/s: the predictor error, the quantity L1 bounds by
    //     O(1/sqrt(Gamma)).
    CHECK(e_track <= 0.6);
    CHECK(e_ref <= 0.4);
    CHECK(e_ref_free <= 0.15);
    CHECK(e_pred <= 0.01);
    CHECK(theta_err <= 0.25);  // thetah within 25 % of the true x_|u|u |u|
    CHECK(n_lo >= p.n_min);
    CHECK(n_hi <= p.n_max);
}

TEST_CASE("L1 heading: Figure 7.14 tracking with the Nomoto model, rudder servo and yaw disturbance") {
    ship3::Ship sh;
    sh.x[2] = 0.0;
    sh.yaw_disturbance = [](double t) { return 0.0005 * std::sin(0.1 * t); };  // sigma(t), rad/s^2
    dtn_l1_heading_params_t p;
    dtn_l1_heading_default_params(&p);
    // Figure 7.14 has the servo (7.54) but no steering-gear rate limit (the
    // default 1 rad/s is never reached): its +-35 deg rudder against the
    // 0.1 rad/s disturbance (0.0005 / k_n/t_n = 23 deg of rudder to cancel
    // it) moves at up to 3.5 deg/s, more than a 2.3 deg/s gear gives.
    REQUIRE(p.delta_rate_max == 1.0);
    dtn_l1_heading_state_t s;
    REQUIRE(dtn_l1_heading_init(&s, &p) == DTN_OK);
    const double dt = p.dt;
    double xr[2] = {0.0, 0.0};  // ideal reference system x' = A_m x + B k_g psi_d
    double e_ref = 0.0, e_track = 0.0, e_pred = 0.0, w_err = 0.0;
    for (int k = 0; k < 5000; ++k) {
        const double t = k * dt;
        const double psi_d = kDeg * (5.0 * std::sin(0.05 * t) + std::clamp((t - 200.0) * 0.1, 0.0, 10.0));
        dtn_l1_heading_output_t o;
        REQUIRE(dtn_l1_heading_step(&s, &p, psi_d, sh.psi(), sh.r(), sh.x[6], &o) == DTN_OK);
        if (t > 100.0) {
            e_track = std::max(e_track, std::fabs(sh.psi() - psi_d));
            e_ref = std::max(e_ref, std::fabs(sh.psi() - xr[0]));
            e_pred = std::max(e_pred, std::fabs(o.psi_hat - sh.psi()));
        }
        if (t > 400.0) w_err = std::max(w_err, std::fabs(o.omega_hat / (sh.P.kn / sh.P.tn) - 1.0));
        for (int j = 0; j < 10; ++j) {  // reference system, semi-implicit Euler at 10 ms
            xr[1] += 0.01 * (p.a_m1 * xr[0] + p.a_m2 * xr[1] - p.a_m1 * psi_d);
            xr[0] += 0.01 * xr[1];
        }
        for (int i = 0; i < 2; ++i) sh.step(0.5 * dt, sh.steady_shaft(7.5), o.rudder_setpoint);
    }
    // Bounds asserted (measured 4.78, 0.40, 0.02 deg):
    //   |psi - psi_d| <= 5.5 deg: A_m (omega 0.1 rad/s, zeta 0.7) is the
    //     desired closed loop and lags a 0.05 rad/s sinusoid by 43 deg
    //     (|1 - 0.975 e^-43j| * 5 deg = 3.6 deg), plus the ramp's lag;
    //   |psi - x_ref| <= 0.6 deg against that ideal reference system, with
    //     the unknown gain, damping and the +-0.0005 rad/s^2 disturbance
    //     (alone it would swing the open-loop heading by 0.0005/0.1^2 = 2.9 deg);
    //   |psih - psi| <= 0.05 deg (predictor error).
    CHECK(e_track <= 5.5 * kDeg);
    CHECK(e_ref <= 0.6 * kDeg);
    CHECK(e_pred <= 0.05 * kDeg);
    // omegah near k_n / t_n = 1.24e-3 (measured within 40 %): L1 bounds the
    // tracking, not the estimates; this only shows the sign and size are learnt.
    CHECK(w_err <= 0.5);
}

namespace {
struct GearRun {
    double e_track = 0.0;        // max |psi - psi_d| after 100 s, rad
    double psi_max = 0.0;        // max |psi|, rad (the heading is not wrapped: a circle shows as > pi)
    double r_max = 0.0;          // max |r|, rad/s
    double d_max = 0.0;          // max |rudder set-point|, rad
    double rate_max = 0.0;       // max |law output step| / dt, rad/s
    double clamped_share = 0.0;  // share of the cycles with the law's filter input clamped (rate or stop)
};

// The L1 heading law in the bridge's loop: its set-point through the bridge's
// 2.3 deg/s rate limiter (bridge.c, rudder_limiter), the servo (7.54) with
// t_delta = 5 s and the +-35 deg stops of ship3dof.hpp, on the course-unstable
// Nomoto ship of Table 7.1 (t_n = -160.15 s), a constant yaw moment of 1e-4
// rad/s^2 (4.6 deg of rudder to hold), unknown parameters starting at zero.
// ref = 0: Figure 7.14's reference without its sinusoidal disturbance;
// ref = 1: a 25 deg turn at 0.2 deg/s from 100 s (the allocation's band and
// about its heading rate).
// Sensor noise as in the SIL (white, per 0.1 s sample): heading sigma_psi, yaw rate sigma_r (rad,
// rad/s); rudder_effect scales the ship's k_n (the model error an adaptive law is for).
struct SensorNoise {
    double sigma_psi = 0.0, sigma_r = 0.0, rudder_effect = 1.0;
};

GearRun run_with_gear(const dtn_l1_heading_params_t& p, int ref, SensorNoise noise = {}) {
    ship3::Ship sh;
    sh.x[2] = 0.0;
    sh.P.kn *= noise.rudder_effect;
    std::mt19937_64 rng(1);
    std::normal_distribution<double> n01(0.0, 1.0);
    sh.yaw_disturbance = [](double) { return 1.0e-4; };
    dtn_l1_heading_state_t s;
    REQUIRE(dtn_l1_heading_init(&s, &p) == DTN_OK);
    dtn_rate_limiter_params_t rp;
    dtn_rate_limiter_default_params(&rp);
    rp.dt = p.dt;
    rp.rate_max = 2.3 * kDeg;
    dtn_rate_limiter_state_t rl;
    REQUIRE(dtn_rate_limiter_init(&rl, &rp) == DTN_OK);
    dtn_rate_limiter_reset(&rl, 0.0);
    GearRun g;
    double last = 0.0;
    for (int k = 0; k < 12000; ++k) {  // 1200 s
        const double t = k * p.dt;
        const double psi_d = ref == 0 ? kDeg * (5.0 * std::sin(0.05 * t) + std::clamp((t - 200.0) * 0.1, 0.0, 10.0))
                                      : kDeg * std::clamp((t - 100.0) * 0.2, 0.0, 25.0);
        dtn_l1_heading_output_t o;
        const double psi_m = sh.psi() + noise.sigma_psi * n01(rng), r_m = sh.r() + noise.sigma_r * n01(rng);
        REQUIRE(dtn_l1_heading_step(&s, &p, psi_d, psi_m, r_m, sh.x[6], &o) == DTN_OK);
        const double d = dtn_rate_limiter_step(&rl, o.rudder_setpoint);
        if (t > 100.0) g.e_track = std::max(g.e_track, std::fabs(sh.psi() - psi_d));
        g.psi_max = std::max(g.psi_max, std::fabs(sh.psi()));
        g.r_max = std::max(g.r_max, std::fabs(sh.r()));
        g.d_max = std::max(g.d_max, std::fabs(o.rudder_setpoint));
        g.rate_max = std::max(g.rate_max, std::fabs(o.rudder_setpoint - last) / p.dt);
        if (o.saturated) g.clamped_share += 1.0 / 12000.0;
        last = o.rudder_setpoint;
        for (int i = 0; i < 2; ++i) sh.step(0.5 * p.dt, sh.steady_shaft(7.5), d);
    }
    return g;
}
}  // namespace

TEST_CASE("L1 heading: steering-gear rate limit and rudder stops in the loop, course-unstable ship, no circling") {
    dtn_l1_heading_params_t p;
    dtn_l1_heading_default_params(&p);
    p.delta_rate_max = 2.3 * kDeg;  // the gear's, inside D(s)
    for (int ref = 0; ref < 2; ++ref) {
        const GearRun g = run_with_gear(p, ref);
        INFO("reference " << ref << ": max |psi - psi_d| " << g.e_track / kDeg << " deg, max |psi| " << g.psi_max / kDeg
                          << " deg, max |r| " << g.r_max / kDeg << " deg/s, max |delta| " << g.d_max / kDeg << " deg");
        // Measured 4.86 / 2.86 deg (max |psi| 14.95 / 25.16 deg, max |delta|
        // 29.5 / 23.1 deg in the start-up with zero estimates): the A_m lag of the sinusoid (3.6 deg, as in
        // Figure 7.14) or of the ramp (a 0.2 deg/s ramp through A_m lags by
        // 2 zeta/omega 0.2 = 2.8 deg); 0.6 deg of margin, as in Figure 7.14.
        CHECK(g.e_track <= (ref == 0 ? 5.5 : 3.5) * kDeg);
        // No circling: the heading never goes more than 1 deg past the
        // reference's extreme (15 or 25 deg; measured 14.95, 25.16).
        CHECK(g.psi_max <= (ref == 0 ? 16.0 : 26.0) * kDeg);
        CHECK(g.r_max <= 1.0 * kDeg);  // the reference's own rate is <= 0.35 deg/s
        // The law itself stays within the gear's rate (rounding of the affine
        // clamp: 1e-9 rad/s), so the bridge's limiter after it changes nothing
        // (the law's stops are its output saturation, not tested here).
        CHECK(g.rate_max <= p.delta_rate_max + 1e-9);
    }
    // The cause, shown: the same loop with a law that does not know the gear
    // (its own limit far above 2.3 deg/s, as before the rate limit went into
    // D(s)) winds up against the bridge's limiter and turns the ship in circles
    // (measured: max |psi| 2409 deg within 1200 s).
    dtn_l1_heading_params_t unaware = p;
    unaware.delta_rate_max = 1.0;
    const GearRun u = run_with_gear(unaware, 1);
    CHECK(u.psi_max > 180.0 * kDeg);
}

// Why the bridge steers es_lcm with the PD (7.43) and not with this law (docs/chapter7.md "Not done
// yet"): the SIL's sensor noise (heading 0.1 deg, yaw rate 0.01 deg/s) in the same loop. The
// ship's rudder effect k_n/t_n = 1.24e-3 1/s^2 is small, so the law's disturbance estimate, a
// filtered second derivative of the heading, asks for rudder far faster than the gear gives;
// with the filter input clamped nearly all the time the loop is open and the ship circles.
TEST_CASE(
    "L1 heading: with the SIL's sensor noise the thesis gains circle; with the thesis A_m lower gains are fragile") {
    const SensorNoise sil{0.1 * kDeg, 0.01 * kDeg, 1.0};
    dtn_l1_heading_params_t thesis;
    dtn_l1_heading_default_params(&thesis);
    thesis.delta_rate_max = 2.3 * kDeg;
    const GearRun t = run_with_gear(thesis, 1, sil);
    INFO("thesis gains, SIL noise: max |psi| " << t.psi_max / kDeg << " deg, clamped " << t.clamped_share);
    CHECK(t.psi_max > 180.0 * kDeg);  // measured 3,787 deg within 1200 s
    // The mechanism, not just the outcome: the filter input clamped at the gear in nearly every
    // cycle (measured 99.9 %; half the cycles is already an open loop most of the time).
    CHECK(t.clamped_share > 0.5);
    // Even 1e-3 deg of heading noise alone does it.
    const GearRun tiny = run_with_gear(thesis, 1, SensorNoise{1e-3 * kDeg, 0.0, 1.0});
    INFO("thesis gains, 1e-3 deg heading noise: max |psi| " << tiny.psi_max / kDeg << " deg, clamped "
                                                            << tiny.clamped_share);
    CHECK(tiny.psi_max > 180.0 * kDeg);
    CHECK(tiny.clamped_share > 0.5);  // measured 95.8 %
    // With the thesis' A_m (0.1 rad/s), the quietest gains of a search over k 100-2500, Gamma
    // 0.01-100, Q and a kinematic heading filter: k = 250 (C(s) at 0.31 rad/s), Gamma = 1, the
    // rudder effect bounded away from 0. (The bridge's design also slows A_m: the next test.)
    dtn_l1_heading_params_t quiet = thesis;
    quiet.k = 250.0;
    quiet.gamma = 1.0;
    quiet.omega_min = 3.0e-4;
    quiet.omega0 = 3.0e-4;
    const GearRun q = run_with_gear(quiet, 1, sil);
    INFO("k = 250, Gamma = 1: max |psi - psi_d| " << q.e_track / kDeg << " deg, max |psi| " << q.psi_max / kDeg
                                                  << " deg, clamped " << q.clamped_share);
    CHECK(q.psi_max <= 26.0 * kDeg);  // follows the 25 deg turn (measured 25.56 deg, tracking 3.2 deg)
    CHECK(q.clamped_share < 0.1);     // a closed loop: clamped in 3.2 % of the cycles
    // ... but (7.74) fails for it (||G|| L = 7.5 at the Table 7.1 values, tools/l1_norm_check.py
    // --k-hd 250), and half the rudder effect, the kind of error it should adapt to, circles.
    const GearRun weak = run_with_gear(quiet, 1, SensorNoise{sil.sigma_psi, sil.sigma_r, 0.5});
    INFO("k = 250, Gamma = 1, half the rudder effect: max |psi| " << weak.psi_max / kDeg << " deg, clamped "
                                                                  << weak.clamped_share);
    CHECK(weak.psi_max > 180.0 * kDeg);  // measured 5,604 deg
    CHECK(weak.clamped_share > 0.5);     // measured 91.2 %
}

// The bridge's design (dtn_bridge_default_params, its rudder-effect bounds from the Nomoto model
// by dtn_bridge_derive_params) in the same loop with the SIL's noise: what an adaptive law is for,
// the rudder effect off by a factor of 2 either way, and 2 x the noise.
TEST_CASE("L1 heading: the bridge's design holds the course under the SIL's sensor noise") {
    dtn_bridge_params_t bp;
    dtn_bridge_default_params(&bp);
    bp.detuning = DTN_DETUNING_ES_LCM;
    dtn_bridge_derive_params(&bp);
    const dtn_l1_heading_params_t& p = bp.l1_heading;
    REQUIRE(p.delta_rate_max == Approx(2.3 * kDeg));                 // the gear's, from the bridge
    REQUIRE(p.omega_min == Approx(0.25 * 1.2401e-3).epsilon(1e-3));  // 1/4 of k_n/t_n of Table 7.1
    for (const SensorNoise n : {SensorNoise{0.1 * kDeg, 0.01 * kDeg, 1.0}, SensorNoise{0.1 * kDeg, 0.01 * kDeg, 0.5},
                                SensorNoise{0.1 * kDeg, 0.01 * kDeg, 2.0}, SensorNoise{0.2 * kDeg, 0.02 * kDeg, 1.0}}) {
        const GearRun g = run_with_gear(p, 1, n);
        INFO("noise " << n.sigma_psi / kDeg << " deg, rudder effect x" << n.rudder_effect << ": max |psi - psi_d| "
                      << g.e_track / kDeg << " deg, max |psi| " << g.psi_max / kDeg << " deg, clamped "
                      << g.clamped_share);
        // The 25 deg turn at 0.2 deg/s: A_m (0.05 rad/s, zeta 0.9) lags a ramp by
        // 2 zeta / omega_m x 0.2 deg/s = 7.2 deg while it turns, then settles.
        CHECK(g.e_track <= 8.0 * kDeg);
        CHECK(g.psi_max <= 26.0 * kDeg);  // no circling: at most 1 deg past the reference
        // A closed loop: the filter input clamped in 5.6-20.4 % of the cycles (measured; 20 % with
        // twice the noise), where the circling runs above are at 91-99.9 %: half separates them.
        CHECK(g.clamped_share < 0.5);
        CHECK(g.rate_max <= p.delta_rate_max + 1e-9);
    }
}

TEST_CASE("L1: non-finite input rejected, finite input gives finite output") {
    dtn_l1_speed_params_t sp;
    dtn_l1_speed_default_params(&sp);
    dtn_l1_speed_state_t ss;
    REQUIRE(dtn_l1_speed_init(&ss, &sp) == DTN_OK);
    dtn_l1_speed_output_t so{};
    REQUIRE(dtn_l1_speed_step(&ss, &sp, 7.0, 7.0, 2.0, &so) == DTN_OK);
    const double n_last = so.shaft_speed_setpoint;
    CHECK(dtn_l1_speed_step(&ss, &sp, NAN, 7.0, 2.0, &so) == DTN_ERR_INPUT);
    CHECK(dtn_l1_speed_step(&ss, &sp, 7.0, INFINITY, 2.0, &so) == DTN_ERR_INPUT);
    CHECK(dtn_l1_speed_step(&ss, &sp, 7.0, 7.0, NAN, &so) == DTN_ERR_INPUT);  // shaft feedback on
    CHECK(so.shaft_speed_setpoint == n_last);
    for (double v : {-1e300, 0.0, 1e300}) {
        REQUIRE(dtn_l1_speed_step(&ss, &sp, v, -v, v, &so) == DTN_OK);
        CHECK(std::isfinite(so.shaft_speed_setpoint));
        CHECK(std::isfinite(so.thrust_demand));
        CHECK(std::isfinite(so.u_hat));
    }
    dtn_l1_heading_params_t hp;
    dtn_l1_heading_default_params(&hp);
    dtn_l1_heading_state_t hs;
    REQUIRE(dtn_l1_heading_init(&hs, &hp) == DTN_OK);
    dtn_l1_heading_output_t ho{};
    REQUIRE(dtn_l1_heading_step(&hs, &hp, 0.1, 0.0, 0.0, 0.0, &ho) == DTN_OK);
    const double d_last = ho.rudder_setpoint;
    CHECK(dtn_l1_heading_step(&hs, &hp, NAN, 0.0, 0.0, 0.0, &ho) == DTN_ERR_INPUT);
    CHECK(ho.rudder_setpoint == d_last);
    CHECK(dtn_l1_heading_step(&hs, &hp, 0.0, 0.0, INFINITY, 0.0, &ho) == DTN_ERR_INPUT);
    for (double v : {-1e300, 0.0, 1e300}) {
        for (int k = 0; k < 100; ++k) {
            REQUIRE(dtn_l1_heading_step(&hs, &hp, v, -v, v, v, &ho) == DTN_OK);
        }
        CHECK(std::isfinite(ho.rudder_setpoint));
        CHECK(std::fabs(ho.rudder_setpoint) <= hp.delta_max);
        CHECK(std::isfinite(ho.psi_hat));
        CHECK(std::isfinite(ho.sigma_hat));
    }
}
