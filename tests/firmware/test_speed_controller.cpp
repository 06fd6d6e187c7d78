// Feedback-linearising speed controller (7.41)-(7.42) with the propeller
// inversion (7.51)-(7.52) (firmware/src/control/speed_controller.c).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "detune/speed_controller.h"
#include "fw_test_util.hpp"

namespace {

// Independent plant: the surge model (7.1) with the ITTC damping of Table 7.1
// and the propeller (7.51)-(7.53) of Section 7.5.2, written from the thesis.
struct Surge {
    double m_tot = 7.6654e7 + 7.746e6;
    double rho = 1025.0, S = 11800.0, kf = 0.1, lpp = 281.0, nu = 1.519e-6;
    double tp = 0.1, wf = 0.1, D = 8.0, a1 = 0.4243, a2 = -0.9435, Tn = 20.0;

    double xuu(double u) const {
        const double rn = std::max(std::fabs(u) * lpp / nu, 1e6);
        const double l = std::log10(rn) - 2.0;
        return -0.5 * rho * S * (1.0 + kf) * 0.075 / (l * l);
    }
    double thrust(double n, double u) const {
        const double tnn = rho * std::pow(D, 4) * a1, tnv = rho * std::pow(D, 3) * a2;
        return (1.0 - tp) * (tnn * std::fabs(n) * n + tnv * std::fabs(n) * (1.0 - wf) * u);
    }
    // x = [u, n]
    void deriv(const double (&x)[2], double (&dx)[2], double n_d) const {
        dx[0] = (thrust(x[1], x[0]) + xuu(x[0]) * std::fabs(x[0]) * x[0]) / m_tot;
        dx[1] = (n_d - x[1]) / Tn;
    }
};

struct Fixture {
    dtn_speed_controller_params_t p;
    dtn_speed_controller_state_t s;
    Fixture() {
        dtn_speed_controller_default_params(&p);
        REQUIRE(dtn_speed_controller_init(&s, &p) == DTN_OK);
    }
};

}  // namespace

TEST_CASE("speed controller: init rejects bad params") {
    Fixture f;
    auto code = [&](auto mutate) {
        dtn_speed_controller_params_t q = f.p;
        mutate(q);
        return dtn_speed_controller_init(&f.s, &q);
    };
    CHECK(dtn_speed_controller_init(nullptr, &f.p) == DTN_ERR_NULL);
    CHECK(code([](auto& q) { q.dt = 0.0; }) == DTN_ERR_DT);
    CHECK(code([](auto& q) { q.ship.alpha1 = NAN; }) == DTN_ERR_NOT_FINITE);
    CHECK(code([](auto& q) { q.ship.added_mass = 1e8; }) == DTN_ERR_RANGE);  // m - a11 < 0
    CHECK(code([](auto& q) { q.ship.alpha2 = 0.5; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.ship.thrust_deduction = 1.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.n_min = -1.0; }) == DTN_ERR_RANGE);  // ahead only
    CHECK(code([](auto& q) { q.n_min = 3.0; }) == DTN_ERR_ORDER);
    CHECK(code([](auto& q) { q.u_d_min = 13.0; }) == DTN_ERR_ORDER);
    CHECK(code([](auto& q) { q.ship.reynolds_min = 10.0; }) == DTN_ERR_RANGE);  // log10 Rn - 2 < 0
    // k_up T = 0.1 * 20 = 2 > 1: loop damping 1/(2 sqrt 2) = 0.35 < 0.5.
    CHECK(code([](auto& q) { q.k_up = 0.1; }) == DTN_ERR_TIME_SCALE);
    CHECK(code([](auto& q) { q.k_up = 0.05; }) == DTN_OK);  // k T = 1, damping 0.5
}

