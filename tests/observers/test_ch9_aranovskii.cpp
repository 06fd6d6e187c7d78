// Chapter 9 case studies (Section 9.2) with the firmware's Aranovskii estimator: constant
// speed 9 m/s with gains ko = 0.5, 1, 5 (Table 9.2), the 9 -> 12 m/s ramp (Table 9.3),
// and the switching gain when the resonance dies (Figure 9.3).
//
// The thesis withholds the values of Tables 9.2 and 9.3 ("[values withheld]"); the
// numbers here are reproduced with the estimator and the roll model (9.27) of Table 9.1,
// initial conditions (9.30)/(9.31), MSE (9.32) over t = 400 ... 1000 s at 10 Hz. They are
// pinned (1 %) so a change of the estimator or the case shows up; the assertions that
// carry the thesis' argument are the orderings.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Core>

#include "detune/aranovskii.h"
#include "detune/plant/reduced_ship.hpp"
#include "detune/plant/regular_wave.hpp"
#include "observer_cases.hpp"

using namespace obstest;

namespace {

struct Run {
    std::vector<double> t, we, we_true, roll, amp;
    std::vector<int> assumed;

    double mse(double t0, double t1) const {
        double s = 0.0;
        int n = 0;
        for (std::size_t i = 0; i < t.size(); ++i) {
            if (t[i] > t0 && t[i] <= t1 + 1e-9) {
                const double e = we[i] - we_true[i];
                s += e * e;
                ++n;
            }
        }
        return s / n;
    }
    // First time the estimate comes within `rel` of the truth.
    double first_within(double rel) const {
        for (std::size_t i = 0; i < t.size(); ++i) {
            if (std::fabs(we[i] - we_true[i]) < rel * we_true[i]) {
                return t[i];
            }
        }
        return 1e9;
    }
    double max_abs_error(double t0, double t1) const {
        double m = 0.0;
        for (std::size_t i = 0; i < t.size(); ++i) {
            if (t[i] >= t0 && t[i] <= t1) {
                m = std::fmax(m, std::fabs(we[i] - we_true[i]));
            }
        }
        return m;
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

Run run(const dtn_aranovskii_params_t& p, SpeedProfile prof, double t_end, double m44 = 1.41e10) {
    dtn_aranovskii_state_t s;
    REQUIRE(dtn_aranovskii_init(&s, &p) == DTN_OK);
    Run r;
    const Ch9Ship ship(m44);
    simulate_ch9(ship, prof, t_end, [&](double t, double phi) {
        dtn_aranovskii_output_t o;
        dtn_aranovskii_step(&s, &p, phi, &o);
        r.t.push_back(t);
        r.we.push_back(o.omega_e);
        r.we_true.push_back(ch9_omega_e(prof, t));
        r.roll.push_back(phi);
        r.amp.push_back(o.amplitude);
        r.assumed.push_back(o.assumed);
    });
    return r;
}

// Figures 9.1/9.2: a fixed gain from t = 0, omega_e = 2 sqrt|theta| throughout
// ("omega_e,0 = 2 sqrt|theta_s,0|").
dtn_aranovskii_params_t fixed_gain(double ko) {
    dtn_aranovskii_params_t p;
    dtn_aranovskii_default_params(&p);
    p.ko1 = p.ko2 = p.ko3 = ko;
    p.t_init = 0.0;
    p.assume = DTN_ARANOVSKII_PARAMETRIC;
    return p;
}

// Time at which the estimated amplitude first falls to sigma_r after t0.
double amplitude_crossing(const Run& r, double sigma_r, double t0) {
    for (std::size_t i = 0; i < r.t.size(); ++i) {
        if (r.t[i] > t0 && r.amp[i] <= sigma_r) {
            return r.t[i];
        }
    }
    return 1e9;
}

}  // namespace

TEST_CASE("ch9: the test plant is (9.27) as the project's plant computes it") {
    // ReducedShip, timevarying law with the direct moment, head seas, zeta0 = 2.5 m (the
    // coefficients' reference amplitude, so no scaling), m44 and k_wphi of Table 9.1.
    detune::plant::ReducedShipParams p;
    p.roll_law = detune::plant::RollLaw::timevarying;
    p.m44 = 1.41e10;
    p.k_wphi = 8.627e7;
    const double lambda = 2.0 * kPi * kG / (kOmega0 * kOmega0);  // omega_0 = 0.4684 rad/s
    const auto wave = detune::plant::RegularWave::make(2.5, lambda, kPi);
    const detune::plant::ReducedShip ship(p, wave);
    CHECK(wave.omega0() == Approx(kOmega0).epsilon(1e-12));
    auto x = ship.initial_state(9.0, 0.0, 0.0);
    CHECK(ship.encounter_frequency(x) == Approx(0.6697).margin(5e-5));  // Section 9.2
    CHECK(ship.encounter_frequency(x) == Approx(ch9_omega_e(SpeedProfile::constant9, 0.0)).epsilon(1e-12));
    const Ch9Ship mine;
    using S = detune::plant::ReducedShip;
    for (double phi : {-0.4, 0.05, 0.3}) {
        for (double th : {0.0, 1.0, 4.0}) {
            x[S::Roll] = phi;
            x[S::RollRate] = 0.02;
            x[S::WavePhase] = th;
            const auto d = ship.derivative(x, {x[S::ShaftSpeed], 0.0}, 0.0);
            CHECK(d[S::RollRate] == Approx(mine.roll_acceleration(phi, 0.02, th)).epsilon(1e-12));
        }
    }
}

TEST_CASE("ch9: m44 = 1.41e10 of Table 9.1 reproduces the case study, 1.63e10 does not") {
    // Both are parametric at 9 m/s (omega_e / omega_phi = 1.90 and 2.04). Table 9.1's
    // 1.41e10 gives the roll of Figure 9.1 (axis +-20 deg) and the amplitude crossing
    // sigma_r = 8 deg "after about 1100 seconds" (Section 9.2); the project's 1.63e10
    // (docs/choices.md, right for Chapter 6) rolls 28-35 deg and crosses near 1200 s.
    dtn_aranovskii_params_t p;
    dtn_aranovskii_default_params(&p);
    const Run a = run(p, SpeedProfile::slow9to5, 1400.0, 1.41e10);
    const Run b = run(p, SpeedProfile::slow9to5, 1400.0, 1.63e10);
    std::printf(
        "ch9 m44 check: max roll 400-1000 s: %.1f deg (1.41e10), %.1f deg (1.63e10); "
        "sigma_r crossed at %.0f s / %.0f s\n",
        a.max_roll_deg(400, 1000), b.max_roll_deg(400, 1000), amplitude_crossing(a, p.sigma_r, 1000),
        amplitude_crossing(b, p.sigma_r, 1000));
    CHECK(a.max_roll_deg(100, 1000) <= 22.0);
    CHECK(a.max_roll_deg(400, 1000) >= 15.0);
    CHECK(b.max_roll_deg(400, 1000) >= 25.0);
    CHECK(amplitude_crossing(a, p.sigma_r, 1000) == Approx(1100.0).margin(30.0));
    CHECK(amplitude_crossing(b, p.sigma_r, 1000) > 1150.0);
}

TEST_CASE("ch9: Table 9.2, constant 9 m/s: ko trades convergence time for steady error") {
    const double kos[3] = {0.5, 1.0, 5.0};
    double mse[3], t_conv[3];
    for (int i = 0; i < 3; ++i) {
        const Run r = run(fixed_gain(kos[i]), SpeedProfile::constant9, 1000.0);
        mse[i] = r.mse(400.0, 1000.0);
        t_conv[i] = r.first_within(0.02);
        // Same roll as Figure 9.1 (amplitude 18-22 deg once developed).
        CHECK(r.max_roll_deg(400, 1000) == Approx(18.3).margin(1.0));
    }
    std::printf("Table 9.2 (constant 9 m/s), MSE of omega_e over 400-1000 s [rad^2/s^2]:\n");
    for (int i = 0; i < 3; ++i) {
        std::printf("  ko = %-4g MSE = %.3e  (first within 2 %% at %.1f s)\n", kos[i], mse[i], t_conv[i]);
    }
    // "the MSE is lower for small gains and higher for large gains"
    CHECK(mse[0] < mse[1]);
    CHECK(mse[1] < mse[2]);
    // "if the value of ko is larger, convergence will start for smaller roll angle
    // amplitudes. Hence, the filter converges faster."
    CHECK(t_conv[2] < t_conv[1]);
    CHECK(t_conv[1] < t_conv[0]);
    // Reproduced values (this build, deterministic: no noise in the thesis' case).
    CHECK(mse[0] == Approx(1.832e-5).epsilon(0.01));
    CHECK(mse[1] == Approx(4.027e-5).epsilon(0.01));
    CHECK(mse[2] == Approx(7.207e-4).epsilon(0.01));
}

TEST_CASE("ch9: Table 9.3, ramp 9 -> 12 m/s over 600-800 s: tracked, same trade-off") {
    const double kos[3] = {0.5, 1.0, 5.0};
    double mse[3];
    for (int i = 0; i < 3; ++i) {
        const Run r = run(fixed_gain(kos[i]), SpeedProfile::ramp9to12, 1000.0);
        mse[i] = r.mse(400.0, 1000.0);
        // "when the surge speed increases, the roll angle amplitude increases" (Fig. 9.2)
        CHECK(r.max_roll_deg(900, 1000) > r.max_roll_deg(400, 600) + 5.0);
        // "The error increases only slightly when the frequency first starts to rise,
        // however the estimate quickly converges again": during the ramp the error stays
        // within 2.5 x its steady ripple before the ramp (observed 1.1-1.8 x: the estimate
        // stays locked), and 100 s after the ramp it is back to that ripple (observed
        // 0.95-1.13 x; the roll is larger at 12 m/s, so is the ripple a little).
        const double steady = r.max_abs_error(400, 600);
        CHECK(r.max_abs_error(600, 800) < 2.5 * steady);
        CHECK(r.max_abs_error(900, 1000) < 1.25 * steady);
    }
    std::printf("Table 9.3 (9 -> 12 m/s over 600-800 s), MSE of omega_e over 400-1000 s:\n");
    for (int i = 0; i < 3; ++i) {
        std::printf("  ko = %-4g MSE = %.3e\n", kos[i], mse[i]);
    }
    CHECK(mse[0] < mse[1]);
    CHECK(mse[1] < mse[2]);
    CHECK(mse[0] == Approx(3.128e-5).epsilon(0.01));
    CHECK(mse[1] == Approx(5.336e-5).epsilon(0.01));
    CHECK(mse[2] == Approx(7.579e-4).epsilon(0.01));
}

TEST_CASE("ch9: switching gain re-converges after the resonance dies, a fixed gain does not") {
    // Figure 9.3: 9 m/s for 1000 s, then 5 m/s in 200 s; ko,1 = 10, ko,2 = 0.5,
    // ko,3 = 100, sigma_r = 8 deg, t_init = 100 s, t_lp = 40 s (the defaults). The "fixed
    // ko" estimator: ko = 10 for 100 s, then 0.5. Both read omega_e as the thesis does:
    // 2 sqrt|theta| while the amplitude is above sigma_r, sqrt|theta| below.
    dtn_aranovskii_params_t sw;
    dtn_aranovskii_default_params(&sw);
    dtn_aranovskii_params_t fx = sw;
    fx.ko3 = fx.ko2;
    const Run a = run(sw, SpeedProfile::slow9to5, 2000.0);
    const Run b = run(fx, SpeedProfile::slow9to5, 2000.0);
    const double mse_a = a.mse(1400.0, 2000.0), mse_b = b.mse(1400.0, 2000.0);
    std::printf(
        "switching case: MSE 400-1000 s %.3e (switching) %.3e (fixed); "
        "1400-2000 s %.3e (switching) %.3e (fixed)\n",
        a.mse(400, 1000), b.mse(400, 1000), mse_a, mse_b);
    // "as long as the ship is still in parametric roll resonance the estimators perform
    // equally well": the gains differ only while the amplitude is below sigma_r, i.e.
    // for the few seconds after t_init while the roll is still building up (7.6 deg at
    // 100 s), then not until about 1100 s: the MSE over 400-1000 s agrees to 5 %.
    CHECK(a.mse(400.0, 1000.0) == Approx(b.mse(400.0, 1000.0)).epsilon(0.05));
    CHECK(a.mse(400.0, 1000.0) < 3e-5);
    // The regime switch: parametric until about 1100 s, direct after.
    const double t_sw = amplitude_crossing(a, sw.sigma_r, 1000.0);
    CHECK(t_sw == Approx(1100.0).margin(30.0));
    for (std::size_t i = 0; i < a.t.size(); ++i) {
        if (a.t[i] > 400.0 && a.t[i] < 1000.0) {
            REQUIRE(a.assumed[i] == DTN_ARANOVSKII_ASSUMED_PARAMETRIC);
        }
        if (a.t[i] > t_sw + 1.0) {
            REQUIRE(a.assumed[i] == DTN_ARANOVSKII_ASSUMED_DIRECT);
        }
    }
    // The switching estimator converges to the new omega_e = 0.5802 rad/s once the roll
    // transient is over: within 1 % for the last 300 s.
    CHECK(a.max_abs_error(1700.0, 2000.0) < 0.01 * 0.5802);
    // The fixed gain (0.5 on a 1.7 deg direct roll: rate 0.5 (0.03/1.34)^2/2 = 1.2e-4 1/s,
    // a time constant of 2.3 h) is still far off at 2000 s.
    CHECK(b.max_abs_error(1900.0, 2000.0) > 0.3 * 0.5802);
    CHECK(mse_b > 1000.0 * mse_a);
}

TEST_CASE("ch9: in head seas (no direct roll) the AUTO estimator reads the free roll after the resonance") {
    // A limitation of the signal-based estimator worth knowing at the bridge: with
    // k_wphi = 0 there is no roll at omega_e once the resonance has died, only the free
    // decay near the natural frequency sqrt(k44 / m44) = 0.353 rad/s (damped: 0.3525),
    // and the "direct" reading sqrt|theta| reports that, not omega_e = 0.58. (Outside the
    // tongue the Hill equation's response also carries omega_e - omega_phi = 0.23 rad/s;
    // the mix reads 0.33 rad/s: within 10 % of omega_phi.)
    dtn_aranovskii_params_t p;
    dtn_aranovskii_default_params(&p);
    dtn_aranovskii_state_t s;
    REQUIRE(dtn_aranovskii_init(&s, &p) == DTN_OK);
    Ch9Ship ship;
    ship.k_wphi = 0.0;
    ship.alpha_wphi = 0.0;
    // Without the direct moment (9.30) would never roll: start at 1 deg instead.
    double x[3] = {1.0 * kDeg, 0.0, 0.0};
    const double h = 0.05;
    dtn_aranovskii_output_t o{};
    for (long i = 1; i <= 36000; ++i) {  // 1800 s
        const double t0 = static_cast<double>(i - 1) * h;
        rk4(x, t0, h, [&](double t, const double* q, double* d) {
            d[0] = q[1];
            d[1] = ship.roll_acceleration(q[0], q[1], q[2]);
            d[2] = ch9_omega_e(SpeedProfile::slow9to5, t);
        });
        if (i % 2 == 0) {
            dtn_aranovskii_step(&s, &p, x[0], &o);
        }
    }
    CHECK(o.assumed == DTN_ARANOVSKII_ASSUMED_DIRECT);
    const double w_free = std::sqrt(ship.k44 / ship.m44 - std::pow(ship.d44 / (2.0 * ship.m44), 2));
    CHECK(o.omega_e == Approx(w_free).epsilon(0.10));
    CHECK(std::fabs(o.omega_e - 0.5802) > 0.2);
}
