#pragma once
// The one fixed-step integrator for every plant model: classical 4th-order Runge-Kutta.
#include <Eigen/Core>

namespace detune::plant {

// Model requirements: typedefs State (an Eigen vector) and Input, and
//   State derivative(const State& x, const Input& u, double t) const;
// The input is held constant over the step (zero-order hold, as the bridge commands are).
// Stage vectors are members, so step() allocates nothing for fixed-size States; for
// dynamic-size States construct with the dimension so they are sized once here.
template <class Model>
class Rk4 {
  public:
    using State = typename Model::State;
    using Input = typename Model::Input;

    Rk4() = default;
    explicit Rk4(Eigen::Index n) {
        k1_.resize(n);
        k2_.resize(n);
        k3_.resize(n);
        k4_.resize(n);
        tmp_.resize(n);
    }

    // Advances x from t to t + dt in place.
    void step(const Model& m, State& x, const Input& u, double t, double dt) {
        const double h2 = 0.5 * dt;
        k1_ = m.derivative(x, u, t);
        tmp_ = x + h2 * k1_;
        k2_ = m.derivative(tmp_, u, t + h2);
        tmp_ = x + h2 * k2_;
        k3_ = m.derivative(tmp_, u, t + h2);
        tmp_ = x + dt * k3_;
        k4_ = m.derivative(tmp_, u, t + dt);
        x += (dt / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
    }

  private:
    State k1_, k2_, k3_, k4_, tmp_;
};

}  // namespace detune::plant
