// PD heading autopilot (7.43) with a third-order reference model
// (firmware/src/control/heading_controller.c).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "detune/angle.h"
#include "detune/filters.h"
#include "detune/heading_controller.h"
#include "fw_test_util.hpp"

using fwtest::kDeg;
using fwtest::kPi;

namespace {

constexpr double kTn = -160.15, kKn = -0.1986, kTdelta = 5.0;  // Table 7.1, rudder servo (7.54)

// x = [psi, r, delta]: Nomoto (7.6) and the rudder servo (7.54).
void ship(const double (&x)[3], double (&dx)[3], double delta_d) {
    dx[0] = x[1];
    dx[1] = (kKn * x[2] - x[1]) / kTn;
    dx[2] = (delta_d - x[2]) / kTdelta;
}

}  // namespace

TEST_CASE("heading controller: pole placement gains and the (7.44) stability check") {
    dtn_heading_controller_params_t p;
    dtn_heading_controller_default_params(&p);
    // k_p = |t_n| w^2 / |k_n| = 160.15 * 0.0016 / 0.1986 = 1.2903,
    // k_d = (2 zeta w |t_n| + 1) / |k_n| = (11.5308 + 1) / 0.1986 = 63.096 s.
    CHECK(p.k_p == Approx(160.15 * 0.0016 / 0.1986).epsilon(1e-12));
    CHECK(p.k_d == Approx((2.0 * 0.9 * 0.04 * 160.15 + 1.0) / 0.1986).epsilon(1e-12));
    // Closed loop (7.44) divided by t_n has 2 zeta w and w^2 as coefficients.
    CHECK((1.0 + kKn * p.k_d) / kTn == Approx(2.0 * 0.9 * 0.04).epsilon(1e-12));
    CHECK(kKn * p.k_p / kTn == Approx(0.04 * 0.04).epsilon(1e-12));

    dtn_heading_controller_state_t s;
    CHECK(dtn_heading_controller_init(&s, &p) == DTN_OK);
    auto code = [&](auto mutate) {
        dtn_heading_controller_params_t q = p;
        mutate(q);
        return dtn_heading_controller_init(&s, &q);
    };
    // 1/|k_n| = 5.035 s is the stability boundary of the course-unstable ship.
    CHECK(code([](auto& q) { q.k_d = 5.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.k_d = 1.0 / 0.1986; }) == DTN_ERR_RANGE);  // marginal: c1 = 0
    CHECK(code([](auto& q) { q.k_d = 5.1; }) == DTN_OK);
    CHECK(code([](auto& q) { q.k_p = 0.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.k_p = -1.0; }) == DTN_ERR_RANGE);
    // Reference model faster than the 0.04 rad/s loop.
    CHECK(code([](auto& q) { q.omega_ref = 0.05; }) == DTN_ERR_TIME_SCALE);
    CHECK(code([](auto& q) { q.omega_ref = 40.0; }) == DTN_ERR_NYQUIST);
    CHECK(code([](auto& q) { q.delta_max = 2.0; }) == DTN_ERR_RANGE);
    CHECK(code([](auto& q) { q.ship.nomoto_k = NAN; }) == DTN_ERR_NOT_FINITE);
    CHECK(code([](auto& q) { q.dt = -1.0; }) == DTN_ERR_DT);
    CHECK(dtn_heading_controller_init(nullptr, &p) == DTN_ERR_NULL);

    // A course-stable ship (t_n, k_n > 0) places its poles with the same formulas.
    dtn_heading_controller_params_t q = p;
    q.ship.nomoto_t = 50.0;
    q.ship.nomoto_k = 0.1;
    REQUIRE(dtn_heading_controller_place_poles(&q, 0.04, 0.9) == DTN_OK);
    CHECK(q.k_p == Approx(50.0 * 0.0016 / 0.1).epsilon(1e-12));
    CHECK(q.k_d == Approx((2.0 * 0.9 * 0.04 * 50.0 - 1.0) / 0.1).epsilon(1e-12));
    CHECK(dtn_heading_controller_init(&s, &q) == DTN_OK);

    // The 6-DOF DTC hull (docs/chapter7.md "6-DOF"): course-stable, positive rudder turns to port
    // (t_n > 0 > k_n): k_p < 0, and k_d of either sign; init's (7.44) check accepts them.
    dtn_heading_controller_params_t d = p;
    d.ship.nomoto_t = 6.6;
    d.ship.nomoto_k = -0.00288;
    d.omega_ref = 0.01;
    REQUIRE(dtn_heading_controller_place_poles(&d, 0.03, 2.5) == DTN_OK);
    CHECK(d.k_p == Approx(6.6 * 0.0009 / -0.00288).epsilon(1e-12));  // < 0
    CHECK(d.k_d == Approx((2.0 * 2.5 * 0.03 * 6.6 - 1.0) / -0.00288).epsilon(1e-12));
    CHECK(dtn_heading_controller_init(&s, &d) == DTN_OK);
    REQUIRE(dtn_heading_controller_place_poles(&d, 0.04, 0.9) == DTN_OK);  // 2 zeta w t_n < 1: k_d > 0
    CHECK(d.k_d > 0.0);
    CHECK(dtn_heading_controller_init(&s, &d) == DTN_OK);
    CHECK(dtn_heading_controller_place_poles(&d, 0.0, 0.9) == DTN_ERR_RANGE);
    CHECK(dtn_heading_controller_place_poles(&d, 0.04, 0.0) == DTN_ERR_RANGE);
}

