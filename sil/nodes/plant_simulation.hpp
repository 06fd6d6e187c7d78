// What the plant node needs of a ship model: step it under an actuator
// command, read its kinematics for the sensors and its truth for the log.
// The reduced model implements it now; the 6-DOF panel model will too.
#pragma once

#include "detune/plant/reduced_ship.hpp"
#include "detune/plant/rk4.hpp"
#include "detune/plant/ship_kinematics.hpp"

#include <memory>

namespace detune::sil {

class Scenario;

struct PlantTruth {
    double eta[6];  // north, east, down, roll, pitch, yaw
    double nu[6];   // u, v, w, p, q, r
    double shaft_speed, rudder_angle;
    double omega_e, omega_0, omega_phi;
    double wave_phase, wave_elevation, roll_moment;
    double k[6];  // restoring generalised force k = k_p - k_g, body frame (reduced model: k4 only)
};

// What the plant executes over a step: actuator set-points, or (generalised-force
// mode, (3.15)) a surge force and a yaw moment.
struct PlantCommand {
    plant::ActuatorInput actuators{};
    bool generalised_force = false;
    double surge_force = 0.0, yaw_moment = 0.0;
};

class PlantSimulation {
  public:
    virtual ~PlantSimulation() = default;
    // Advance from time() to time() + dt under `command` held constant.
    virtual void step(const PlantCommand& command, double dt) = 0;
    virtual bool supports_generalised_force() const = 0;
    virtual double time() const = 0;
    virtual plant::ShipKinematics kinematics() const = 0;
    virtual PlantTruth truth() const = 0;
    virtual double natural_roll_frequency() const = 0;
    // The set-points that hold the initial state (what the plant applies before the first command).
    virtual plant::ActuatorInput holding_command() const = 0;
};

// Builds the model the scenario names (plant.model); throws ScenarioError on bad values.
std::unique_ptr<PlantSimulation> make_plant_simulation(const Scenario& scenario);

}  // namespace detune::sil
