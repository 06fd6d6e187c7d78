// Nonlinear MPC detuning, thesis Section 7.3 (firmware/src/control/mpc.c
// around the CasADi-generated solver of tools/mpc_codegen.py).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include "detune/amplitude_detector.h"
#include "detune/mpc.h"
#include "detune/speed_controller.h"
#include "ship3dof.hpp"

using ship3::kDeg;

namespace {

struct MpcRun {
    double t_act = -1.0, phi_late = 0.0, ratio_late = 0.0, ratio_min = 10.0, psi_max = 0.0, u_min = 100.0;
    double tau_lo = 1e30, tau_hi = -1e30, delta_max = 0.0, dtau_max = 0.0, ddelta_max = 0.0;
    double n_lo = 1e9, n_hi = -1e9, u_end = 0.0, psi_end = 0.0;
    int solves = 0, failures = 0, stale = 0;
};

MpcRun run_mpc(double duration, bool verbose) {
    ship3::Ship sh;
    sh.x[0] = 7.5;
    sh.x[1] = sh.steady_shaft(7.5);
    sh.yaw_disturbance = [](double t) { return 2e-5 * std::sin(0.1 * t); };
    const dtn_sea_t sea{sh.P.omega0, sh.P.g, sh.P.beta};
    dtn_mpc_params_t p;
    dtn_mpc_default_params(&p);
    auto s = std::make_unique<dtn_mpc_state_t>();
    REQUIRE(dtn_mpc_init(s.get(), &p) == DTN_OK);
    // Before activation: the nominal controllers hold 7.5 m/s and psi = 0.
    dtn_speed_controller_params_t sp;
    dtn_speed_controller_default_params(&sp);
    sp.n_max = 2.5;
    dtn_speed_controller_state_t sc;
    REQUIRE(dtn_speed_controller_init(&sc, &sp) == DTN_OK);
    dtn_speed_controller_reset(&sc, 7.5, sh.x[1]);
    dtn_amplitude_detector_params_t dp;
    dtn_amplitude_detector_default_params(&dp);
    dtn_amplitude_detector_state_t ad;
    REQUIRE(dtn_amplitude_detector_init(&ad, &dp) == DTN_OK);
    MpcRun R;
    bool active = false;
    const double dt = 0.1, omega_e0 = sh.omega_e();
    double n_d = sh.x[1], delta_d = 0.0, tau_prev = 0.0, delta_prev = 0.0;
    for (int k = 0; k < static_cast<int>(duration / dt); ++k) {
        const double t = k * dt;
        const double A = dtn_amplitude_detector_step(&ad, &dp, sh.phi(), nullptr);
        const double thrust = sh.P.thrust(sh.x[1], sh.u());  // from the shaft "tachometer"
        if (!active && A > 3.0 * kDeg) {
            active = true;
            R.t_act = t;
            dtn_mpc_reset(s.get(), &p, 0.0, omega_e0, thrust, sh.x[6]);
            tau_prev = thrust;
            delta_prev = sh.x[6];
        }
        if (active) {
            dtn_mpc_output_t o;
            REQUIRE(dtn_mpc_step(s.get(), &p, &sea, sh.u(), sh.psi(), sh.r(), thrust, sh.x[6], &o) == DTN_OK);
            if (o.solved) {
                ++R.solves;
                R.failures += o.solve_failed ? 1 : 0;
                if (verbose && o.solve_failed)
                    std::printf("  fail at %g: violation %g at %d (psi %g u %g)\n", t, o.violation, o.violation_index,
                                sh.psi() / kDeg, sh.u());
                R.stale += o.plan_stale ? 1 : 0;
                R.dtau_max = std::max(R.dtau_max, std::fabs(o.thrust_setpoint - tau_prev));
                R.ddelta_max = std::max(R.ddelta_max, std::fabs(o.rudder_setpoint - delta_prev));
                tau_prev = o.thrust_setpoint;
                delta_prev = o.rudder_setpoint;
            }
            R.tau_lo = std::min(R.tau_lo, o.thrust_setpoint);
            R.tau_hi = std::max(R.tau_hi, o.thrust_setpoint);
            R.delta_max = std::max(R.delta_max, std::fabs(o.rudder_setpoint));
            // The bridge's thrust -> shaft inversion (7.51), ahead only.
            double n = 0.0;
            dtn_ship_model_shaft_speed_for_thrust(&sp.ship, o.thrust_setpoint, sh.u(), &n);
            n_d = std::clamp(n, 0.0, 2.5);
            delta_d = o.rudder_setpoint;
            if (verbose && k % 200 == 0)
                std::printf(
                    "t=%5.0f phi=%6.2f A=%5.2f u=%5.2f psi=%6.2f r=%7.4f ratio=%5.3f tau=%8.0f n=%4.2f d=%6.2f J=%7.3f "
                    "age=%d fail=%d\n",
                    t, sh.phi() / kDeg, A / kDeg, sh.u(), sh.psi() / kDeg, sh.r() / kDeg,
                    sh.omega_e() / sh.P.omega_phi(), o.thrust_setpoint, n_d, delta_d / kDeg, o.cost, o.plan_age,
                    R.failures);
        } else {
            dtn_speed_controller_output_t so;
            dtn_speed_controller_step(&sc, &sp, 7.5, sh.u(), &so);
            n_d = so.shaft_speed_setpoint;
            delta_d = 0.0;
        }
        R.n_lo = std::min(R.n_lo, n_d);
        R.n_hi = std::max(R.n_hi, n_d);
        R.psi_max = std::max(R.psi_max, std::fabs(sh.psi()));
        R.u_min = std::min(R.u_min, sh.u());
        R.ratio_min = std::min(R.ratio_min, sh.omega_e() / sh.P.omega_phi());
        if (active && t > R.t_act + 600.0) {
            R.phi_late = std::max(R.phi_late, std::fabs(sh.phi()));
            R.ratio_late = std::max(R.ratio_late, sh.omega_e() / sh.P.omega_phi());
        }
        for (int i = 0; i < 2; ++i) sh.step(0.5 * dt, n_d, delta_d);
    }
    R.u_end = sh.u();
    R.psi_end = sh.psi();
    return R;
}

}  // namespace