TEST_CASE("heading controller: reference model is the exact ZOH of the third-order model") {
    dtn_heading_controller_params_t p;
    dtn_heading_controller_default_params(&p);
    REQUIRE(p.zeta_ref == 1.0);
    dtn_heading_controller_state_t s;
    REQUIRE(dtn_heading_controller_init(&s, &p) == DTN_OK);
    dtn_heading_controller_reset(&s, 0.0);
    const double w = p.omega_ref, a = 10.0 * kDeg;
    dtn_heading_controller_output_t out{};
    double max_err = 0.0, max_err_rate = 0.0;
    for (int k = 0; k < 6000; ++k) {
        REQUIRE(dtn_heading_controller_step(&s, &p, a, 0.0, 0.0, &out) == DTN_OK);
        // zeta = 1: triple pole at -w, step response 1 - e^-x (1 + x + x^2/2), x = w t;
        // its rate a w e^-x x^2 / 2.
        const double x = w * k * p.dt;
        max_err = std::max(max_err, std::fabs(out.psi_r - a * (1.0 - std::exp(-x) * (1.0 + x + 0.5 * x * x))));
        max_err_rate = std::max(max_err_rate, std::fabs(out.psi_r_dot - a * w * std::exp(-x) * 0.5 * x * x));
    }
    // A constant input is reproduced exactly by a ZOH discretisation; the
    // 12-term Taylor exponential is accurate to ~1e-14, times 6000 steps.
    CHECK(max_err <= 1e-10);
    CHECK(max_err_rate <= 1e-12);
}

