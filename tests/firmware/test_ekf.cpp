// Extended Kalman filter of thesis Chapter 8 (firmware/src/observers/ekf.c):
// params checks, the measurement-update bookkeeping, the dispersion constraint in head
// and oblique seas, and robustness. The Chapter 8 verification case (parametric roll,
// noise, 1000 s) is in tests/observers/test_ch8_ekf.cpp.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "detune/ekf.h"
#include "fw_test_util.hpp"

extern "C" {
#include "../../firmware/src/math/small_matrix.h"
}

using fwtest::kDeg;
using fwtest::kPi;

namespace {

dtn_ekf_input_t measure(double roll, double rate, double speed, bool speed_fresh = true) {
    dtn_ekf_input_t in{};
    in.roll = roll;
    in.roll_rate = rate;
    in.speed = speed;
    in.tau_surge = 5.73e4 * speed;  // steady: tau = d11 u
    in.roll_fresh = true;
    in.roll_rate_fresh = true;
    in.speed_fresh = speed_fresh;
    in.heading_valid = false;
    return in;
}

bool all_finite(const dtn_ekf_output_t& o) {
    for (int i = 0; i < DTN_EKF_NMAX; ++i) {
        if (!std::isfinite(o.x[i]) || !std::isfinite(o.bound[i])) {
            return false;
        }
    }
    return std::isfinite(o.time);
}

bool covariance_ok(const dtn_ekf_state_t& s) {
    const int n = s.n;
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
            if (s.p[i * n + j] != s.p[j * n + i] || !std::isfinite(s.p[i * n + j])) {
                return false;
            }
        }
    }
    double l[DTN_EKF_NMAX * DTN_EKF_NMAX];
    return dtn_mat_cholesky(s.p, l, n);
}

dtn_status_t step(dtn_ekf_state_t& s, const dtn_ekf_params_t& p, const dtn_ekf_input_t& in, dtn_ekf_output_t& o) {
    return dtn_ekf_step(&s, &p, &in, &o);
}

}  // namespace

TEST_CASE("ekf: defaults are valid and init rejects bad params with the right code") {
    dtn_ekf_params_t p;
    dtn_ekf_state_t s;
    dtn_ekf_default_params(&p);
    REQUIRE(dtn_ekf_init(&s, &p) == DTN_OK);
    CHECK(s.n == 6);  // default: the phase-state extension
    CHECK(dtn_ekf_init(nullptr, &p) == DTN_ERR_NULL);
    CHECK(dtn_ekf_init(&s, nullptr) == DTN_ERR_NULL);

    auto expect = [&](void (*mutate)(dtn_ekf_params_t&), dtn_status_t code) {
        dtn_ekf_params_t q;
        dtn_ekf_default_params(&q);
        mutate(q);
        CHECK(dtn_ekf_init(&s, &q) == code);
    };
    expect([](dtn_ekf_params_t& q) { q.dt = 0.0; }, DTN_ERR_DT);
    expect([](dtn_ekf_params_t& q) { q.dt = NAN; }, DTN_ERR_DT);
    expect([](dtn_ekf_params_t& q) { q.m44 = NAN; }, DTN_ERR_NOT_FINITE);
    expect([](dtn_ekf_params_t& q) { q.x0[5] = INFINITY; }, DTN_ERR_NOT_FINITE);
    expect([](dtn_ekf_params_t& q) { q.q[3] = NAN; }, DTN_ERR_NOT_FINITE);
    expect([](dtn_ekf_params_t& q) { q.r[1] = NAN; }, DTN_ERR_NOT_FINITE);
    expect([](dtn_ekf_params_t& q) { q.m44 = 0.0; }, DTN_ERR_RANGE);
    expect([](dtn_ekf_params_t& q) { q.d44 = -1.0; }, DTN_ERR_RANGE);
    expect([](dtn_ekf_params_t& q) { q.p0[4] = 0.0; }, DTN_ERR_RANGE);
    expect([](dtn_ekf_params_t& q) { q.q[2] = -1e-9; }, DTN_ERR_RANGE);
    expect([](dtn_ekf_params_t& q) { q.r[2] = 0.0; }, DTN_ERR_RANGE);
    expect([](dtn_ekf_params_t& q) { q.r_dispersion = 0.0; }, DTN_ERR_RANGE);
    expect([](dtn_ekf_params_t& q) { q.p_cap_factor = 0.5; }, DTN_ERR_RANGE);
    expect([](dtn_ekf_params_t& q) { q.phase_model = static_cast<dtn_ekf_phase_model_t>(7); }, DTN_ERR_RANGE);
    expect([](dtn_ekf_params_t& q) { q.omega_min = 3.0; }, DTN_ERR_ORDER);
    expect([](dtn_ekf_params_t& q) { q.omega_max = 40.0; }, DTN_ERR_NYQUIST);  // pi/0.1 = 31.4
}

