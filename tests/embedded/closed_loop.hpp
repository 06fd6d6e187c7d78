// A closed loop without LCM, for the embedded-grade tests: the reduced ship
// (plant::ReducedShip stepped by plant::Rk4) with its plant::SensorSuite,
// and the bridge firmware (dtn_bridge_init / dtn_bridge_step), in the same
// lockstep as the SIL (sil/nodes/plant_node.cpp, bridge_node.cpp):
//   per plant step k (t_k = k dt): the sensors due at k are sampled into the
//   bridge inputs (valid, fresh, utime = t_k); on bridge cycles (every
//   `decimation` steps, and the last step) dtn_bridge_step runs and its
//   command is applied over [t_k, t_k+1); fresh flags are then cleared.
// The scenario mapping mirrors sil/nodes/bridge_params.cpp and
// plant_simulation.cpp for the keys the Chapter 6 scenarios set; every other
// key keeps its default (the SensorSuiteConfig defaults equal the scenario
// defaults). Compiled against whichever firmware build the executable links
// (double, or float with DTN_REAL_IS_FLOAT): dtn_real_t follows it.
#pragma once

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "detune/bridge.h"
#include "detune/plant/reduced_ship.hpp"
#include "detune/plant/rk4.hpp"
#include "detune/plant/sensors.hpp"

namespace detune::embedded_test {

// What a Chapter 6 scenario file (sil/scenarios/ch6-s*.toml) sets.
struct Ch6Scenario {
    const char* name;
    double speed;             // ship.speed, m/s (u_0)
    double initial_roll_deg;  // ship.initial_roll_deg
    double activate_time;     // bridge.activate_time, s (t1)
    double ramp_rate;         // bridge.ramp.rate, rad/s^2 (epsilon)
    double ramp_duration;     // bridge.ramp.duration, s (t2 - t1)
    double max_acceleration;  // bridge.max_acceleration, m/s^2
    double duration = 1000.0; // run.duration, s
};

// Tables 6.2-6.4, with the initial rolls the scenario files chose.
inline const Ch6Scenario kCh6[3] = {
    {"ch6-s1", 7.44, 0.5, 300.0, -1.7889e-4, 288.0, 0.02},
    {"ch6-s2", 7.44, 0.86, 93.0, -1.7889e-4, 288.0, 0.02},
    {"ch6-s3", 6.67, 0.83, 55.0, -3.5778e-4, 144.0, 0.03},
};

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// One bridge cycle as the test sees it.
struct Cycle {
    double t;                        // s
    const dtn_bridge_command_t* command;
    const dtn_bridge_status_t* status;
    dtn_status_t rc;
    const plant::ShipKinematics* truth;  // plant state at t
};

class ClosedLoop {
public:
    static constexpr double kPlantDt = 0.05;  // plant.dt default
    static constexpr double kBridgeHz = 10.0; // bridge.rate_hz default
    static constexpr double kWaveAmplitude = 2.5, kWaveLength = 281.0;  // Table 6.1
    static constexpr double kWaveDirection = kPi;                        // head seas
    static constexpr std::uint64_t kSeed = 1;                            // run.seed default

    explicit ClosedLoop(const Ch6Scenario& sc)
        : sc_(sc),
          ship_(plant::ReducedShipParams{}, plant::RegularWave::make(kWaveAmplitude, kWaveLength, kWaveDirection)),
          x_(ship_.initial_state(sc.speed, 0.0, sc.initial_roll_deg * kDeg)),
          sensors_(plant::SensorSuiteConfig{}, kPlantDt, kSeed) {
        applied_.shaft_speed_setpoint = x_[plant::ReducedShip::ShaftSpeed];
        applied_.rudder_angle_setpoint = 0.0;
        dtn_bridge_default_params(&params_);
        dtn_bridge_set_dt(&params_, static_cast<dtn_real_t>(1.0 / kBridgeHz));
        params_.detuning = DTN_DETUNING_RAMP;
        params_.nominal_speed = static_cast<dtn_real_t>(sc.speed);
        params_.nominal_heading = static_cast<dtn_real_t>(0.0);
        params_.omega_0 = static_cast<dtn_real_t>(std::sqrt(static_cast<double>(params_.gravity) * 2.0 * kPi / kWaveLength));
        params_.wave_direction = static_cast<dtn_real_t>(kWaveDirection);
        params_.supervisor.kind = DTN_ACTIVATION_TIME;
        params_.supervisor.activate_time = static_cast<dtn_real_t>(sc.activate_time);
        params_.ramp.eps = static_cast<dtn_real_t>(sc.ramp_rate);
        params_.ramp.duration = static_cast<dtn_real_t>(sc.ramp_duration);
        params_.speed.u_dot_max = static_cast<dtn_real_t>(sc.max_acceleration);
        inputs_ = dtn_bridge_inputs_t{};
        const dtn_status_t st = dtn_bridge_init(&state_, &params_);
        if (st != DTN_OK)
            throw std::runtime_error(std::string(sc.name) + ": dtn_bridge_init: " + dtn_status_name(st));
    }