TEST_CASE("heading controller: 10 deg step with Nomoto ship and 5 s rudder servo") {
    dtn_heading_controller_params_t p;
    dtn_heading_controller_default_params(&p);
    dtn_heading_controller_state_t s;
    REQUIRE(dtn_heading_controller_init(&s, &p) == DTN_OK);
    const double target = 10.0 * kDeg;

    // Firmware in the loop: rudder set-point held over each 0.1 s (ZOH), ship by RK4.
    double x[3] = {0.0, 0.0, 0.0};
    dtn_heading_controller_output_t out{};
    double max_psi = 0.0, max_rudder = 0.0, t90 = -1.0;
    for (int k = 0; k < 12000; ++k) {  // 1200 s
        REQUIRE(dtn_heading_controller_step(&s, &p, target, x[0], x[1], &out) == DTN_OK);
        for (int i = 0; i < 10; ++i) {
            fwtest::rk4(x, p.dt / 10.0,
                        [&](const double(&xx)[3], double(&dx)[3]) { ship(xx, dx, out.rudder_setpoint); });
        }
        max_psi = std::max(max_psi, x[0]);
        max_rudder = std::max(max_rudder, std::fabs(out.rudder_setpoint));
        if (t90 < 0.0 && x[0] >= 0.9 * target) {
            t90 = (k + 1) * p.dt;
        }
    }

    // The same loop in continuous time (reference model, yaw-rate low-pass, PD and
    // ship), RK4 at 0.01 s. z = [x_lp, psi_r, psi_r', psi, r, delta, r_filtered]
    double z[7] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    const double w = p.omega_ref, zr = p.zeta_ref;
    double max_psi_c = 0.0, t90_c = -1.0;
    for (int k = 0; k < 120000; ++k) {
        fwtest::rk4(z, 0.01, [&](const double(&q)[7], double(&dq)[7]) {
            const double delta_d = -p.k_p * (q[3] - q[1]) - p.k_d * (q[6] - q[2]);
            dq[6] = p.yaw_rate_cutoff * (q[4] - q[6]);
            dq[0] = w * (target - q[0]);
            dq[1] = q[2];
            dq[2] = w * w * (q[0] - q[1]) - 2.0 * zr * w * q[2];
            const double xs[3] = {q[3], q[4], q[5]};
            double dxs[3];
            ship(xs, dxs, delta_d);
            dq[3] = dxs[0];
            dq[4] = dxs[1];
            dq[5] = dxs[2];
        });
        max_psi_c = std::max(max_psi_c, z[3]);
        if (t90_c < 0.0 && z[3] >= 0.9 * target) {
            t90_c = (k + 1) * 0.01;
        }
    }
    const double overshoot = (max_psi - target) / target;
    const double overshoot_c = (max_psi_c - target) / target;
    // What we expect: the reference model is critically damped (no overshoot
    // of psi_r) and slower (0.03 rad/s) than the zeta = 0.9, 0.04 rad/s loop,
    // so the ship follows psi_r with a small lag and only a trace of
    // overshoot, which the rudder-servo lag the pole placement ignores
    // produces: the continuous analysis gives 0.17 % of the step. The 0.1 s
    // sampling (a 0.05 s delay against time constants of 5 s and more)
    // changes that by far less than 0.1 % of the step.
    CHECK(overshoot_c > 0.0);
    CHECK(overshoot_c < 0.005);
    CHECK(overshoot == Approx(overshoot_c).margin(0.001));
    CHECK(t90 == Approx(t90_c).margin(1.0));     // rise time within a second of the continuous one
    CHECK(x[0] == Approx(target).margin(1e-6));  // settled after 1200 s
    // The smooth reference keeps the rudder small (1.8 deg observed; k_p 10 deg
    // = 12.9 deg would be the bound for a raw step): no saturation.
    CHECK(max_rudder < 0.2 * p.delta_max);
}

TEST_CASE("heading controller: set-point across +-180 deg turns the short way") {
    dtn_heading_controller_params_t p;
    dtn_heading_controller_default_params(&p);
    dtn_heading_controller_state_t s;
    REQUIRE(dtn_heading_controller_init(&s, &p) == DTN_OK);
    dtn_heading_controller_output_t out{};
    const double psi0 = 179.0 * kDeg, psi1 = -179.0 * kDeg;
    double x[3] = {psi0, 0.0, 0.0};
    double min_rate = 1.0;
    for (int k = 0; k < 8000; ++k) {
        REQUIRE(dtn_heading_controller_step(&s, &p, psi1, x[0], x[1], &out) == DTN_OK);
        REQUIRE(out.psi_r > -kPi);
        REQUIRE(out.psi_r <= kPi);
        if (k > 0) {
            min_rate = std::min(min_rate, out.psi_r_dot);
        }
        for (int i = 0; i < 10; ++i) {
            fwtest::rk4(x, p.dt / 10.0,
                        [&](const double(&xx)[3], double(&dx)[3]) { ship(xx, dx, out.rudder_setpoint); });
        }
        x[0] = dtn_wrap_pi(x[0]);  // the gyro reports (-pi, pi]
    }
    // The reference only ever turns to starboard (+2 deg), never -358 deg.
    CHECK(min_rate >= -1e-12);
    CHECK(dtn_angle_diff(out.psi_r, psi1) == Approx(0.0).margin(1e-6));
    CHECK(dtn_angle_diff(x[0], psi1) == Approx(0.0).margin(1e-5));
}