TEST_CASE("ekf: initial output is x0 with the 3-sigma bounds of P0 (8.14), (8.25)") {
    dtn_ekf_params_t p;
    dtn_ekf_state_t s;
    dtn_ekf_default_params(&p);
    p.phase_model = DTN_EKF_PHASE_TIME;
    REQUIRE(dtn_ekf_init(&s, &p) == DTN_OK);
    CHECK(s.n == 5);
    for (int i = 0; i < 5; ++i) {
        CHECK(s.out.x[i] == p.x0[i]);
        CHECK(s.out.bound[i] == Approx(3.0 * std::sqrt(p.p0[i])).epsilon(1e-15));
    }
    CHECK(s.out.x[5] == 0.0);
    CHECK(s.out.bound[5] == 0.0);
    CHECK(s.out.time == 0.0);
    // (8.26)
    CHECK(s.out.x[DTN_EKF_ROLL] == Approx(2.0 * kPi / 90.0));
    CHECK(s.out.x[DTN_EKF_OMEGA_E] == 0.62);
}

TEST_CASE("ekf: sequential updates touch only the fresh measurements, none fresh = prediction") {
    dtn_ekf_params_t p;
    dtn_ekf_state_t s;
    dtn_ekf_default_params(&p);
    REQUIRE(dtn_ekf_init(&s, &p) == DTN_OK);
    dtn_ekf_output_t o;
    // Speed fresh once every 5 steps (2 Hz speed log at a 10 Hz bridge).
    double speed_var_before = 0.0;
    for (int k = 1; k <= 200; ++k) {
        const bool fresh = (k % 5 == 0);
        speed_var_before = s.p[2 * s.n + 2];
        REQUIRE(step(s, p, measure(0.0, 0.0, 6.0, fresh), o) == DTN_OK);
        const double speed_var_after = s.p[2 * s.n + 2];
        if (fresh) {
            // A scalar update with variance r shrinks the prior variance v to v r / (v + r)
            // at most (the dispersion pseudo-measurement can only shrink it further).
            const double v = speed_var_before + p.q[2];  // + Qc of the time update
            CHECK(speed_var_after <= v * p.r[2] / (v + p.r[2]) * (1.0 + 1e-9) + 1e-18);
        }
    }
    CHECK(o.x[DTN_EKF_SPEED] == Approx(6.0).margin(1e-3));
    CHECK(o.time == Approx(20.0).epsilon(1e-12));
    CHECK((o.flags & DTN_EKF_NO_MEASUREMENT) == 0);

    dtn_ekf_input_t none = measure(0.0, 0.0, 6.0, false);
    none.roll_fresh = false;
    none.roll_rate_fresh = false;
    REQUIRE(dtn_ekf_step(&s, &p, &none, &o) == DTN_OK);
    CHECK((o.flags & DTN_EKF_NO_MEASUREMENT) != 0);
    CHECK(covariance_ok(s));
}

TEST_CASE("ekf: the covariance stays symmetric and positive definite (Joseph form, guard)") {
    for (auto model : {DTN_EKF_PHASE_TIME, DTN_EKF_PHASE_STATE}) {
        dtn_ekf_params_t p;
        dtn_ekf_state_t s;
        dtn_ekf_default_params(&p);
        p.phase_model = model;
        REQUIRE(dtn_ekf_init(&s, &p) == DTN_OK);
        dtn_ekf_output_t o;
        bool ok = true;
        for (int k = 1; k <= 3000; ++k) {
            const double t = k * 0.1;
            const double phi = 0.2 * std::sin(0.3 * t), rate = 0.06 * std::cos(0.3 * t);
            step(s, p, measure(phi, rate, 6.0, k % 5 == 0), o);
            ok = ok && covariance_ok(s) && all_finite(o);
        }
        CHECK(ok);
        CHECK(s.repaired == 0u);  // the Joseph form alone kept P definite
    }
}

