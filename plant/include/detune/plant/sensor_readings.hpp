#pragma once
// What each ship sensor publishes, SI units and radians.

namespace detune::plant {

struct MruReading {                          // motion reference unit
    double roll, pitch;                      // [rad]
    double heave;                            // [m], positive down (NED)
    double roll_rate, pitch_rate, yaw_rate;  // body rates [rad/s]
};
struct GyroReading {  // gyro compass
    double heading;   // [rad], wrapped to (-pi, pi]
};
struct SpeedLogReading {
    double speed;  // speed through water along the hull [m/s]
};
struct GnssReading {
    double north, east;  // NED position [m]
    double sog;          // speed over ground [m/s]
    double cog;          // course over ground [rad], wrapped to (-pi, pi]
};
struct ShaftReading {    // shaft tachometer
    double shaft_speed;  // [rev/s]
};
struct RudderReading {  // rudder angle indicator
    double angle;       // [rad]
};

}  // namespace detune::plant
