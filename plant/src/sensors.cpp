#include "detune/plant/sensors.hpp"

#include <cmath>
#include <string>

#include "detune/plant/angle.hpp"
#include "require.hpp"

namespace detune::plant {

namespace {

// Plant steps per sample; 0 for a disabled sensor (rate 0).
std::int64_t decimation(const char* field, double rate_hz, double dt) {
    detail::require_nonnegative(field, rate_hz);
    if (rate_hz == 0.0) return 0;
    const double ratio = 1.0 / (rate_hz * dt);
    const double n = std::round(ratio);
    detail::require(n >= 1.0 && std::abs(ratio - n) <= 1e-9, field,
                    "1/(rate_hz * plant_dt) must be an integer >= 1 (within 1e-9)", rate_hz);
    return static_cast<std::int64_t>(n);
}

void check(const SensorSuiteConfig& c) {
    using detail::require_nonnegative;
    require_nonnegative("MruConfig.angle_noise", c.mru.angle_noise);
    require_nonnegative("MruConfig.angle_quantum", c.mru.angle_quantum);
    require_nonnegative("MruConfig.rate_noise", c.mru.rate_noise);
    require_nonnegative("MruConfig.rate_quantum", c.mru.rate_quantum);
    require_nonnegative("MruConfig.heave_noise", c.mru.heave_noise);
    require_nonnegative("MruConfig.heave_quantum", c.mru.heave_quantum);
    require_nonnegative("GyroConfig.heading_noise", c.gyro.heading_noise);
    require_nonnegative("GyroConfig.heading_quantum", c.gyro.heading_quantum);
    require_nonnegative("SpeedLogConfig.speed_noise", c.speed_log.speed_noise);
    require_nonnegative("SpeedLogConfig.speed_quantum", c.speed_log.speed_quantum);
    require_nonnegative("GnssConfig.position_noise", c.gnss.position_noise);
    require_nonnegative("GnssConfig.position_quantum", c.gnss.position_quantum);
    require_nonnegative("GnssConfig.sog_noise", c.gnss.sog_noise);
    require_nonnegative("GnssConfig.sog_quantum", c.gnss.sog_quantum);
    require_nonnegative("GnssConfig.cog_noise", c.gnss.cog_noise);
    require_nonnegative("GnssConfig.cog_quantum", c.gnss.cog_quantum);
    require_nonnegative("ShaftConfig.speed_noise", c.shaft.speed_noise);
    require_nonnegative("ShaftConfig.speed_quantum", c.shaft.speed_quantum);
    require_nonnegative("RudderConfig.angle_noise", c.rudder.angle_noise);
    require_nonnegative("RudderConfig.angle_quantum", c.rudder.angle_quantum);
}

double plant_dt_checked(double dt) {
    detail::require_positive("SensorSuite.plant_dt", dt);
    return dt;
}

// Noisy, quantised angle wrapped to (-pi, pi].
double angle_reading(double truth, GaussianNoise& n, double sigma, double quantum) {
    return wrap_pi(quantise(wrap_pi(truth + n.sample(sigma)), quantum));
}

}  // namespace

SensorSuite::SensorSuite(const SensorSuiteConfig& config, double plant_dt, std::uint64_t seed)
    : cfg_(config),
      dec_mru_(decimation("MruConfig.rate_hz", config.mru.rate_hz, plant_dt_checked(plant_dt))),
      dec_gyro_(decimation("GyroConfig.rate_hz", config.gyro.rate_hz, plant_dt)),
      dec_speed_log_(decimation("SpeedLogConfig.rate_hz", config.speed_log.rate_hz, plant_dt)),
      dec_gnss_(decimation("GnssConfig.rate_hz", config.gnss.rate_hz, plant_dt)),
      dec_shaft_(decimation("ShaftConfig.rate_hz", config.shaft.rate_hz, plant_dt)),
      dec_rudder_(decimation("RudderConfig.rate_hz", config.rudder.rate_hz, plant_dt)),
      n_mru_(mix_seed(seed, 0)),
      n_gyro_(mix_seed(seed, 1)),
      n_speed_log_(mix_seed(seed, 2)),
      n_gnss_(mix_seed(seed, 3)),
      n_shaft_(mix_seed(seed, 4)),
      n_rudder_(mix_seed(seed, 5)) {
    check(cfg_);
}

MruReading SensorSuite::read_mru(const ShipKinematics& k) {
    const MruConfig& c = cfg_.mru;
    // Fixed draw order: roll, pitch, heave, roll rate, pitch rate, yaw rate.
    MruReading r{};
    r.roll = quantise(k.roll + n_mru_.sample(c.angle_noise), c.angle_quantum);
    r.pitch = quantise(k.pitch + n_mru_.sample(c.angle_noise), c.angle_quantum);
    r.heave = quantise(k.down + n_mru_.sample(c.heave_noise), c.heave_quantum);
    r.roll_rate = quantise(k.roll_rate + n_mru_.sample(c.rate_noise), c.rate_quantum);
    r.pitch_rate = quantise(k.pitch_rate + n_mru_.sample(c.rate_noise), c.rate_quantum);
    r.yaw_rate = quantise(k.yaw_rate + n_mru_.sample(c.rate_noise), c.rate_quantum);
    return r;
}

GyroReading SensorSuite::read_gyro(const ShipKinematics& k) {
    const GyroConfig& c = cfg_.gyro;
    return GyroReading{angle_reading(k.heading, n_gyro_, c.heading_noise, c.heading_quantum)};
}

SpeedLogReading SensorSuite::read_speed_log(const ShipKinematics& k) {
    const SpeedLogConfig& c = cfg_.speed_log;
    // No current (thesis Assumption 2): speed through water = surge speed.
    return SpeedLogReading{quantise(k.surge + n_speed_log_.sample(c.speed_noise), c.speed_quantum)};
}

GnssReading SensorSuite::read_gnss(const ShipKinematics& k) {
    const GnssConfig& c = cfg_.gnss;
    GnssReading r{};
    r.north = quantise(k.north + n_gnss_.sample(c.position_noise), c.position_quantum);
    r.east = quantise(k.east + n_gnss_.sample(c.position_noise), c.position_quantum);
    r.sog = quantise(k.sog + n_gnss_.sample(c.sog_noise), c.sog_quantum);
    r.cog = angle_reading(k.cog, n_gnss_, c.cog_noise, c.cog_quantum);
    return r;
}

ShaftReading SensorSuite::read_shaft(const ShipKinematics& k) {
    const ShaftConfig& c = cfg_.shaft;
    return ShaftReading{quantise(k.shaft_speed + n_shaft_.sample(c.speed_noise), c.speed_quantum)};
}

RudderReading SensorSuite::read_rudder(const ShipKinematics& k) {
    const RudderConfig& c = cfg_.rudder;
    return RudderReading{quantise(k.rudder_angle + n_rudder_.sample(c.angle_noise), c.angle_quantum)};
}

}  // namespace detune::plant
