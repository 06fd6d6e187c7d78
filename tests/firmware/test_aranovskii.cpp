// Aranovskii frequency estimator with switching gain and amplitude estimator (thesis
// Chapter 9, firmware/src/observers/aranovskii.c): params checks, the discrete
// equilibrium, the convergence rate of (9.25), the amplitude window, the gain schedule
// (9.15) and the omega_e interpretation, robustness. The Section 9.2 case studies are in
// tests/observers/test_ch9_aranovskii.cpp.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

#include "detune/aranovskii.h"
#include "fw_test_util.hpp"

using fwtest::kDeg;
using fwtest::kPi;

namespace {

// A fixed-gain estimator (ko everywhere, no t_init) that reports omega_e = sqrt|theta|
// (DIRECT: the signal's own frequency), for tests on pure sinusoids.
dtn_aranovskii_params_t fixed(double ko) {
    dtn_aranovskii_params_t p;
    dtn_aranovskii_default_params(&p);
    p.ko1 = p.ko2 = p.ko3 = ko;
    p.t_init = 0.0;
    p.assume = DTN_ARANOVSKII_DIRECT;
    return p;
}

bool finite(const dtn_aranovskii_output_t& o) {
    return std::isfinite(o.omega_e) && std::isfinite(o.omega_signal) && std::isfinite(o.theta) &&
           std::isfinite(o.amplitude) && std::isfinite(o.gain);
}

}  // namespace

TEST_CASE("aranovskii: defaults are the Section 9.2 switching case, init checks") {
    dtn_aranovskii_params_t p;
    dtn_aranovskii_state_t s;
    dtn_aranovskii_default_params(&p);
    CHECK(p.ko1 == 10.0);
    CHECK(p.ko2 == 0.5);
    CHECK(p.ko3 == 100.0);
    CHECK(p.t_init == 100.0);
    CHECK(p.sigma_r == Approx(8.0 * kDeg));
    CHECK(p.t_lp == 40.0);
    CHECK(p.theta0 == -0.25);
    REQUIRE(dtn_aranovskii_init(&s, &p) == DTN_OK);
    // (9.31): theta_0 = -0.25, so the initial signal-frequency estimate is 0.5 rad/s.
    CHECK(s.out.theta == Approx(-0.25).epsilon(1e-14));
    CHECK(s.out.omega_signal == Approx(0.5).epsilon(1e-14));
    // t_lp = 40 s at 0.1 s = 400 samples = 50 blocks of 8 (exact).
    CHECK(s.block_len == 8);
    CHECK(s.blocks == 50);
    CHECK(s.k_init == 1000u);

    CHECK(dtn_aranovskii_init(nullptr, &p) == DTN_ERR_NULL);
    CHECK(dtn_aranovskii_init(&s, nullptr) == DTN_ERR_NULL);
    auto expect = [&](void (*mutate)(dtn_aranovskii_params_t&), dtn_status_t code) {
        dtn_aranovskii_params_t q;
        dtn_aranovskii_default_params(&q);
        mutate(q);
        CHECK(dtn_aranovskii_init(&s, &q) == code);
    };
    expect([](dtn_aranovskii_params_t& q) { q.dt = -0.1; }, DTN_ERR_DT);
    expect([](dtn_aranovskii_params_t& q) { q.ko2 = NAN; }, DTN_ERR_NOT_FINITE);
    expect([](dtn_aranovskii_params_t& q) { q.zeta0[1] = INFINITY; }, DTN_ERR_NOT_FINITE);
    expect([](dtn_aranovskii_params_t& q) { q.ko3 = 0.0; }, DTN_ERR_RANGE);
    expect([](dtn_aranovskii_params_t& q) { q.ko1 = 1e7; }, DTN_ERR_RANGE);
    expect([](dtn_aranovskii_params_t& q) { q.t_init = -1.0; }, DTN_ERR_RANGE);
    expect([](dtn_aranovskii_params_t& q) { q.sigma_r = 0.0; }, DTN_ERR_RANGE);
    expect([](dtn_aranovskii_params_t& q) { q.t_lp = 0.01; }, DTN_ERR_RANGE);
    expect([](dtn_aranovskii_params_t& q) { q.theta0 = 0.1; }, DTN_ERR_RANGE);
    expect([](dtn_aranovskii_params_t& q) { q.theta0 = -10.0; }, DTN_ERR_RANGE);  // < -3^2
    expect([](dtn_aranovskii_params_t& q) { q.assume = static_cast<dtn_aranovskii_assume_t>(5); }, DTN_ERR_RANGE);
    expect([](dtn_aranovskii_params_t& q) { q.sigma_hysteresis = q.sigma_r; }, DTN_ERR_ORDER);
    expect([](dtn_aranovskii_params_t& q) { q.omega_max = 32.0; }, DTN_ERR_NYQUIST);
    expect([](dtn_aranovskii_params_t& q) { q.omega_hp = 40.0; }, DTN_ERR_NYQUIST);
}

