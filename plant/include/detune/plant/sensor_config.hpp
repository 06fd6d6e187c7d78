#pragma once
// Rates, noise (1-sigma, Gaussian, white) and quantisation of the ship sensors.
// Noise is added first, then the value is rounded to the quantum (0 = no quantisation).
// rate_hz = 0 disables a sensor (never due). Defaults are typical of merchant-ship kit.
#include "detune/plant/angle.hpp"

namespace detune::plant {

struct MruConfig {  // e.g. a Kongsberg MRU 5 class unit
    double rate_hz = 20.0;
    double angle_noise = 0.02 * kDegToRad;  // roll, pitch [rad]
    double angle_quantum = 0.0;
    double rate_noise = 0.01 * kDegToRad;  // roll/pitch/yaw rates [rad/s]
    double rate_quantum = 0.0;
    double heave_noise = 0.05;  // [m]
    double heave_quantum = 0.0;
};
struct GyroConfig {
    double rate_hz = 10.0;
    double heading_noise = 0.1 * kDegToRad;  // [rad]
    double heading_quantum = 0.0;
};
struct SpeedLogConfig {
    double rate_hz = 2.0;
    double speed_noise = 0.05;    // [m/s]
    double speed_quantum = 0.01;  // [m/s]
};
struct GnssConfig {
    double rate_hz = 1.0;
    double position_noise = 1.5;  // per axis [m]
    double position_quantum = 0.0;
    double sog_noise = 0.05;  // [m/s]
    double sog_quantum = 0.0;
    double cog_noise = 0.3 * kDegToRad;  // [rad]
    double cog_quantum = 0.0;
};
struct ShaftConfig {
    double rate_hz = 10.0;
    double speed_noise = 0.005;  // [rev/s]
    double speed_quantum = 0.0;
};
struct RudderConfig {
    double rate_hz = 10.0;
    double angle_noise = 0.0;
    double angle_quantum = 0.1 * kDegToRad;  // indicator resolution [rad]
};

struct SensorSuiteConfig {
    MruConfig mru;
    GyroConfig gyro;
    SpeedLogConfig speed_log;
    GnssConfig gnss;
    ShaftConfig shaft;
    RudderConfig rudder;
};

}  // namespace detune::plant
