// A closed loop without LCM, for the embedded-grade tests and the bridge-cycle
// benchmark: the reduced ship (plant::ReducedShip stepped by plant::Rk4) with
// its plant::SensorSuite, and the bridge firmware (dtn_bridge_init /
// dtn_bridge_step), in the same lockstep as the SIL
// (sil/nodes/plant_node.cpp, bridge_node.cpp):
//   per plant step k (t_k = k dt): the sensors due at k are sampled into the
//   bridge inputs (valid, fresh, utime = t_k); on bridge cycles (every
//   `decimation` steps, and the last step) dtn_bridge_step runs and its
//   command is applied over [t_k, t_k+1); fresh flags are then cleared.
// The scenario mapping mirrors sil/nodes/bridge_params.cpp and
// plant_simulation.cpp for the keys the Chapter 6 and 7 scenario files
// (sil/scenarios/ch6-s*.toml, ch7-*.toml) set; every other key keeps its
// default (the SensorSuiteConfig defaults equal the scenario defaults).
// Compiled against whichever firmware build the executable links (double, or
// float with DTN_REAL_IS_FLOAT): dtn_real_t follows it.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <iterator>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "detune/bridge.h"
#include "detune/plant/reduced_ship.hpp"
#include "detune/plant/rk4.hpp"
#include "detune/plant/sensors.hpp"

namespace detune::embedded_test {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// What a scenario file sets (the keys of sil/scenarios/ch6-s*.toml and ch7-*.toml).
struct Scenario {
    const char* name;
    dtn_detuning_kind_t law;   // bridge.detuning
    double speed;              // ship.speed, m/s (u_0)
    double initial_roll_deg;   // ship.initial_roll_deg
    double wave_length;        // waves.length, m (amplitude 2.5 m, head seas: all of them)
    plant::RollLaw roll_law;   // plant.roll_law
    double omega_phi;          // bridge.omega_phi, rad/s
    bool activate_on_roll;     // bridge.activation = "roll" (else "time")
    double activate_roll_deg;  // bridge.activate_roll_deg
    double activate_time;      // bridge.activate_time, s (t1)
    double ramp_rate;          // bridge.ramp.rate, rad/s^2 (epsilon)
    double ramp_duration;      // bridge.ramp.duration, s (t2 - t1)
    double max_acceleration;   // bridge.max_acceleration, m/s^2
    double duration;           // run.duration, s
};

// Chapter 6 (Tables 6.1-6.4, with the initial rolls the scenario files chose): the ramp law,
// activated at t1, on the time-varying roll law of Table 6.1 (lambda 281 m).
inline Scenario ch6(const char* name, double speed, double roll_deg, double t1, double eps, double t21,
                    double max_acc) {
    return {name, DTN_DETUNING_RAMP, speed, roll_deg, 281.0, plant::RollLaw::timevarying, 0.32797, false, 3.0, t1, eps,
            t21,  max_acc,           1000.0};
}
inline const Scenario kCh6[3] = {
    ch6("ch6-s1", 7.44, 0.5, 300.0, -1.7889e-4, 288.0, 0.02),
    ch6("ch6-s2", 7.44, 0.86, 93.0, -1.7889e-4, 288.0, 0.02),
    ch6("ch6-s3", 6.67, 0.83, 55.0, -3.5778e-4, 144.0, 0.03),
};

// Chapter 7 (sil/scenarios/ch7-es.toml, ch7-es-lcm-l1.toml, ch7-mpc.toml): the Table 7.1 ship on the gm roll
// law, lambda 325.3 m, omega_phi 0.3012 rad/s, the law switched on when the roll amplitude
// first exceeds 3 deg, 1200 s.
inline Scenario ch7(const char* name, dtn_detuning_kind_t law, double speed) {
    return {name, law, speed, 0.5, 325.3, plant::RollLaw::gm, 0.3012, true, 3.0, 0.0, 0.0, 0.0, 0.02, 1200.0};
}
inline const Scenario kCh7[2] = {
    ch7("ch7-es", DTN_DETUNING_ES, 7.5),
    ch7("ch7-es-lcm", DTN_DETUNING_ES_LCM, 7.0),
};

// The laws by the names the scenario files use (bridge.detuning).
inline const char* law_name(dtn_detuning_kind_t law) {
    switch (law) {
        case DTN_DETUNING_NONE:
            return "none";
        case DTN_DETUNING_RAMP:
            return "ramp";
        case DTN_DETUNING_ES:
            return "es";
        case DTN_DETUNING_ES_LCM:
            return "es_lcm";
        case DTN_DETUNING_MPC:
            return "mpc";
        default:
            return "?";
    }
}

// Every closed-loop scenario of the embedded tests: Chapter 6 (the ramp), then Chapter 7 (the
// seekers and the NMPC).
inline std::vector<Scenario> all_scenarios() {
    std::vector<Scenario> v(std::begin(kCh6), std::end(kCh6));
    v.insert(v.end(), std::begin(kCh7), std::end(kCh7));
    v.push_back(ch7("ch7-mpc", DTN_DETUNING_MPC, 7.5));
    return v;
}

// One bridge cycle as the test sees it.
struct Cycle {
    double t;  // s
    const dtn_bridge_command_t* command;
    const dtn_bridge_status_t* status;
    dtn_status_t rc;
    const plant::ShipKinematics* truth;  // plant state at t
};

class ClosedLoop {
  public:
    static constexpr double kPlantDt = 0.05;         // plant.dt default
    static constexpr double kBridgeHz = 10.0;        // bridge.rate_hz default
    static constexpr double kWaveAmplitude = 2.5;    // Tables 6.1, 7.1
    static constexpr double kWaveDirection = kPi;    // head seas
    static constexpr double kHeadingBandDeg = 25.0;  // bridge.allocation.heading_band_deg
    static constexpr std::uint64_t kSeed = 1;        // run.seed default