TEST_CASE("aranovskii: the warp maps are inverse and tend to identity as w dt -> 0") {
    for (double w : {0.05, 0.335, 0.67, 1.5, 3.0}) {
        const double th = -w * w;
        const double thd = dtn_aranovskii_theta_to_discrete(th, 0.1);
        CHECK(dtn_aranovskii_theta_from_discrete(thd, 0.1) == Approx(th).epsilon(1e-14));
        // theta_d = -((2/h) tan(wh/2))^2 = theta (1 + (wh)^2/6 + ...): the naive error.
        CHECK(thd / th - 1.0 == Approx(w * w * 0.01 / 6.0).epsilon(0.02));
    }
    CHECK(dtn_aranovskii_theta_from_discrete(0.0, 0.1) == 0.0);
    CHECK(dtn_aranovskii_theta_from_discrete(0.5, 0.1) == 0.0);  // positive theta_d -> 0
}

TEST_CASE("aranovskii: the discrete estimator keeps the continuous equilibrium theta = -w^2") {
    // y = sigma sin(w k h + p). The trapezoidal filter is the Tustin map, under which
    // zm = theta_d zeta1 holds exactly for a sampled sinusoid, so theta_d converges to
    // -((2/h) tan(wh/2))^2 and the reported (unwarped) theta to -w^2 exactly: up to
    // rounding, not to O(h^2).
    for (double w : {0.2, 0.335, 0.67, 1.5}) {
        const dtn_aranovskii_params_t p = fixed(20.0);
        dtn_aranovskii_state_t s;
        REQUIRE(dtn_aranovskii_init(&s, &p) == DTN_OK);
        const double sigma = 0.3, ph = 0.4, h = p.dt;
        dtn_aranovskii_output_t o{};
        // 2000 s: the filter transient (e^-t) is gone, and the theta error has contracted by
        // exp(-ko sigma_f^2 / 2 t) with sigma_f = sigma / (1 + w^2) >= 0.1: e^-200.
        int k = 0;
        for (; k < 20000; ++k) {
            dtn_aranovskii_step(&s, &p, sigma * std::sin(w * k * h + ph), &o);
        }
        // Equilibrium: it stays there, every step, to rounding (1e-12 relative).
        double worst = 0.0;
        for (; k < 22000; ++k) {
            dtn_aranovskii_step(&s, &p, sigma * std::sin(w * k * h + ph), &o);
            worst = std::fmax(worst, std::fabs(o.theta / (-w * w) - 1.0));
        }
        CHECK(worst < 1e-12);
        CHECK(o.omega_signal == Approx(w).epsilon(1e-12));
        // The internal (warped) theta_d sits where the Tustin analysis puts it, (wh)^2/6
        // relative away from -w^2: that is the error the unwarping removes.
        const double thd = -std::pow(2.0 / h * std::tan(w * h / 2.0), 2.0);
        CHECK(s.theta_d == Approx(thd).epsilon(1e-12));
        CHECK(std::fabs(s.theta_d / (-w * w) - 1.0) > 0.5 * w * w * h * h / 6.0);
    }
}

