#include "detune/plant/angle.hpp"

#include <cmath>

namespace detune::plant {

double wrap_pi(double angle) {
    // remainder() gives [-pi, pi]; move the -pi end over so the range is (-pi, pi].
    double w = std::remainder(angle, 2.0 * kPi);
    if (w <= -kPi) w += 2.0 * kPi;
    return w;
}

}  // namespace detune::plant