TEST_CASE("speed controller: ITTC damping and steady-state shaft speed at 7.44 m/s") {
    Fixture f;
    Surge plant;
    // x_|u|u(7.44): Rn = 1.376e9, (log10 Rn - 2)^2 = 50.96, 0.5*1025*11800*1.1*0.075/50.96 = 9790.
    CHECK(dtn_ship_model_quadratic_damping(&f.p.ship, 7.44) == Approx(plant.xuu(7.44)).epsilon(1e-12));
    CHECK(dtn_ship_model_quadratic_damping(&f.p.ship, 7.44) == Approx(-9790.0).epsilon(1e-3));
    // Rn floor: at u = 0 the value is the one at Rn = 1e6, finite.
    CHECK(dtn_ship_model_quadratic_damping(&f.p.ship, 0.0) == Approx(plant.xuu(0.0)).epsilon(1e-12));
    const double n_ss = dtn_speed_controller_steady_shaft_speed(&f.p, 7.44);
    // Thrust at n_ss balances the drag -x_|u|u u^2 = 5.42e5 N to rounding.
    CHECK(plant.thrust(n_ss, 7.44) == Approx(-plant.xuu(7.44) * 7.44 * 7.44).epsilon(1e-10));
    // By hand: n* = 0.9306, tau/((1-t_p) T_nn) = 0.338, n = n* + sqrt(n*^2 + 0.338) = 2.028 rps.
    CHECK(n_ss == Approx(2.028).epsilon(2e-3));
}

TEST_CASE("speed controller: thrust inversion round trip") {
    Fixture f;
    Surge plant;
    for (double u : {0.0, 2.0, 5.14, 7.44, 11.0}) {
        for (double tau : {-1e5, 0.0, 1e5, 5.4e5, 1.5e6, 3e6}) {
            double n = -1.0;
            const bool below = dtn_ship_model_shaft_speed_for_thrust(&f.p.ship, tau, u, &n);
            // Minimum thrust for n >= 0 is at n* = -T_nv v_a / (2 T_nn).
            const double tnn = 1025.0 * 4096.0 * 0.4243, tnv = 1025.0 * 512.0 * -0.9435;
            const double n_star = -tnv * 0.9 * u / (2.0 * tnn);
            const double tau_min = plant.thrust(n_star, u);
            if (tau >= tau_min) {
                CHECK_FALSE(below);
                CHECK(n >= n_star - 1e-12);
                // Quadratic formula: rounding ~1e-16 relative on n, amplified
                // near the vertex; 1e-6 of |tau| + 1e-3 N is generous.
                CHECK(plant.thrust(n, u) == Approx(tau).margin(1e-6 * std::fabs(tau) + 1e-3));
            } else {
                CHECK(below);
                CHECK(n == Approx(n_star).margin(1e-12));
            }
            CHECK(dtn_ship_model_effective_thrust(&f.p.ship, n, u) ==
                  Approx(plant.thrust(n, u)).epsilon(1e-12).margin(1e-6));
        }
    }
}