TEST_CASE("MPC: init checks, generation-time horizons") {
    dtn_mpc_params_t p;
    dtn_mpc_default_params(&p);
    auto s = std::make_unique<dtn_mpc_state_t>();
    REQUIRE(dtn_mpc_init(s.get(), &p) == DTN_OK);
    CHECK(s->decimation == static_cast<int32_t>(std::lround(DTN_MPC_TS / 0.1)));
    auto code = [&](auto mutate) {
        dtn_mpc_params_t q = p;
        mutate(q);
        return dtn_mpc_init(s.get(), &q);
    };
    CHECK(dtn_mpc_init(nullptr, &p) == DTN_ERR_NULL);
    CHECK(code([](auto& q) { q.horizon = DTN_MPC_N + 1; }) == DTN_ERR_RANGE);  // not the compiled N
    CHECK(code([](auto& q) { q.control_horizon = DTN_MPC_M + 1; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.sample_time = 2.0 * DTN_MPC_TS; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.dt = 0.07; }) == DTN_ERR_DT);  // Ts / dt not an integer
    CHECK(code([](auto& q) { q.dt = 0.0; }) == DTN_ERR_DT);
    CHECK(code([](auto& q) { q.tau_min = 4e6; }) == DTN_ERR_ORDER);
    CHECK(code([](auto& q) { q.rho_r = NAN; }) == DTN_ERR_NOT_FINITE);
    CHECK(code([](auto& q) { q.cost.c2 = -1.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.dtau_max = 0.0; }) == DTN_ERR_RANGE);
}

TEST_CASE("MPC: closed loop with the 3-DOF ship moves omega_e away from 2 omega_phi") {
    // Section 7.3.5: u0 = 7.5 m/s, psi0 = 0, head seas, activation at 3 deg;
    // the MPC commands the effective thrust (inverted to the shaft speed by
    // (7.51)) and the rudder; the ship has the 20 s shaft lag and the 5 s
    // rudder servo, and a small yaw disturbance.
    const MpcRun R = run_mpc(1000.0, std::getenv("MPC_VERBOSE") != nullptr);
    dtn_mpc_params_t p;
    dtn_mpc_default_params(&p);
    REQUIRE(R.t_act > 0.0);
    CHECK(R.t_act < 120.0);
    CHECK(R.phi_late < 2.0 * kDeg);  // roll below 2 deg from 600 s after activation on
    CHECK(R.ratio_late < 1.785);     // out of the band (lower edge, Floquet of (7.4))
    // It settles near the minimum of (7.20) over the reachable set (ratio 1.72, the ES cost's).
    CHECK(R.ratio_late > 1.70);
    // Constraints: thrust (7.26), moves (7.27) exactly (clamped plan values);
    // speed (7.25) within the model error of the prediction; heading within
    // the 30 deg bound plus the ship's overshoot of its prediction (1 deg).
    CHECK(R.tau_lo >= p.tau_min);
    CHECK(R.tau_hi <= p.tau_max);
    CHECK(R.delta_max <= p.delta_max);
    CHECK(R.dtau_max <= p.dtau_max * (1.0 + 1e-6));
    CHECK(R.ddelta_max <= p.ddelta_max * (1.0 + 1e-6));
    CHECK(R.u_min >= p.u_min - 0.1);
    CHECK(R.psi_max <= p.psi_dev_max + 1.0 * kDeg);
    CHECK(R.n_lo >= 0.0);
    CHECK(R.n_hi <= 2.5);
    // Real-time iterations from a shifted warm start: most solves are accepted
    // (measured 3 of 78 rejected; the rejected ones fall back on the plan).
    CHECK(R.solves > 60);
    CHECK(R.failures <= R.solves / 5);
}

