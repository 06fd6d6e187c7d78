// Rk4: fourth-order convergence on problems with known solutions.
#include <catch2/catch.hpp>
#include <cmath>

#include "detune/plant/rk4.hpp"

using detune::plant::Rk4;

namespace {

struct NoInput {};

// x'' = -w^2 x, solution cos(w t).
struct Oscillator {
    using State = Eigen::Matrix<double, 2, 1>;
    using Input = NoInput;
    double w = 1.3;
    State derivative(const State& x, const Input&, double) const { return State(x[1], -w * w * x[0]); }
};

// x' = -x + sin t: exercises the stage times; x(0) = 0 -> x = (sin t - cos t + e^-t) / 2.
struct Forced {
    using State = Eigen::Matrix<double, 1, 1>;
    using Input = NoInput;
    State derivative(const State& x, const Input&, double t) const { return State(-x[0] + std::sin(t)); }
};

template <class M>
double error_at(const M& m, typename M::State x, double t_end, int steps, double (*exact)(double)) {
    Rk4<M> rk;
    const double dt = t_end / steps;
    for (int i = 0; i < steps; ++i) rk.step(m, x, NoInput{}, i * dt, dt);
    return std::abs(x[0] - exact(t_end));
}

}  // namespace

TEST_CASE("rk4: error ratio 16 when halving dt (linear oscillator)", "[rk4]") {
    Oscillator m;
    auto exact = [](double t) { return std::cos(1.3 * t); };
    const double e1 = error_at(m, Oscillator::State(1.0, 0.0), 10.0, 500, exact);
    const double e2 = error_at(m, Oscillator::State(1.0, 0.0), 10.0, 1000, exact);
    // RK4 on an oscillator: phase error T w (w dt)^4 / 120 (order 4) plus amplitude error
    // T w (w dt)^5 / 144 (order 5) of opposite sign here, so the ratio is 16 (1 - O(w dt)):
    // 15.6 at w dt = 0.026 (13.8 at 0.13). Errors ~5e-8 are far above round-off (~1e-14);
    // [15, 17] still rejects order 3 (8) and order 5 (32).
    CHECK(e1 / e2 == Approx(16.0).margin(1.0));
    CHECK(e1 < 1e-6);  // T w (w dt)^4 / 120 |sin(13)| ~ 2e-8
}

TEST_CASE("rk4: error ratio 16 when halving dt (time-dependent forcing)", "[rk4]") {
    Forced m;
    auto exact = [](double t) { return 0.5 * (std::sin(t) - std::cos(t) + std::exp(-t)); };
    const double e1 = error_at(m, Forced::State(0.0), 5.0, 50, exact);
    const double e2 = error_at(m, Forced::State(0.0), 5.0, 100, exact);
    // Wrong stage times would degrade this to order 1-2 (ratio 2-4); dt = 0.1 keeps the
    // O(dt^2) correction to the ratio at a few percent.
    CHECK(e1 / e2 == Approx(16.0).margin(1.5));
}

TEST_CASE("rk4: state is a fixed-size Eigen vector (no allocation in step)", "[rk4]") {
    STATIC_REQUIRE(Oscillator::State::SizeAtCompileTime == 2);
    // A dynamic-size model sizes its stage vectors once at construction.
    Rk4<Oscillator> rk(2);
    Oscillator m;
    Oscillator::State x(1.0, 0.0);
    rk.step(m, x, NoInput{}, 0.0, 1e-3);
    CHECK(x[0] == Approx(std::cos(1.3e-3)).epsilon(1e-14));  // RK4 local error ~ (w dt)^5/120
}
