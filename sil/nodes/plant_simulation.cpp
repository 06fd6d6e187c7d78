#include "plant_simulation.hpp"

#include "scenario/scenario.hpp"

#include <cmath>
#include <stdexcept>

namespace detune::sil {
namespace {

plant::RollLaw roll_law_of(const std::string& name) {
    if (name == "gm") return plant::RollLaw::gm;
    if (name == "mathieu") return plant::RollLaw::mathieu;
    return plant::RollLaw::timevarying;
}

class ReducedShipSimulation final : public PlantSimulation {
public:
    ReducedShipSimulation(const plant::ReducedShipParams& params, const plant::RegularWave& wave, double speed,
                          double heading, double roll)
        : ship_(params, wave), x_(ship_.initial_state(speed, heading, roll)) {
        holding_.shaft_speed_setpoint = x_[plant::ReducedShip::ShaftSpeed];
        holding_.rudder_angle_setpoint = 0.0;
    }

    void step(const plant::ActuatorInput& command, double dt) override {
        rk4_.step(ship_, x_, command, t_, dt);
        t_ += dt;
        last_command_ = command;
    }
    double time() const override { return t_; }
    plant::ShipKinematics kinematics() const override { return ship_.kinematics(x_, t_); }
    double natural_roll_frequency() const override { return ship_.natural_roll_frequency(); }
    plant::ActuatorInput holding_command() const override { return holding_; }

    PlantTruth truth() const override {
        using I = plant::ReducedShip;
        const auto k = ship_.kinematics(x_, t_);
        PlantTruth out{};
        out.eta[0] = k.north;
        out.eta[1] = k.east;
        out.eta[2] = k.down;
        out.eta[3] = k.roll;
        out.eta[4] = k.pitch;
        out.eta[5] = x_[I::Heading];
        out.nu[0] = k.surge;
        out.nu[1] = k.sway;
        out.nu[2] = k.heave_rate;
        out.nu[3] = k.roll_rate;
        out.nu[4] = k.pitch_rate;
        out.nu[5] = k.yaw_rate;
        out.shaft_speed = k.shaft_speed;
        out.rudder_angle = k.rudder_angle;
        out.omega_e = ship_.encounter_frequency(x_);
        out.omega_0 = ship_.wave().omega0();
        out.omega_phi = ship_.natural_roll_frequency();
        out.wave_phase = x_[I::WavePhase];
        out.wave_elevation = ship_.wave().elevation(t_, k.north, k.east);
        out.roll_moment = ship_.restoring_moment(x_, t_);
        return out;
    }

private:
    plant::ReducedShip ship_;
    plant::Rk4<plant::ReducedShip> rk4_;
    plant::ReducedShip::State x_;
    plant::ActuatorInput holding_{}, last_command_{};
    double t_ = 0.0;
};

}  // namespace

std::unique_ptr<PlantSimulation> make_plant_simulation(const Scenario& s) {
    plant::ReducedShipParams params;
    params.roll_law = roll_law_of(s.string("plant.roll_law"));
    params.omega_e_filter_time_constant = s.real("plant.mathieu_filter_time");
    params.m44 = s.real("plant.m44");
    params.k_wphi = s.real("plant.direct_roll_moment");
    params.alpha_wphi = s.real("plant.direct_roll_phase");
    try {
        const auto wave = plant::RegularWave::make(s.real("waves.amplitude"), s.real("waves.length"),
                                                   s.radians("waves.direction_deg"), s.radians("waves.phase_deg"));
        return std::make_unique<ReducedShipSimulation>(params, wave, s.real("ship.speed"), s.radians("ship.heading_deg"),
                                                       s.radians("ship.initial_roll_deg"));
    } catch (const std::invalid_argument& e) {
        throw ScenarioError(s.source() + ": the plant rejects this scenario: " + e.what());
    }
}

}  // namespace detune::sil