TEST_CASE("MPC: a rejected solve keeps the previous plan, then holds the input") {
    ship3::Ship sh;
    sh.x[0] = 7.5;
    sh.x[1] = sh.steady_shaft(7.5);
    const dtn_sea_t sea{sh.P.omega0, sh.P.g, sh.P.beta};
    dtn_mpc_params_t p;
    dtn_mpc_default_params(&p);
    auto s = std::make_unique<dtn_mpc_state_t>();
    REQUIRE(dtn_mpc_init(s.get(), &p) == DTN_OK);
    const double thrust = sh.P.thrust(sh.x[1], 7.5);
    dtn_mpc_reset(s.get(), &p, 0.0, sh.omega_e(), thrust, 0.0);
    dtn_mpc_output_t o;
    REQUIRE(dtn_mpc_step(s.get(), &p, &sea, 7.5, 0.01, 0.0, thrust, 0.0, &o) == DTN_OK);
    REQUIRE(o.solved);
    REQUIRE_FALSE(o.solve_failed);
    double plan[DTN_MPC_NW];
    for (int i = 0; i < DTN_MPC_NW; ++i) plan[i] = s->z[i];
    // Between solves the set-points are held.
    for (int k = 1; k < s->decimation; ++k) {
        REQUIRE(dtn_mpc_step(s.get(), &p, &sea, 7.5, 0.01, 0.0, thrust, 0.0, &o) == DTN_OK);
        CHECK_FALSE(o.solved);
        CHECK(o.thrust_setpoint == Approx(plan[0] * 1e6).epsilon(1e-12));
    }
    // An impossible acceptance tolerance rejects every solve: the plan's
    // next moves are used, shifted, until they run out after M samples.
    dtn_mpc_params_t strict = p;
    strict.feas_tol = 1e-300;
    for (int j = 1; j <= DTN_MPC_M + 1; ++j) {
        for (int k = 0; k < s->decimation; ++k) {
            REQUIRE(dtn_mpc_step(s.get(), &strict, &sea, 7.5, 0.01, 0.0, thrust, 0.0, &o) == DTN_OK);
            if (k == 0) {
                REQUIRE(o.solved);
                CHECK(o.solve_failed);
            }
        }
        if (j < DTN_MPC_M) {
            CHECK(o.plan_stale);
            CHECK(o.plan_age == j);
            CHECK(o.thrust_setpoint == Approx(plan[2 * j] * 1e6).epsilon(1e-9));
            CHECK(o.rudder_setpoint == Approx(plan[2 * j + 1]).margin(1e-12));
        } else {
            CHECK(o.no_plan);  // used up: the last input in force is held
        }
    }
    const double held = o.thrust_setpoint;
    REQUIRE(dtn_mpc_step(s.get(), &strict, &sea, 7.5, 0.01, 0.0, thrust, 0.0, &o) == DTN_OK);
    CHECK(o.thrust_setpoint == held);
    // Back to the normal tolerance: the next solve is accepted again.
    for (int k = 0; k < s->decimation; ++k) {
        REQUIRE(dtn_mpc_step(s.get(), &p, &sea, 7.5, 0.01, 0.0, thrust, 0.0, &o) == DTN_OK);
        if (o.solved) CHECK_FALSE(o.solve_failed);
    }
    CHECK_FALSE(o.no_plan);
}

TEST_CASE("MPC: non-finite input is rejected, extreme finite input gives finite commands") {
    const dtn_sea_t sea{0.4353, 9.81, 3.14159265358979323846};
    dtn_mpc_params_t p;
    dtn_mpc_default_params(&p);
    auto s = std::make_unique<dtn_mpc_state_t>();
    REQUIRE(dtn_mpc_init(s.get(), &p) == DTN_OK);
    dtn_mpc_reset(s.get(), &p, 0.0, 0.58, 5e5, 0.0);
    dtn_mpc_output_t o;
    CHECK(dtn_mpc_step(s.get(), &p, &sea, NAN, 0.0, 0.0, 5e5, 0.0, &o) == DTN_ERR_INPUT);
    CHECK(o.thrust_setpoint == 5e5);
    CHECK_FALSE(o.solved);
    CHECK(dtn_mpc_step(s.get(), &p, &sea, 7.0, 0.0, 0.0, INFINITY, 0.0, &o) == DTN_ERR_INPUT);
    for (double v : {-1e300, 0.0, 1e300}) {
        auto t = std::make_unique<dtn_mpc_state_t>();
        REQUIRE(dtn_mpc_init(t.get(), &p) == DTN_OK);
        REQUIRE(dtn_mpc_step(t.get(), &p, &sea, v, v, v, v, v, &o) == DTN_OK);
        CHECK(std::isfinite(o.thrust_setpoint));
        CHECK(std::isfinite(o.rudder_setpoint));
        CHECK(o.thrust_setpoint >= p.tau_min);
        CHECK(o.thrust_setpoint <= p.tau_max);
        CHECK(std::fabs(o.rudder_setpoint) <= p.delta_max);
    }
}