TEST_CASE("ekf: dispersion constraint enforces (8.4) in head seas and (7.16) with a heading") {
    // No roll (no information on omega_e from the roll): omega_0 and omega_e can only
    // be related through the constraint, with u measured.
    const double g = 9.81, u = 6.0;
    for (double rel_deg : {180.0, 150.0, 90.0, 30.0}) {  // beta_w - psi
        dtn_ekf_params_t p;
        dtn_ekf_state_t s;
        dtn_ekf_default_params(&p);
        p.wave_direction = kPi;  // waves towards south
        REQUIRE(dtn_ekf_init(&s, &p) == DTN_OK);
        dtn_ekf_output_t o;
        dtn_ekf_input_t in = measure(0.0, 0.0, u);
        in.heading_valid = true;
        in.heading = p.wave_direction - rel_deg * kDeg;
        for (int k = 0; k < 600; ++k) {
            REQUIRE(dtn_ekf_step(&s, &p, &in, &o) == DTN_OK);
        }
        const double w0 = o.x[DTN_EKF_OMEGA_0];
        const double we_716 = std::fabs(w0 - w0 * w0 / g * o.x[DTN_EKF_SPEED] * std::cos(rel_deg * kDeg));
        // Each step pulls the residual to a fraction of its prior of about
        // r_disp / (r_disp + P_we) while the process noise adds ~1e-4 rad/s: 1e-4 is loose.
        CHECK(o.x[DTN_EKF_OMEGA_E] == Approx(we_716).margin(1e-4));
        CHECK(o.x[DTN_EKF_SPEED] == Approx(u).margin(1e-3));
    }
    // Without the constraint nothing ties them: omega_e and omega_0 keep their priors'
    // spread (bounds of the order of the initial 0.19 rad/s).
    dtn_ekf_params_t p;
    dtn_ekf_state_t s;
    dtn_ekf_default_params(&p);
    p.dispersion_constraint = false;
    REQUIRE(dtn_ekf_init(&s, &p) == DTN_OK);
    dtn_ekf_output_t o;
    for (int k = 0; k < 600; ++k) {
        step(s, p, measure(0.0, 0.0, u), o);
    }
    CHECK(o.bound[DTN_EKF_OMEGA_0] > 0.1);
}

TEST_CASE("ekf: head seas by heading equals the head-sea form bit for bit") {
    // beta_w - psi = pi gives c = -cos(pi) = 1 exactly, the (8.4) form.
    dtn_ekf_params_t p;
    dtn_ekf_state_t a, b;
    dtn_ekf_default_params(&p);
    REQUIRE(dtn_ekf_init(&a, &p) == DTN_OK);
    REQUIRE(dtn_ekf_init(&b, &p) == DTN_OK);
    dtn_ekf_output_t oa, ob;
    for (int k = 1; k <= 500; ++k) {
        const double t = 0.1 * k;
        dtn_ekf_input_t in = measure(0.1 * std::sin(0.3 * t), 0.03 * std::cos(0.3 * t), 5.5);
        dtn_ekf_step(&a, &p, &in, &oa);
        in.heading_valid = true;
        in.heading = 0.0;  // wave_direction = pi by default
        dtn_ekf_step(&b, &p, &in, &ob);
    }
    CHECK(std::memcmp(oa.x, ob.x, sizeof oa.x) == 0);
}

