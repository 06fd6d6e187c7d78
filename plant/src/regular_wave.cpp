#include "detune/plant/regular_wave.hpp"

#include <cmath>

#include "detune/plant/angle.hpp"
#include "require.hpp"

namespace detune::plant {

using detail::require_finite;
using detail::require_nonnegative;
using detail::require_positive;

RegularWave RegularWave::make(double amplitude, double length, double direction, double phase, double gravity) {
    RegularWave w{amplitude, length, direction, phase, gravity};
    w.validate();
    return w;
}

void RegularWave::validate() const {
    require_nonnegative("RegularWave.amplitude", amplitude);
    require_positive("RegularWave.length", length);
    require_finite("RegularWave.direction", direction);
    require_finite("RegularWave.phase", phase);
    require_positive("RegularWave.gravity", gravity);
}

double RegularWave::wave_number() const {
    return 2.0 * kPi / length;
}

double RegularWave::omega0() const {
    return std::sqrt(gravity * wave_number());
}

double RegularWave::elevation(double t, double north, double east) const {
    const double k = wave_number();
    return amplitude *
           std::cos(omega0() * t - k * north * std::cos(direction) - k * east * std::sin(direction) + phase);
}

double RegularWave::encounter_frequency(double u, double psi) const {
    // (7.16) with omega0^2 / g = k_w (7.13).
    return omega0() - wave_number() * u * std::cos(direction - psi);
}

}  // namespace detune::plant