TEST_CASE("aranovskii: convergence rate is ko sigma_f^2 / 2 (9.25)") {
    // For a sinusoid in steady state the error obeys theta~_dot = -ko zeta_f^2 theta~
    // (9.21), zeta_f = sigma_f sin(.), sigma_f = sigma |1/(1 + jw)^2| = sigma / (1 + w^2):
    // average rate lambda = ko sigma_f^2 / 2. Discretely each step multiplies the error by
    // 1/(1 + h ko zeta1^2): ln of it is -h ko zeta1^2 (1 - O(h ko zeta1^2)), a 1e-4
    // relative correction here. Measured over whole half periods (the sin^2 ripple of
    // (9.24) cancels) the rate matches to that and the Tustin gain error (1e-3).
    const double ko = 2.0, sigma = 0.2, w = 0.5, h = 0.1;
    dtn_aranovskii_params_t p = fixed(ko);
    p.theta0 = -0.30;  // error 0.05 from -w^2 = -0.25
    dtn_aranovskii_state_t s;
    REQUIRE(dtn_aranovskii_init(&s, &p) == DTN_OK);
    // The filter transient decays as t e^-t (3e-12 at 30 s): measure from there. Over
    // the window the sin^2 ripple of (9.24) is at most 2 ko sigma_f^2 / (4 w) = 2.6e-3 in
    // log-error, against a total decay of about -3.
    dtn_aranovskii_output_t o{};
    std::vector<double> err;
    for (int k = 0; k < 4000; ++k) {
        dtn_aranovskii_step(&s, &p, sigma * std::sin(w * k * h), &o);
        err.push_back(o.theta + w * w);
    }
    const double sf = sigma / (1.0 + w * w);
    const double lambda = ko * sf * sf / 2.0;  // 0.0256 1/s
    const int k1 = 300, k2 = 1500;             // t = 30 s .. 150 s
    const double rate = std::log(std::fabs(err[k2]) / std::fabs(err[k1])) / ((k2 - k1) * h);
    // Ripple bound 2 * 2.6e-3 / 120 s = 4e-5 1/s of the 0.0256: 0.2 %; allow 1 %.
    CHECK(-rate == Approx(lambda).epsilon(0.01));
}

TEST_CASE("aranovskii: amplitude estimate over a t_lp window (9.1.2)") {
    dtn_aranovskii_params_t p;
    dtn_aranovskii_default_params(&p);
    dtn_aranovskii_state_t s;
    REQUIRE(dtn_aranovskii_init(&s, &p) == DTN_OK);
    const double a = 15.0 * kDeg, w = 0.335, h = p.dt;
    dtn_aranovskii_output_t o{};
    CHECK(s.out.amplitude == 0.0);
    double lo = 1e9, hi = 0.0;
    int k = 0;
    for (; k < 4000; ++k) {
        dtn_aranovskii_step(&s, &p, a * std::sin(w * k * h), &o);
        if (k == 7) {
            CHECK(o.amplitude > 0.0);  // first block (8 samples) done: a partial estimate
        }
        if (k == 398) {
            CHECK((o.flags & DTN_ARANOVSKII_AMPLITUDE_VALID) == 0);  // window not yet full
        }
        if (k == 399) {
            CHECK((o.flags & DTN_ARANOVSKII_AMPLITUDE_VALID) != 0);  // 400 samples
        }
        if (k >= 400) {
            lo = std::fmin(lo, o.amplitude);
            hi = std::fmax(hi, o.amplitude);
        }
    }
    // Boxcar of y^2 = a^2/2 (1 - cos 2wt) over T = 40 s: (1/T) int_{t-T}^t cos(2 w s) ds
    // = cos(2wt - wT) sin(wT) / (wT), so the mean is a^2/2 (1 +- r), r = |sin wT| / (wT)
    // = 0.0553 for wT = 13.4, and the estimate a sqrt(1 +- r): -2.8 % / +2.7 %.
    // Sampled: sum_n cos(2 w h n) / N over N = 400 samples gives r = |sin wT| / (N sin wh),
    // (wh)^2/6 = 2e-4 relative above the continuous value.
    const double r = std::fabs(std::sin(w * 40.0)) / (400.0 * std::sin(w * h));
    CHECK(lo >= a * std::sqrt(1.0 - r) * (1.0 - 1e-12));
    CHECK(hi <= a * std::sqrt(1.0 + r) * (1.0 + 1e-12));
    // And the ripple is that big (the block grid samples the extremes within 0.8 s).
    CHECK(hi - lo > 0.9 * a * (std::sqrt(1.0 + r) - std::sqrt(1.0 - r)));
    // A boxcar forgets completely: 400 samples (+ one block for the update grid) after the
    // signal stops, the estimate is exactly zero.
    for (int j = 0; j < 408; ++j, ++k) {
        dtn_aranovskii_step(&s, &p, 0.0, &o);
    }
    CHECK(o.amplitude == 0.0);
}

