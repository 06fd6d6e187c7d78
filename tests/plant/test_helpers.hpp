#pragma once
// Small helpers shared by the plant tests: zero crossings, peaks, line fits, simulation.
#include <cmath>
#include <cstddef>
#include <vector>

#include "detune/plant/angle.hpp"
#include "detune/plant/reduced_ship.hpp"
#include "detune/plant/rk4.hpp"

namespace detune::plant::test {

struct Series {
    std::vector<double> t, y;
};

// Upward zero crossings, linearly interpolated.
inline std::vector<double> up_crossings(const Series& s) {
    std::vector<double> out;
    for (std::size_t i = 1; i < s.y.size(); ++i) {
        if (s.y[i - 1] < 0.0 && s.y[i] >= 0.0) {
            const double f = -s.y[i - 1] / (s.y[i] - s.y[i - 1]);
            out.push_back(s.t[i - 1] + f * (s.t[i] - s.t[i - 1]));
        }
    }
    return out;
}

// Positive local maxima (time, value), refined with a parabola through three samples.
inline Series positive_peaks(const Series& s) {
    Series out;
    for (std::size_t i = 1; i + 1 < s.y.size(); ++i) {
        const double a = s.y[i - 1], b = s.y[i], c = s.y[i + 1];
        if (b > 0.0 && b > a && b >= c) {
            const double den = a - 2.0 * b + c;
            const double d = den != 0.0 ? 0.5 * (a - c) / den : 0.0;  // offset in samples
            out.t.push_back(s.t[i] + d * (s.t[i + 1] - s.t[i]));
            out.y.push_back(b - 0.25 * (a - c) * d);
        }
    }
    return out;
}

// Least-squares slope of y(t) over points with t in [t0, t1].
inline double slope(const std::vector<double>& t, const std::vector<double>& y, double t0, double t1) {
    double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (t[i] < t0 || t[i] > t1) continue;
        n += 1;
        st += t[i];
        sy += y[i];
        stt += t[i] * t[i];
        sty += t[i] * y[i];
    }
    return (n * sty - st * sy) / (n * stt - st * st);
}

// Exponential growth rate of the positive roll peaks over [t0, t1] [1/s].
inline double envelope_rate(const Series& roll, double t0, double t1) {
    Series p = positive_peaks(roll);
    for (double& v : p.y) v = std::log(v);
    return slope(p.t, p.y, t0, t1);
}

// Runs the ship with a constant input and records roll.
inline Series simulate_roll(const ReducedShip& ship, ReducedShip::State x, const ActuatorInput& in, double dt,
                            double t_end) {
    Rk4<ReducedShip> rk;
    Series s;
    const long n = std::lround(t_end / dt);
    s.t.reserve(n + 1);
    s.y.reserve(n + 1);
    for (long i = 0; i <= n; ++i) {
        const double t = i * dt;
        s.t.push_back(t);
        s.y.push_back(x[ReducedShip::Roll]);
        rk.step(ship, x, in, t, dt);
    }
    return s;
}

// Head seas, lambda = Lpp = 281 m, the thesis's parametric-roll wave (Table 6.1).
inline RegularWave head_seas(double amplitude = 2.5) {
    return RegularWave::make(amplitude, 281.0, kPi);
}

// Input that holds the ship's current steady state.
inline ActuatorInput hold(const ReducedShip::State& x) {
    return ActuatorInput{x[ReducedShip::ShaftSpeed], 0.0};
}

}  // namespace detune::plant::test
