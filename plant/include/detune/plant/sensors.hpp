#pragma once
// The ship's sensor suite: each sensor samples ShipKinematics at its own rate, which must be
// an integer divisor of the plant rate, and adds its own seeded noise and quantisation.
#include <cstdint>

#include "detune/plant/gaussian_noise.hpp"
#include "detune/plant/sensor_config.hpp"
#include "detune/plant/sensor_readings.hpp"
#include "detune/plant/ship_kinematics.hpp"

namespace detune::plant {

class SensorSuite {
  public:
    // Throws std::invalid_argument (naming the field) if plant_dt <= 0, a rate is negative or
    // above the plant rate, 1/(rate dt) is not an integer within 1e-9, or a noise/quantum is
    // negative. Each sensor's generator is seeded with mix_seed(seed, index) in the fixed order
    // MRU, gyro, speed log, GNSS, shaft, rudder, so a run repeats exactly for the same seed.
    SensorSuite(const SensorSuiteConfig& config, double plant_dt, std::uint64_t seed);

    // A sensor publishes at the plant steps where step % decimation == 0 (so at step 0).
    bool mru_due(std::int64_t step) const { return due(step, dec_mru_); }
    bool gyro_due(std::int64_t step) const { return due(step, dec_gyro_); }
    bool speed_log_due(std::int64_t step) const { return due(step, dec_speed_log_); }
    bool gnss_due(std::int64_t step) const { return due(step, dec_gnss_); }
    bool shaft_due(std::int64_t step) const { return due(step, dec_shaft_); }
    bool rudder_due(std::int64_t step) const { return due(step, dec_rudder_); }

    // Plant steps per sample (0 = disabled).
    std::int64_t mru_decimation() const { return dec_mru_; }
    std::int64_t gyro_decimation() const { return dec_gyro_; }
    std::int64_t speed_log_decimation() const { return dec_speed_log_; }
    std::int64_t gnss_decimation() const { return dec_gnss_; }
    std::int64_t shaft_decimation() const { return dec_shaft_; }
    std::int64_t rudder_decimation() const { return dec_rudder_; }

    // Take one sample (advances that sensor's noise sequence). Call only when due to keep runs
    // comparable; nothing stops you calling them otherwise.
    MruReading read_mru(const ShipKinematics& k);
    GyroReading read_gyro(const ShipKinematics& k);
    SpeedLogReading read_speed_log(const ShipKinematics& k);
    GnssReading read_gnss(const ShipKinematics& k);
    ShaftReading read_shaft(const ShipKinematics& k);
    RudderReading read_rudder(const ShipKinematics& k);

    // Reads every sensor due at `step` in the fixed order MRU, gyro, speed log, GNSS, shaft,
    // rudder and passes each reading to sink(reading) (overload the sink per reading type).
    template <class F>
    void sample_due(std::int64_t step, const ShipKinematics& k, F&& sink) {
        if (mru_due(step)) sink(read_mru(k));
        if (gyro_due(step)) sink(read_gyro(k));
        if (speed_log_due(step)) sink(read_speed_log(k));
        if (gnss_due(step)) sink(read_gnss(k));
        if (shaft_due(step)) sink(read_shaft(k));
        if (rudder_due(step)) sink(read_rudder(k));
    }

    const SensorSuiteConfig& config() const { return cfg_; }

  private:
    static bool due(std::int64_t step, std::int64_t dec) { return dec > 0 && step % dec == 0; }

    SensorSuiteConfig cfg_;
    std::int64_t dec_mru_, dec_gyro_, dec_speed_log_, dec_gnss_, dec_shaft_, dec_rudder_;
    GaussianNoise n_mru_, n_gyro_, n_speed_log_, n_gnss_, n_shaft_, n_rudder_;
};

}  // namespace detune::plant
