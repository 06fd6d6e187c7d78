// Helpers shared by the firmware unit tests (header only: the tests'
// CMakeLists globs *.cpp, so this file is not a test of its own).
#pragma once

#include <cmath>
#include <complex>
#include <functional>
#include <vector>

namespace fwtest {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Gain and phase of a sampled sinusoid y[k] relative to sin(w k dt), by
// projection on sin/cos over `n` samples that span a whole number of periods
// (then the projection of a pure sinusoid is exact, no leakage).
struct GainPhase {
    double gain;
    double phase;  // rad
};

inline GainPhase project(const std::vector<double>& y, double w, double dt, std::size_t k0) {
    double s = 0.0, c = 0.0;
    for (std::size_t i = 0; i < y.size(); ++i) {
        const double t = static_cast<double>(k0 + i) * dt;
        s += y[i] * std::sin(w * t);
        c += y[i] * std::cos(w * t);
    }
    const double n = static_cast<double>(y.size());
    s *= 2.0 / n;
    c *= 2.0 / n;
    // y = A sin(wt + p) = A cos p sin wt + A sin p cos wt
    return {std::hypot(s, c), std::atan2(c, s)};
}

// Runs `step` on sin(w k dt) for `settle` samples, then projects the next
// `periods` whole periods (w must be 2 pi / (M dt) for an integer M).
inline GainPhase frequency_response(const std::function<double(double)>& step, double w, double dt, std::size_t settle,
                                    std::size_t samples) {
    for (std::size_t k = 0; k < settle; ++k) {
        step(std::sin(w * static_cast<double>(k) * dt));
    }
    std::vector<double> y;
    y.reserve(samples);
    for (std::size_t k = settle; k < settle + samples; ++k) {
        y.push_back(step(std::sin(w * static_cast<double>(k) * dt)));
    }
    return project(y, w, dt, settle);
}

// One classical RK4 step of x' = f(x) for a small fixed-size state.
template <std::size_t N, class F>
void rk4(double (&x)[N], double h, F f) {
    double k1[N], k2[N], k3[N], k4[N], tmp[N];
    f(x, k1);
    for (std::size_t i = 0; i < N; ++i) tmp[i] = x[i] + 0.5 * h * k1[i];
    f(tmp, k2);
    for (std::size_t i = 0; i < N; ++i) tmp[i] = x[i] + 0.5 * h * k2[i];
    f(tmp, k3);
    for (std::size_t i = 0; i < N; ++i) tmp[i] = x[i] + h * k3[i];
    f(tmp, k4);
    for (std::size_t i = 0; i < N; ++i) x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

}  // namespace fwtest
