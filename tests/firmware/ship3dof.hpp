// A small surge-roll-yaw ship for the closed-loop tests of the Chapter 7
// detuning controllers: the 3-DOF model of thesis Section 7.1 with Table 7.1,
// written from the thesis independently of plant/ and of the firmware:
//   surge (7.1)  (m - a11) u' = x_|u|u |u| u + tau_1c + tau_1e   (x_u = 0, ITTC line)
//   roll  (7.4)  (Ix - a44) phi'' - k_p phi' - k_|p|p |phi'| phi' + rho g V GM_m phi
//                + rho g V GM_a cos(int omega_e) phi + k_phi3 phi^3 = 0
//   yaw   (7.6)  t_n r' + r = k_n delta (+ t_n sigma(t), a yaw-acceleration disturbance)
//   propeller (7.51)-(7.53) with T_p,n = 20 s; rudder servo (7.54), t_delta = 5 s,
//   encounter frequency (7.16), head seas beta_nw = pi at psi = 0.
// Header only (the tests' CMakeLists globs *.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>

namespace ship3 {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

struct Params {
    // Table 7.1
    double Ix = 1.4014e10, a44 = -2.17e9, kpp = -2.99e8, kp = -3.20e8;
    double rho = 1025.0, g = 9.81, vol = 76468.0, GMm = 1.91, GMa = 0.84, kphi3 = 2.9740e9;
    double m = 7.6654e7, a11 = -7.746e6, xu = 0.0, S = 11800.0, kf = 0.1, lpp = 281.0, nu = 1.519e-6;
    double tn = -160.15, kn = -0.1986;
    double omega0 = 0.4353, beta = kPi;
    // Section 7.5.2 / 7.5.3
    double tp = 0.1, wf = 0.1, D = 8.0, alpha1 = 0.4243, alpha2 = -0.9435, Tpn = 20.0;
    double tdelta = 5.0;
    double delta_max = 35.0 * kDeg;   // rudder stops
    double n_max = 3.0, n_min = 0.0;  // shaft limits, rev/s
    double omega_phi() const { return std::sqrt(rho * g * vol * GMm / (Ix - a44)); }
    double kw() const { return omega0 * omega0 / g; }
    double omega_e(double u, double psi) const { return omega0 - kw() * u * std::cos(beta - psi); }
    double xuu(double u) const {
        const double rn = std::max(std::fabs(u) * lpp / nu, 1e6);
        const double l = std::log10(rn) - 2.0;
        return -0.5 * rho * S * (1.0 + kf) * 0.075 / (l * l);
    }
    double thrust(double n, double u) const  // effective thrust (7.51)
    {
        const double tnn = rho * std::pow(D, 4) * alpha1, tnv = rho * std::pow(D, 3) * alpha2;
        return (1.0 - tp) * (tnn * std::fabs(n) * n + tnv * std::fabs(n) * (1.0 - wf) * u);
    }
};

// x = [u, n, phi, p, psi, r, delta, theta_e]
struct Ship {
    Params P;
    double x[8] = {7.5, 0.0, 1.0 * kDeg, 0.0, 0.0, 0.0, 0.0, 0.0};
    double t = 0.0;
    std::function<double(double)> yaw_disturbance = [](double) { return 0.0; };    // sigma(t), rad/s^2
    std::function<double(double)> surge_disturbance = [](double) { return 0.0; };  // tau_1e(t), N

    void deriv(const double* s, double tt, double n_d, double delta_d, double* ds) const {
        const Params& p = P;
        const double u = s[0], n = s[1], phi = s[2], pr = s[3], psi = s[4], r = s[5], de = s[6];
        ds[0] = (p.xu * u + p.xuu(u) * std::fabs(u) * u + p.thrust(n, u) + surge_disturbance(tt)) / (p.m - p.a11);
        ds[1] = (std::clamp(n_d, p.n_min, p.n_max) - n) / p.Tpn;
        const double rgv = p.rho * p.g * p.vol;
        ds[2] = pr;
        ds[3] = (p.kp * pr + p.kpp * std::fabs(pr) * pr - rgv * p.GMm * phi - rgv * p.GMa * std::cos(s[7]) * phi -
                 p.kphi3 * phi * phi * phi) /
                (p.Ix - p.a44);
        ds[4] = r;
        ds[5] = (p.kn * de - r) / p.tn + yaw_disturbance(tt);
        ds[6] = (std::clamp(delta_d, -p.delta_max, p.delta_max) - de) / p.tdelta;
        ds[7] = p.omega_e(u, psi);
    }
    // RK4 over h with the commands held.
    void step(double h, double n_d, double delta_d) {
        double k1[8], k2[8], k3[8], k4[8], tmp[8];
        deriv(x, t, n_d, delta_d, k1);
        for (int i = 0; i < 8; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
        deriv(tmp, t + 0.5 * h, n_d, delta_d, k2);
        for (int i = 0; i < 8; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
        deriv(tmp, t + 0.5 * h, n_d, delta_d, k3);
        for (int i = 0; i < 8; ++i) tmp[i] = x[i] + h * k3[i];
        deriv(tmp, t + h, n_d, delta_d, k4);
        for (int i = 0; i < 8; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        t += h;
    }
    // Shaft speed that holds speed u in calm water.
    double steady_shaft(double u) const {
        double lo = 0.0, hi = 5.0;
        for (int i = 0; i < 100; ++i) {
            const double mid = 0.5 * (lo + hi);
            (P.thrust(mid, u) + P.xuu(u) * u * u > 0.0 ? hi : lo) = mid;
        }
        return 0.5 * (lo + hi);
    }
    double u() const { return x[0]; }
    double phi() const { return x[2]; }
    double psi() const { return x[4]; }
    double r() const { return x[5]; }
    double omega_e() const { return P.omega_e(x[0], x[4]); }
};

}  // namespace ship3
