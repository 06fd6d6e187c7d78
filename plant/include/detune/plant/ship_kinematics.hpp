#pragma once
// Model-independent snapshot of the ship's motion: what the sensors read.

namespace detune::plant {

struct ShipKinematics {
    double time;                             // [s]
    double north, east, down;                // NED position of the body origin [m]
    double roll, pitch, heading;             // Euler angles (Fossen zyx) [rad]; heading in (-pi, pi]
    double surge, sway, heave_rate;          // body-frame velocities u, v, w [m/s]
    double roll_rate, pitch_rate, yaw_rate;  // body-frame angular rates p, q, r [rad/s]
    double sog, cog;                         // speed [m/s] and course [rad, (-pi, pi]] over ground
    double shaft_speed;                      // propeller shaft speed [rev/s]
    double rudder_angle;                     // actual rudder deflection [rad]
};

}  // namespace detune::plant