TEST_CASE("aranovskii: window layout keeps t_lp on the sample grid") {
    dtn_aranovskii_params_t p;
    dtn_aranovskii_default_params(&p);
    dtn_aranovskii_state_t s;
    struct Case {
        double t_lp;
        int len, blocks;
    };
    // 40 s: 400 samples = 50 blocks of 8 (the first divisor of 400 at or above 400/64).
    // 40.1 s: 401 is prime, no divisor in [7, 14] -> 57 blocks of 7 = 399 samples.
    // 1 s: 10 blocks of 1. 6.4 s: 64 blocks of 1. 6.5 s: 65 samples, no divisor in
    // [2, 4] -> 33 blocks of 2 = 66 samples.
    for (const Case& c : {Case{40.0, 8, 50}, Case{40.1, 7, 57}, Case{1.0, 1, 10}, Case{6.4, 1, 64}, Case{6.5, 2, 33}}) {
        p.t_lp = c.t_lp;
        REQUIRE(dtn_aranovskii_init(&s, &p) == DTN_OK);
        CHECK(s.block_len == c.len);
        CHECK(s.blocks == c.blocks);
        // The window spans t_lp to within half a block.
        CHECK(std::fabs(s.block_len * s.blocks * p.dt - c.t_lp) <= 0.5 * s.block_len * p.dt + 1e-9);
    }
}

TEST_CASE("aranovskii: switching gain (9.15) and the omega_e it reports") {
    dtn_aranovskii_params_t p;
    dtn_aranovskii_default_params(&p);  // ko 10 / 0.5 / 100, t_init 100 s, sigma_r 8 deg
    dtn_aranovskii_state_t s;
    REQUIRE(dtn_aranovskii_init(&s, &p) == DTN_OK);
    dtn_aranovskii_output_t o{};
    const double h = p.dt, w = 0.335;
    // 0..150 s: 15 deg roll at w (parametric roll at omega_e / 2 = 0.335).
    int k = 0;
    for (; k < 1500; ++k) {
        dtn_aranovskii_step(&s, &p, 15.0 * kDeg * std::sin(w * k * h), &o);
        if (k == 999) {
            CHECK(o.gain == 10.0);  // t < t_init
        }
    }
    CHECK(o.gain == 0.5);  // sigma > sigma_r
    CHECK(o.assumed == DTN_ARANOVSKII_ASSUMED_PARAMETRIC);
    CHECK(o.omega_e == Approx(2.0 * o.omega_signal).epsilon(1e-15));
    CHECK(o.omega_e == Approx(2.0 * w).epsilon(1e-3));
    // Then 2 deg of direct roll at omega_e = 0.67: after the 40 s window the amplitude is
    // below sigma_r, the gain goes to ko3 = 100 and omega_e = sqrt|theta|.
    for (; k < 4000; ++k) {
        dtn_aranovskii_step(&s, &p, 2.0 * kDeg * std::sin(2.0 * w * k * h), &o);
    }
    CHECK(o.gain == 100.0);
    CHECK(o.assumed == DTN_ARANOVSKII_ASSUMED_DIRECT);
    CHECK(o.omega_e == Approx(o.omega_signal).epsilon(1e-15));
    // ko3 = 100 on sigma_f = 2 deg / (1 + 0.67^2) = 0.024 rad: rate 0.029 1/s, 250 s
    // since the switch: e^-7 of the 0.3 rad/s jump; 1e-3 covers it.
    CHECK(o.omega_e == Approx(2.0 * w).epsilon(1e-3));
}

TEST_CASE("aranovskii: hysteresis and re-seeding at the regime switch (extensions)") {
    dtn_aranovskii_params_t p;
    dtn_aranovskii_default_params(&p);
    p.sigma_hysteresis = 1.0 * kDeg;
    p.reseed_on_switch = true;
    p.t_init = 0.0;
    p.ko2 = 5.0;  // converge within the test's 300 s of parametric roll
    dtn_aranovskii_state_t s;
    REQUIRE(dtn_aranovskii_init(&s, &p) == DTN_OK);
    dtn_aranovskii_output_t o{};
    const double h = p.dt, w = 0.335;
    int k = 0;
    // 8.5 deg: above sigma_r but inside the band -> stays direct.
    for (; k < 1000; ++k) {
        dtn_aranovskii_step(&s, &p, 8.5 * kDeg * std::sin(w * k * h), &o);
    }
    CHECK(o.assumed == DTN_ARANOVSKII_ASSUMED_DIRECT);
    // 12 deg: parametric.
    for (; k < 4000; ++k) {
        dtn_aranovskii_step(&s, &p, 12.0 * kDeg * std::sin(w * k * h), &o);
    }
    CHECK(o.assumed == DTN_ARANOVSKII_ASSUMED_PARAMETRIC);
    const double we_before = o.omega_e;
    CHECK(we_before == Approx(2.0 * w).epsilon(1e-3));
    // Direct roll at omega_e: at the switch theta is multiplied by 4, so the reported
    // omega_e is continuous across it (to one update step) instead of halving.
    bool switched = false;
    double we_last = 0.0;
    for (; k < 6000 && !switched; ++k) {
        we_last = o.omega_e;
        dtn_aranovskii_step(&s, &p, 1.0 * kDeg * std::sin(2.0 * w * k * h), &o);
        switched = (o.assumed == DTN_ARANOVSKII_ASSUMED_DIRECT);
    }
    REQUIRE(switched);
    CHECK(o.omega_e == Approx(we_last).epsilon(1e-3));
    // Then ko3 brings it to the direct roll's frequency, omega_e = 0.67: rate
    // ko3 sigma_f^2 / 2 = 100 (1 deg / 1.45)^2 / 2 = 0.0072 1/s, 1000 s: e^-7 of ~0.1.
    for (; k < 16000; ++k) {
        dtn_aranovskii_step(&s, &p, 1.0 * kDeg * std::sin(2.0 * w * k * h), &o);
    }
    CHECK(o.omega_e == Approx(2.0 * w).epsilon(1e-3));
}