TEST_CASE("speed controller: closed loop with the surge model and a 20 s shaft lag") {
    Fixture f;
    Surge plant;
    const double dt = f.p.dt, u0 = 7.44;
    const double n0 = dtn_speed_controller_steady_shaft_speed(&f.p, u0);
    dtn_speed_controller_reset(&f.s, u0, n0);
    double x[2] = {u0, n0};
    dtn_speed_controller_output_t out{};

    SECTION("step of the set-point to 5.14 m/s: rate limited, converges") {
        double u_min = u0, max_rate = 0.0, prev_sp = u0;
        for (int k = 0; k < 12000; ++k) {  // 1200 s
            REQUIRE(dtn_speed_controller_step(&f.s, &f.p, 5.14, x[0], &out) == DTN_OK);
            max_rate = std::max(max_rate, std::fabs(out.speed_setpoint - prev_sp) / dt);
            prev_sp = out.speed_setpoint;
            REQUIRE(out.shaft_speed_setpoint >= f.p.n_min);
            REQUIRE(out.shaft_speed_setpoint <= f.p.n_max);
            for (int i = 0; i < 10; ++i) {  // plant RK4 at dt/10, n_d held (ZOH)
                fwtest::rk4(x, dt / 10.0, [&](const double(&xx)[2], double(&dx)[2]) {
                    plant.deriv(xx, dx, out.shaft_speed_setpoint);
                });
            }
            u_min = std::min(u_min, x[0]);
        }
        CHECK(max_rate <= f.p.u_dot_max * (1.0 + 1e-9));  // exact limiter
        // With u' = 0 the FL law is exact in steady state, so the error -> 0;
        // after 1200 s (decay e^(-t/(2 T)) = e^-30) only rounding remains.
        CHECK(x[0] == Approx(5.14).margin(1e-4));
        CHECK(out.shaft_speed_setpoint == Approx(dtn_speed_controller_steady_shaft_speed(&f.p, 5.14)).margin(1e-4));
        // The set-point falls at 0.02 m/s^2, more than the propeller can brake
        // (the minimum thrust at n* plus the drag give ~0.017 m/s^2 at 7.44 m/s),
        // so the demand is clipped for a while and the ship lags by up to
        // ~0.6 m/s; with no integrator to wind up, the well-damped loop
        // (zeta 0.79) then settles with an undershoot of a few mm (observed 6 mm).
        CHECK(u_min >= 5.14 - 0.02);
    }

    SECTION("Chapter 6 ramp 0.008 m/s^2: lag matches the linear theory") {
        // u_d ramps down at a = 0.008 m/s^2 for 288 s. With feed-forward, the
        // shaft lag T = 20 s makes the error e = u - u_d obey
        //   T e'' + e' + k e = -T a'(t)  =>  e(t) = -a T h(t) after the ramp start,
        // h the impulse response of 1/(T s^2 + s + k): with k = 0.02,
        // sigma = 1/(2T) = 0.025, w_d = sqrt(k/T - sigma^2) = 0.01936,
        // max h = e^(-sigma t*) sin(w_d t*) / (T w_d) = 0.675 at t* = 34 s,
        // so the ship lags the set-point by up to a T 0.675 = 0.108 m/s.
        const double a = 0.008;
        double max_lag = 0.0, min_lag = 0.0, ud = u0;
        for (int k = 0; k < 6000; ++k) {
            const double t = k * dt;
            ud = (t < 288.0) ? u0 - a * t : u0 - a * 288.0;
            REQUIRE(dtn_speed_controller_step(&f.s, &f.p, ud, x[0], &out) == DTN_OK);
            for (int i = 0; i < 10; ++i) {
                fwtest::rk4(x, dt / 10.0, [&](const double(&xx)[2], double(&dx)[2]) {
                    plant.deriv(xx, dx, out.shaft_speed_setpoint);
                });
            }
            max_lag = std::max(max_lag, x[0] - out.speed_setpoint);
            min_lag = std::min(min_lag, x[0] - out.speed_setpoint);
        }
        // The linearisation of thrust in n and the drag change over the ramp
        // (7.44 -> 5.14 m/s) are not in the theory: 25 % tolerance (observed +17 %).
        CHECK(max_lag == Approx(0.108).epsilon(0.25));
        // When the ramp stops, a' is the opposite impulse: the ship undershoots
        // the final speed by the same a T max(h) = 0.108 m/s.
        CHECK(-min_lag == Approx(0.108).epsilon(0.25));
        CHECK(x[0] == Approx(u0 - a * 288.0).margin(1e-3));
    }
}

TEST_CASE("speed controller: non-finite inputs are rejected and huge ones give finite set-points") {
    Fixture f;
    dtn_speed_controller_reset(&f.s, 7.44, 2.0);
    dtn_speed_controller_output_t out{};
    REQUIRE(dtn_speed_controller_step(&f.s, &f.p, 7.44, 7.44, &out) == DTN_OK);
    const double n = out.shaft_speed_setpoint;
    CHECK(dtn_speed_controller_step(&f.s, &f.p, NAN, 7.44, &out) == DTN_ERR_INPUT);
    CHECK(out.shaft_speed_setpoint == n);
    CHECK(dtn_speed_controller_step(&f.s, &f.p, 7.44, INFINITY, &out) == DTN_ERR_INPUT);
    CHECK(out.shaft_speed_setpoint == n);
    for (double v : {1.7e308, -1.7e308, 1e-310, -5.0, 1e9}) {
        REQUIRE(dtn_speed_controller_step(&f.s, &f.p, v, v, &out) == DTN_OK);
        CHECK(std::isfinite(out.thrust_demand));
        CHECK(out.shaft_speed_setpoint >= f.p.n_min);
        CHECK(out.shaft_speed_setpoint <= f.p.n_max);
        CHECK(out.speed_setpoint >= f.p.u_d_min);
        CHECK(out.speed_setpoint <= f.p.u_d_max);
    }
}

