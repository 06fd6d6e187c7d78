// The simulated ships of the thesis' observer case studies, written out in the tests
// (small RK4, prescribed speed) so that each case is exactly the one the thesis states:
//   - Chapter 8 (Section 8.2): roll (8.2) with the Table 7.1 coefficients (+ the cubic
//     spring of (7.4) so the resonance saturates), surge from the reference model
//     (8.21)-(8.24), a second-order wave disturbance (8.20) on the speed, sensor noise;
//   - Chapter 9 (Section 9.2): roll (9.27) with the Table 9.1 coefficients at a
//     prescribed speed profile, noise-free as in the thesis.
// Header only (the CMake glob takes *.cpp).
#pragma once

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "detune/plant/reduced_ship_params.hpp"

namespace obstest {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kG = 9.81;
constexpr double kOmega0 = 0.4684;                      // rad/s, Sections 8.2 and 9.2 / Table 9.1
constexpr double kWaveNumber = kOmega0 * kOmega0 / kG;  // k_w = omega_0^2 / g = 0.022365 rad/m

template <std::size_t N, class F>
void rk4(double (&x)[N], double t, double h, F f) {
    double k1[N], k2[N], k3[N], k4[N], tmp[N];
    f(t, x, k1);
    for (std::size_t i = 0; i < N; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
    f(t + 0.5 * h, tmp, k2);
    for (std::size_t i = 0; i < N; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
    f(t + 0.5 * h, tmp, k3);
    for (std::size_t i = 0; i < N; ++i) tmp[i] = x[i] + h * k3[i];
    f(t + h, tmp, k4);
    for (std::size_t i = 0; i < N; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

// ---------------------------------------------------------------------------------------
// Chapter 8

// Roll (8.2) of the gm law (7.3)-(7.4) with the Table 7.1 values (the project's
// ReducedShipParams defaults), linear damping k_p only (the EKF's model is linear in
// phi_dot), plus the cubic spring k_phi3 of (7.4):
//   m44 phi'' + d44 phi' + gamma2 (1 + gamma1 cos(theta)) phi + k3 phi^3 = 0,
//   theta' = omega_e(t) = omega_0 + k_w u(t)         (head seas, (8.4)).
// omega_phi = sqrt(gamma2 / m44) = 0.3012 rad/s, so 5.66 m/s (omega_e = 0.595) is
// omega_e / omega_phi = 1.975: "about twice the natural roll frequency" (Section 8.2).
struct Ch8Ship {
    double m44, d44, gamma2, gamma1, k3, m11, d11;
    Ch8Ship() {
        const detune::plant::ReducedShipParams p;
        m44 = p.roll_inertia - p.added_inertia_roll;                        // 1.6184e10
        d44 = -p.roll_damping_linear;                                       // 3.20e8
        gamma2 = p.water_density * p.gravity * p.displacement * p.gm_mean;  // rho g nabla GM_m
        gamma1 = p.gm_amplitude / p.gm_mean;                                // GM_a / GM_m = 0.4398
        k3 = p.gm_cubic;                                                    // 2.974e9
        m11 = p.mass - p.added_mass_surge;                                  // 8.44e7
        d11 = 5.73e4;  // linear surge damping of (8.3) (ITTC secant at 5.66 m/s); it cancels
                       // out of the speed profile (8.24) with the feed-forward (8.23)
    }
};

// One sample of the Chapter 8 simulation (at the bridge rate).
struct Ch8Sample {
    double t;
    double roll, roll_rate, speed_true, omega_e_true;  // truth
    double roll_meas, rate_meas, speed_meas;           // sensors
    bool speed_fresh;
    double tau_surge;  // tau_1c of (8.23), N
};

// The Section 8.2 case: the ship accelerates from 5 m/s to u_r = 5.66 m/s through the
// reference model (8.21) (omega_u,l = 0.1 rad/s, zeta_u = 1), the controller (8.23) makes
// u follow u_d exactly (8.24); the wave surge disturbance (8.20) (zeta_w = 0.1,
// sigma_w = 0.139: 0.03 m/s rms at omega_0) is added to the speed after integration and
// enters omega_e; MRU (roll 0.02 deg, rate 0.01 deg/s at 10 Hz) and speed log (0.05 m/s at
// 2 Hz) noise as the project's sensor defaults. Initial roll (8.26): 2 pi/90 rad,
// pi/90 rad/s. `speed_after` (at t > t_change) lets the ship slow down later (extension).
class Ch8Case {
  public:
    explicit Ch8Case(unsigned seed = 1, double u_r = 5.66, double t_change = 1e9, double u_after = 5.66)
        : rng_(seed), u_r_(u_r), t_change_(t_change), u_after_(u_after) {
        x_[0] = 2.0 * kPi / 90.0;  // (8.26)
        x_[1] = kPi / 90.0;
        x_[2] = 0.0;  // excitation phase theta
        x_[3] = 5.0;  // u_d
        x_[4] = 0.0;  // u_d'
        x_[5] = 5.0;  // u (follows u_d)
        x_[6] = 0.0;  // wave filter (8.20) states
        x_[7] = 0.0;
    }
    const Ch8Ship ship;
    double relative_heading_cos = -1.0;  // cos(beta_w - psi): -1 = head seas (8.4)

    // Advances 0.1 s (two RK4 steps of 0.05 s) and returns the sample at the new time.
    Ch8Sample next() {
        for (int i = 0; i < 2; ++i) {
            white_ = normal_(rng_) / std::sqrt(kH);  // unit-PSD white noise, held over the step
            const double t0 = t_;
            rk4(x_, t0, kH, [this](double t, const double* s, double* d) { derivative(t, s, d); });
            t_ = t0 + kH;
        }
        ++k_;
        Ch8Sample o{};
        o.t = t_;
        o.roll = x_[0];
        o.roll_rate = x_[1];
        o.speed_true = speed(x_);
        o.omega_e_true = omega_e(o.speed_true);
        o.roll_meas = o.roll + normal_(rng_) * 0.02 * kDeg;
        o.rate_meas = o.roll_rate + normal_(rng_) * 0.01 * kDeg;
        o.speed_fresh = (k_ % 5 == 0);
        o.speed_meas = o.speed_true + normal_(rng_) * 0.05;
        o.tau_surge = ship.m11 * (x_[4] + ship.d11 / ship.m11 * x_[3]);  // (8.23)
        return o;
    }

  private:
    static constexpr double kH = 0.05;
    static constexpr double kZetaW = 0.1, kSigmaW = 0.139, kOmegaU = 0.1;

    double speed(const double* s) const { return s[5] + 2.0 * kZetaW * kOmega0 * kSigmaW * s[7]; }
    double omega_e(double u) const {
        return std::fabs(kOmega0 - kWaveNumber * u * relative_heading_cos);  // (7.16)
    }
    void derivative(double t, const double* s, double* d) const {
        const Ch8Ship& p = ship;
        const double u_r = (t > t_change_) ? u_after_ : u_r_;
        d[0] = s[1];
        d[1] =
            -(p.d44 * s[1] + p.gamma2 * (1.0 + p.gamma1 * std::cos(s[2])) * s[0] + p.k3 * s[0] * s[0] * s[0]) / p.m44;
        d[2] = omega_e(speed(s));
        d[3] = s[4];  // (8.21)
        d[4] = kOmegaU * kOmegaU * (u_r - s[3]) - 2.0 * kOmegaU * s[4];
        d[5] = s[4] - p.d11 / p.m11 * (s[5] - s[3]);  // (8.24)
        d[6] = s[7];                                  // (8.20)
        d[7] = -kOmega0 * kOmega0 * s[6] - 2.0 * kZetaW * kOmega0 * s[7] + white_;
    }

    std::mt19937_64 rng_;
    std::normal_distribution<double> normal_{0.0, 1.0};
    double x_[8]{};
    double t_ = 0.0;
    long k_ = 0;
    double white_ = 0.0;
    double u_r_, t_change_, u_after_;
};

// ---------------------------------------------------------------------------------------
// Chapter 9

// Roll (9.27) with Table 9.1: m44 = 1.41e10 (Table 9.1; see test_ch9_aranovskii.cpp for
// why not the project's 1.63e10), the other coefficients those of the project's plant
// (ReducedShipParams: d44, k44, k_phi_t, alpha_phi, k_phi3, alpha_wphi = Table 9.1) and
// k_wphi = 8.627e7 (Table 9.1, psi = 10 deg). omega_e = omega_0 + k_w u (head-sea Doppler:
// 9 m/s gives the thesis' 0.6697 rad/s; with cos(10 deg) it would be 0.6666).
struct Ch9Ship {
    double m44, d44, k44, k_phi_t, alpha_phi, k3, k_wphi, alpha_wphi;
    explicit Ch9Ship(double m44_ = 1.41e10) {
        const detune::plant::ReducedShipParams p;
        m44 = m44_;
        d44 = p.d44;
        k44 = p.k44;
        k_phi_t = p.k_phi_t;
        alpha_phi = p.alpha_phi;
        k3 = p.k_phi3;
        k_wphi = 8.627e7;
        alpha_wphi = p.alpha_wphi;
    }
    // phi'' of (9.27) at (phi, phi', theta).
    double roll_acceleration(double phi, double p, double theta) const {
        return (k_wphi * std::sin(theta + alpha_wphi) - d44 * p - (k44 + k_phi_t * std::cos(theta + alpha_phi)) * phi -
                k3 * phi * phi * phi) /
               m44;
    }
};

enum class SpeedProfile {
    constant9,  // 9 m/s (Table 9.2 case)
    ramp9to12,  // 9 m/s, linear to 12 m/s over 600-800 s (Table 9.3 case)
    slow9to5    // 9 m/s for 1000 s, then to 5 m/s in 200 s (switching case)
};

inline double profile_speed(SpeedProfile p, double t) {
    switch (p) {
        case SpeedProfile::constant9:
            return 9.0;
        case SpeedProfile::ramp9to12:
            return t < 600.0 ? 9.0 : (t > 800.0 ? 12.0 : 9.0 + 3.0 * (t - 600.0) / 200.0);
        case SpeedProfile::slow9to5:
            return t < 1000.0 ? 9.0 : (t > 1200.0 ? 5.0 : 9.0 - 4.0 * (t - 1000.0) / 200.0);
    }
    return 9.0;
}

inline double ch9_omega_e(SpeedProfile p, double t) {
    return kOmega0 + kWaveNumber * profile_speed(p, t);
}

// Roll of (9.27) from (9.30) (phi = phi' = 0: the direct moment starts it), sampled at
// 10 Hz (the thesis' 10 Hz fixed step), integrated by RK4 at 0.05 s; theta = integral of
// omega_e (9.28). Calls sample(t, phi) at t = 0.1, 0.2, ..., t_end.
template <class F>
void simulate_ch9(const Ch9Ship& ship, SpeedProfile prof, double t_end, F sample) {
    double x[3] = {0.0, 0.0, 0.0};
    const double h = 0.05;
    const long n = static_cast<long>(std::lround(t_end / h));
    for (long i = 1; i <= n; ++i) {
        const double t0 = static_cast<double>(i - 1) * h;
        rk4(x, t0, h, [&](double t, const double* s, double* d) {
            d[0] = s[1];
            d[1] = ship.roll_acceleration(s[0], s[1], s[2]);
            d[2] = ch9_omega_e(prof, t);
        });
        if (i % 2 == 0) {
            sample(static_cast<double>(i) * h, x[0]);
        }
    }
}

}  // namespace obstest