TEST_CASE("aranovskii: optional high-pass removes a constant heel") {
    const double w = 0.335, h = 0.1;
    for (double hp : {0.0, 0.02}) {
        dtn_aranovskii_params_t p = fixed(5.0);
        p.omega_hp = hp;
        dtn_aranovskii_state_t s;
        REQUIRE(dtn_aranovskii_init(&s, &p) == DTN_OK);
        dtn_aranovskii_output_t o{};
        for (int k = 0; k < 20000; ++k) {
            dtn_aranovskii_step(&s, &p, 5.0 * kDeg + 10.0 * kDeg * std::sin(w * k * h), &o);
        }
        if (hp > 0.0) {
            // HP transient e^(-0.02 t) gone at 2000 s; ripple from the sinusoid only.
            CHECK(o.omega_signal == Approx(w).epsilon(2e-3));
        } else {
            // A heel zeta1 -> c pulls theta towards 0 (zm -> 0): biased low by > 10 %.
            CHECK(o.omega_signal < 0.9 * w);
        }
    }
}

TEST_CASE("aranovskii: constant, zero, huge, alternating and non-finite inputs") {
    dtn_aranovskii_params_t p;
    dtn_aranovskii_default_params(&p);
    p.omega_hp = 0.02;  // exercise the high-pass path too
    dtn_aranovskii_state_t s;
    REQUIRE(dtn_aranovskii_init(&s, &p) == DTN_OK);
    dtn_aranovskii_output_t o{};
    const double vals[] = {0.0, 1.0, -1.0, 1e300, -1e300, 1.7e308, -1.7e308};
    bool ok = true;
    for (double v : vals) {
        for (int k = 0; k < 300; ++k) {
            ok = ok && dtn_aranovskii_step(&s, &p, v, &o) == DTN_OK && finite(o);
            ok = ok && o.theta <= 0.0 && o.theta >= -p.omega_max * p.omega_max;
        }
    }
    bool clipped = false;
    for (int k = 0; k < 5000; ++k) {
        const double v = vals[k % 7] * ((k / 7) % 2 ? -1.0 : 1.0);
        ok = ok && dtn_aranovskii_step(&s, &p, v, &o) == DTN_OK && finite(o);
        clipped = clipped || (o.flags & DTN_ARANOVSKII_CLIPPED) != 0;
    }
    CHECK(ok);
    CHECK(clipped);
    // Non-finite: rejected, state held bit for bit, last output returned.
    for (double bad : {NAN, INFINITY, -INFINITY}) {
        const dtn_aranovskii_state_t before = s;
        const dtn_aranovskii_output_t last = s.out;
        dtn_aranovskii_output_t r{};
        CHECK(dtn_aranovskii_step(&s, &p, bad, &r) == DTN_ERR_INPUT);
        CHECK((r.flags & DTN_ARANOVSKII_INPUT_REJECTED) != 0);
        CHECK(r.omega_e == last.omega_e);
        CHECK(std::memcmp(&before, &s, sizeof s) == 0);
    }
    CHECK(dtn_aranovskii_step(nullptr, &p, 0.0, &o) == DTN_ERR_NULL);
    CHECK(dtn_aranovskii_step(&s, &p, 0.1, nullptr) == DTN_OK);
}