TEST_CASE("ekf: constant, zero, huge, alternating and non-finite inputs give finite output") {
    const double huge[] = {0.0, 1.0, -1.0, 1e300, -1e300, 1.7e308, -1.7e308};
    for (auto model : {DTN_EKF_PHASE_TIME, DTN_EKF_PHASE_STATE}) {
        dtn_ekf_params_t p;
        dtn_ekf_state_t s;
        dtn_ekf_default_params(&p);
        p.phase_model = model;
        REQUIRE(dtn_ekf_init(&s, &p) == DTN_OK);
        dtn_ekf_output_t o;
        bool finite = true, bounded = true;
        // Constant and zero inputs.
        for (double v : huge) {
            for (int k = 0; k < 50; ++k) {
                dtn_ekf_input_t in = measure(v, v, v);
                in.tau_surge = v;
                in.heading = v;
                in.heading_valid = true;
                dtn_ekf_step(&s, &p, &in, &o);
                finite = finite && all_finite(o) && covariance_ok(s);
            }
        }
        // Alternating extremes, every field, every step.
        for (int k = 0; k < 2000; ++k) {
            const double v = huge[k % 7] * ((k / 7) % 2 ? -1.0 : 1.0);
            dtn_ekf_input_t in = measure(v, -v, v, k % 3 == 0);
            in.tau_surge = -v;
            in.heading = v;
            in.heading_valid = (k % 2 == 0);
            dtn_ekf_step(&s, &p, &in, &o);
            finite = finite && all_finite(o) && covariance_ok(s);
            bounded = bounded && std::fabs(o.x[DTN_EKF_ROLL]) <= p.roll_max && o.x[DTN_EKF_OMEGA_E] >= p.omega_min &&
                      o.x[DTN_EKF_OMEGA_E] <= p.omega_max && o.x[DTN_EKF_OMEGA_0] >= p.omega_min &&
                      o.x[DTN_EKF_OMEGA_0] <= p.omega_max;
        }
        CHECK(finite);
        CHECK(bounded);

        // Non-finite: rejected, reported, and no input value reaches the estimate: the step
        // equals a prediction-only step (nothing fresh) bit for bit.
        for (double bad : {NAN, INFINITY, -INFINITY}) {
            dtn_ekf_state_t ref = s;
            dtn_ekf_input_t none = measure(0.0, 0.0, 0.0, false);
            none.roll_fresh = none.roll_rate_fresh = false;
            none.tau_surge = ref.tau_prev;
            dtn_ekf_output_t oref;
            REQUIRE(dtn_ekf_step(&ref, &p, &none, &oref) == DTN_OK);

            dtn_ekf_input_t in = measure(bad, bad, bad);
            in.tau_surge = bad;
            in.heading = bad;
            in.heading_valid = true;
            CHECK(dtn_ekf_step(&s, &p, &in, &o) == DTN_ERR_INPUT);
            CHECK((o.flags & DTN_EKF_INPUT_REJECTED) != 0);
            CHECK(std::memcmp(o.x, oref.x, sizeof o.x) == 0);
            CHECK(std::memcmp(s.p, ref.p, sizeof s.p) == 0);
            CHECK(all_finite(o));
        }
        CHECK(s.rejected == 3u);
    }
    dtn_ekf_params_t p;
    dtn_ekf_state_t s;
    dtn_ekf_default_params(&p);
    REQUIRE(dtn_ekf_init(&s, &p) == DTN_OK);
    CHECK(dtn_ekf_step(&s, &p, nullptr, nullptr) == DTN_ERR_NULL);
    dtn_ekf_input_t in = measure(0.0, 0.0, 5.0);
    CHECK(dtn_ekf_step(&s, &p, &in, nullptr) == DTN_OK);  // out may be NULL
    CHECK(s.out.time == Approx(0.1));
}

TEST_CASE("ekf: a covariance that lost definiteness is repaired and reported") {
    dtn_ekf_params_t p;
    dtn_ekf_state_t s;
    dtn_ekf_default_params(&p);
    REQUIRE(dtn_ekf_init(&s, &p) == DTN_OK);
    dtn_ekf_output_t o;
    for (int k = 0; k < 20; ++k) {
        step(s, p, measure(0.0, 0.0, 5.0), o);
    }
    // Corrupt P (as a bit flip or a bug elsewhere could): a correlation of 10 between
    // omega_0 and omega_e is impossible (|rho| <= 1), P is indefinite.
    const int n = s.n;
    const double c = 10.0 * std::sqrt(s.p[3 * n + 3] * s.p[4 * n + 4]);
    s.p[3 * n + 4] = s.p[4 * n + 3] = c;
    double l[DTN_EKF_NMAX * DTN_EKF_NMAX];
    REQUIRE_FALSE(dtn_mat_cholesky(s.p, l, n));
    // No fresh measurement: the time update keeps the indefiniteness to the guard.
    dtn_ekf_input_t none = measure(0.0, 0.0, 5.0, false);
    none.roll_fresh = none.roll_rate_fresh = false;
    none.tau_surge = s.tau_prev;
    p.dispersion_constraint = false;
    REQUIRE(step(s, p, none, o) == DTN_OK);
    CHECK((o.flags & DTN_EKF_COV_REPAIRED) != 0);
    CHECK(s.repaired == 1u);
    CHECK(covariance_ok(s));
    CHECK(all_finite(o));
}

TEST_CASE("ekf: absurd model params are refused by expm, reported, output still finite") {
    // gamma2 / m44 = 1e30 1/s^2: ||J dt||_1 = 1e29 needs 2^98 scaling, beyond the 64
    // squarings: F = I for the step, DTN_EKF_EXPM_FAILED, and the clamps keep x finite.
    dtn_ekf_params_t p;
    dtn_ekf_state_t s;
    dtn_ekf_default_params(&p);
    p.m44 = 1.0;
    p.gamma2 = 1e30;
    REQUIRE(dtn_ekf_init(&s, &p) == DTN_OK);
    dtn_ekf_output_t o;
    REQUIRE(step(s, p, measure(0.1, 0.0, 5.0), o) == DTN_OK);
    CHECK((o.flags & DTN_EKF_EXPM_FAILED) != 0);
    CHECK(all_finite(o));
    for (int k = 0; k < 100; ++k) {
        step(s, p, measure(0.1 * std::sin(k), 0.0, 5.0), o);
    }
    CHECK(all_finite(o));
    CHECK(covariance_ok(s));
}