TEST_CASE("heading controller: saturation and rejected inputs") {
    dtn_heading_controller_params_t p;
    dtn_heading_controller_default_params(&p);
    dtn_heading_controller_state_t s;
    REQUIRE(dtn_heading_controller_init(&s, &p) == DTN_OK);
    dtn_heading_controller_output_t out{};
    REQUIRE(dtn_heading_controller_step(&s, &p, 0.0, 0.0, 0.0, &out) == DTN_OK);
    // A 0.5 rad/s yaw rate asks for -k_d 0.5 = -31.5 rad: clamped to -35 deg exactly.
    REQUIRE(dtn_heading_controller_step(&s, &p, 0.0, 0.0, 0.5, &out) == DTN_OK);
    CHECK(out.rudder_setpoint == -p.delta_max);
    CHECK(out.saturated);
    const double held = out.rudder_setpoint;
    CHECK(dtn_heading_controller_step(&s, &p, NAN, 0.0, 0.0, &out) == DTN_ERR_INPUT);
    CHECK(out.rudder_setpoint == held);
    CHECK(dtn_heading_controller_step(&s, &p, 0.0, INFINITY, 0.0, &out) == DTN_ERR_INPUT);
    for (double v : {1.7e308, -1.7e308, 1e300, 4.9e-324}) {
        REQUIRE(dtn_heading_controller_step(&s, &p, v, v, v, &out) == DTN_OK);
        CHECK(std::fabs(out.rudder_setpoint) <= p.delta_max);
        CHECK(std::isfinite(out.psi_r));
        CHECK(std::isfinite(out.psi_r_dot));
        CHECK(std::isfinite(out.psi_r_ddot));
    }
}

TEST_CASE("heading controller: the yaw-rate low-pass keeps MRU rate noise off the rudder") {
    dtn_heading_controller_params_t p;
    dtn_heading_controller_default_params(&p);
    dtn_heading_controller_state_t s;
    REQUIRE(dtn_heading_controller_init(&s, &p) == DTN_OK);
    dtn_heading_controller_reset(&s, 0.0);
    // On course (psi = psi_d = 0), only white yaw-rate noise of 0.01 deg/s (1 sigma).
    const double sigma_r = 0.01 * kDeg;
    std::mt19937_64 gen(7);
    std::normal_distribution<double> noise(0.0, sigma_r);
    const int n = 200000;
    double sum2 = 0.0;
    dtn_heading_controller_output_t out{};
    for (int k = 0; k < n; ++k) {
        REQUIRE(dtn_heading_controller_step(&s, &p, 0.0, 0.0, noise(gen), &out) == DTN_OK);
        if (k >= 1000) sum2 += out.rudder_setpoint * out.rudder_setpoint;
    }
    const double measured = std::sqrt(sum2 / (n - 1000));
    // Exact prediction: rudder = -k_d LP(r), and a white sequence through the
    // filter has sigma_out^2 = sigma^2 sum h_k^2 over its impulse response.
    dtn_filter1_state_t lp;
    const dtn_filter1_params_t fp = {p.dt, p.yaw_rate_cutoff};
    REQUIRE(dtn_lowpass1_init(&lp, &fp) == DTN_OK);
    double h2 = 0.0;
    for (int k = 0; k < 2000; ++k) {
        const double h = dtn_filter1_step(&lp, k == 0 ? 1.0 : 0.0);
        h2 += h * h;
    }
    const double predicted = p.k_d * sigma_r * std::sqrt(h2);
    // ~2e5 samples with a correlation time of 1/omega_c = 2 s (20 samples):
    // about 1e4 independent ones, sigma estimate within ~1 %; 5 % is 5 sigma.
    CHECK(measured == Approx(predicted).epsilon(0.05));
    CHECK(measured < 0.2 * kDeg);  // the header's 0.1 deg, against 0.63 deg unfiltered
}