    // Runs the whole scenario; on_cycle(const Cycle&) after every bridge cycle.
    // Between cycles, around_step(bool before) brackets each dtn_bridge_step
    // call (the allocation test arms its counter there).
    template <class OnCycle, class Around>
    void run(OnCycle&& on_cycle, Around&& around_step) {
        const auto decimation = static_cast<std::int64_t>(std::llround(1.0 / (kBridgeHz * kPlantDt)));
        const auto steps = static_cast<std::int64_t>(std::llround(sc_.duration / kPlantDt));
        double t = 0.0;
        for (std::int64_t step = 0; step <= steps; ++step) {
            const bool last = step == steps;
            const std::int64_t utime = std::llround(static_cast<double>(step) * kPlantDt * 1e6);
            const plant::ShipKinematics k = ship_.kinematics(x_, t);
            sample(step, utime, k);
            if (step % decimation == 0 || last) {
                inputs_.utime_us = utime;
                dtn_bridge_command_t command{};
                dtn_bridge_status_t status{};
                around_step(true);
                const dtn_status_t rc = dtn_bridge_step(&state_, &params_, &inputs_, &command, &status);
                around_step(false);
                for (dtn_sample_header_t* h : {&inputs_.mru.h, &inputs_.gyro.h, &inputs_.speedlog.h, &inputs_.gnss.h,
                                               &inputs_.shaft.h, &inputs_.rudder.h})
                    h->fresh = false;
                applied_.shaft_speed_setpoint = static_cast<double>(command.shaft_speed_setpoint);
                applied_.rudder_angle_setpoint = static_cast<double>(command.rudder_angle_setpoint);
                on_cycle(Cycle{static_cast<double>(utime) * 1e-6, &command, &status, rc, &k});
            }
            if (!last) {
                rk4_.step(ship_, x_, applied_, t, kPlantDt);
                t = static_cast<double>(step + 1) * kPlantDt;
            }
        }
    }
    template <class OnCycle>
    void run(OnCycle&& on_cycle) {
        run(on_cycle, [](bool) {});
    }

    const dtn_bridge_params_t& params() const { return params_; }

private:
    static void stamp(dtn_sample_header_t& h, std::int64_t utime) {
        h.utime_us = utime;
        h.valid = true;
        h.fresh = true;
    }
    static dtn_real_t r(double v) { return static_cast<dtn_real_t>(v); }

    void sample(std::int64_t step, std::int64_t utime, const plant::ShipKinematics& k) {
        sensors_.sample_due(step, k, [&](const auto& reading) {
            using R = std::decay_t<decltype(reading)>;
            if constexpr (std::is_same_v<R, plant::MruReading>) {
                auto& s = inputs_.mru;
                stamp(s.h, utime);
                s.roll = r(reading.roll);
                s.pitch = r(reading.pitch);
                s.heave = r(reading.heave);
                s.roll_rate = r(reading.roll_rate);
                s.pitch_rate = r(reading.pitch_rate);
                s.yaw_rate = r(reading.yaw_rate);
            } else if constexpr (std::is_same_v<R, plant::GyroReading>) {
                stamp(inputs_.gyro.h, utime);
                inputs_.gyro.heading = r(reading.heading);
            } else if constexpr (std::is_same_v<R, plant::SpeedLogReading>) {
                stamp(inputs_.speedlog.h, utime);
                inputs_.speedlog.speed = r(reading.speed);
            } else if constexpr (std::is_same_v<R, plant::GnssReading>) {
                auto& s = inputs_.gnss;
                stamp(s.h, utime);
                s.north = r(reading.north);
                s.east = r(reading.east);
                s.sog = r(reading.sog);
                s.cog = r(reading.cog);
            } else if constexpr (std::is_same_v<R, plant::ShaftReading>) {
                stamp(inputs_.shaft.h, utime);
                inputs_.shaft.shaft_speed = r(reading.shaft_speed);
            } else if constexpr (std::is_same_v<R, plant::RudderReading>) {
                stamp(inputs_.rudder.h, utime);
                inputs_.rudder.angle = r(reading.angle);
            }
        });
    }

    Ch6Scenario sc_;
    plant::ReducedShip ship_;
    plant::Rk4<plant::ReducedShip> rk4_;
    plant::ReducedShip::State x_;
    plant::SensorSuite sensors_;
    plant::ActuatorInput applied_{};
    dtn_bridge_params_t params_{};
    dtn_bridge_state_t state_{};
    dtn_bridge_inputs_t inputs_{};
};

}  // namespace detune::embedded_test