    // seed: of the sensor noise (run.seed); another seed is another noise realisation.
    explicit ClosedLoop(const Scenario& sc, std::uint64_t seed = kSeed)
        : sc_(sc),
          ship_(ship_params(sc), plant::RegularWave::make(kWaveAmplitude, sc.wave_length, kWaveDirection)),
          x_(ship_.initial_state(sc.speed, 0.0, sc.initial_roll_deg * kDeg)),
          sensors_(plant::SensorSuiteConfig{}, kPlantDt, seed) {
        applied_.shaft_speed_setpoint = x_[plant::ReducedShip::ShaftSpeed];
        applied_.rudder_angle_setpoint = 0.0;
        // As sil/nodes/bridge_params.cpp maps the scenario.
        dtn_bridge_default_params(&params_);
        dtn_bridge_set_dt(&params_, static_cast<dtn_real_t>(1.0 / kBridgeHz));
        params_.detuning = sc.law;
        params_.omega_phi = r(sc.omega_phi);
        params_.nominal_speed = r(sc.speed);
        params_.nominal_heading = r(0.0);
        params_.omega_0 = r(std::sqrt(static_cast<double>(params_.gravity) * 2.0 * kPi / sc.wave_length));
        params_.wave_direction = r(kWaveDirection);
        params_.supervisor.kind = sc.activate_on_roll ? DTN_ACTIVATION_ROLL : DTN_ACTIVATION_TIME;
        params_.supervisor.activate_roll = r(sc.activate_roll_deg * kDeg);
        params_.supervisor.activate_time = r(sc.activate_time);
        params_.ramp.eps = r(sc.ramp_rate);
        params_.ramp.duration = r(sc.ramp_duration);
        params_.speed.u_dot_max = r(sc.max_acceleration);
        params_.allocation.psi_dev_max = r(kHeadingBandDeg * kDeg);
        params_.speed_law = dtn_bridge_default_speed_law(sc.law);  // bridge.speed_law = "auto"
        params_.heading_law = sc.law == DTN_DETUNING_ES_LCM
                                  ? DTN_HEADING_LAW_L1
                                  : DTN_HEADING_LAW_PD;  // ch7-es-lcm-l1.toml: heading_law = "l1"
        dtn_bridge_derive_params(&params_);
        inputs_ = dtn_bridge_inputs_t{};
        const dtn_status_t st = dtn_bridge_init(&state_, &params_);
        if (st != DTN_OK) throw std::runtime_error(std::string(sc.name) + ": dtn_bridge_init: " + dtn_status_name(st));
    }

    // Runs the whole scenario; on_cycle(const Cycle&) after every bridge cycle.
    // Between cycles, around_step(bool before) brackets each dtn_bridge_step
    // call (the allocation test arms its counter there).
    template <class OnCycle, class Around>
    void run(OnCycle&& on_cycle, Around&& around_step) {
        const auto decimation = static_cast<std::int64_t>(std::llround(1.0 / (kBridgeHz * kPlantDt)));
        const auto steps = static_cast<std::int64_t>(std::llround(sc_.duration / kPlantDt));
        double t = 0.0;
        stop_ = false;
        for (std::int64_t step = 0; step <= steps && !stop_; ++step) {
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
    // Ends run() after the current cycle (from on_cycle): a benchmark that has what it measures.
    void stop() { stop_ = true; }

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

    static plant::ReducedShipParams ship_params(const Scenario& sc) {
        plant::ReducedShipParams p;
        p.roll_law = sc.roll_law;
        return p;
    }

    Scenario sc_;
    plant::ReducedShip ship_;
    plant::Rk4<plant::ReducedShip> rk4_;
    plant::ReducedShip::State x_;
    plant::SensorSuite sensors_;
    plant::ActuatorInput applied_{};
    dtn_bridge_params_t params_{};
    dtn_bridge_state_t state_{};
    dtn_bridge_inputs_t inputs_{};
    bool stop_ = false;
};

}  // namespace detune::embedded_test