TEST_CASE("speed controller: the integral winds up only while the shaft can follow (anti-windup)") {
    Fixture f;
    f.p.k_ui = 1e-4;  // the PI zero at k_ui / k_up = 0.005 rad/s, a sixth of the loop's 0.032 rad/s
    const double n0 = dtn_speed_controller_steady_shaft_speed(&f.p, 7.44);
    dtn_speed_controller_output_t out{};
    SECTION("shaft free: z = integral of (u - u_d) = -0.1 m/s x 100 s") {
        REQUIRE(dtn_speed_controller_init(&f.s, &f.p) == DTN_OK);
        dtn_speed_controller_reset(&f.s, 7.44, n0);
        for (int k = 0; k < 1000; ++k) {
            REQUIRE(dtn_speed_controller_step(&f.s, &f.p, 7.44, 7.34, &out) == DTN_OK);
        }
        // The first steps meet the shaft rate limit (0.005 rev/s per step, the P term asks
        // 0.05 rev/s more) and hold: at most 20 of the 1000 steps, 0.2 m.
        CHECK(f.s.integral <= -9.8);
        CHECK(f.s.integral >= -10.0 - 1e-9);
        // The step's thrust uses z before its own integration (0.1 m/s x 0.1 s later).
        CHECK(out.integral_thrust == Approx(8.44e7 * 1e-4 * -(f.s.integral + 0.01)).epsilon(1e-9));
    }
    SECTION("shaft at n_max: the integral stays at 0 however long the ship is slow") {
        f.p.n_max = 1.5;  // below the 2.03 rev/s that 7.44 m/s needs
        REQUIRE(dtn_speed_controller_init(&f.s, &f.p) == DTN_OK);
        dtn_speed_controller_reset(&f.s, 7.44, 1.5);
        for (int k = 0; k < 10000; ++k) {  // 1000 s
            REQUIRE(dtn_speed_controller_step(&f.s, &f.p, 7.44, 5.0, &out) == DTN_OK);
        }
        CHECK(out.shaft_speed_setpoint == 1.5);
        CHECK(f.s.integral == 0.0);
        // Once the ship is faster than the set-point the integral may work again (downwards).
        REQUIRE(dtn_speed_controller_step(&f.s, &f.p, 7.44, 7.54, &out) == DTN_OK);
        CHECK(f.s.integral == Approx(0.1 * 0.1).epsilon(1e-12));
    }
    SECTION("the integral's thrust is bounded by integral_thrust_max") {
        f.p.integral_thrust_max = 1e5;  // z_max = 1e5 / (8.44e7 * 1e-4) = 11.85 m
        REQUIRE(dtn_speed_controller_init(&f.s, &f.p) == DTN_OK);
        dtn_speed_controller_reset(&f.s, 7.44, n0);
        for (int k = 0; k < 3000; ++k) {
            REQUIRE(dtn_speed_controller_step(&f.s, &f.p, 7.44, 7.34, &out) == DTN_OK);
        }
        CHECK(f.s.integral == Approx(-1e5 / (8.44e7 * 1e-4)).epsilon(1e-12));
    }
    SECTION("k_ui T_p,n >= k_up (T s^3 + s^2 + k_up s + k_ui unstable) is refused") {
        f.p.k_ui = 1e-3;  // 1e-3 x 20 s = 0.02 = k_up
        CHECK(dtn_speed_controller_init(&f.s, &f.p) == DTN_ERR_TIME_SCALE);
        f.p.k_ui = -1e-4;
        CHECK(dtn_speed_controller_init(&f.s, &f.p) == DTN_ERR_RANGE);
    }
}
