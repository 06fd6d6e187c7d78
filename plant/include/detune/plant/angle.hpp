#pragma once
// Angle helpers shared by the plant models and sensors.

namespace detune::plant {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegToRad = kPi / 180.0;

// Wrap an angle to (-pi, pi] (compass-style heading/course output of sensors).
double wrap_pi(double angle);

}  // namespace detune::plant
