#pragma once
// Propeller (7.51)-(7.53) and steering gear (7.54): one piece serving both the reduced ship
// (reduced_ship.hpp) and the 6-DOF panel ship (panel_ship.hpp).
#include <string>

#include "detune/plant/angle.hpp"

namespace detune::plant {

// Propeller and shaft of the 281 m container ship (Section 7.4, Table 7.1).
struct PropulsionParams {
    double thrust_deduction = 0.1;      // t_p [-]
    double wake_fraction = 0.1;         // w_f [-]
    double propeller_diameter = 8.0;    // D_p [m]
    double alpha1 = 0.4243;             // T_|n|n = rho D^4 alpha1 (7.52)
    double alpha2 = -0.9435;            // T_|n|va = rho D^3 alpha2 (7.52)
    double shaft_time_constant = 20.0;  // T_p,n [s] (7.53)
    double shaft_speed_min = 0.0;       // set-point clamp [rev/s]
    double shaft_speed_max = 2.5;       // set-point clamp [rev/s]

    // Throws std::invalid_argument naming "<owner>.<field>".
    void validate_propulsion(const std::string& owner) const;
};

// Steering gear (7.54): first order towards the clamped set-point, rate-limited.
struct SteeringGearParams {
    double rudder_time_constant = 5.0;           // t_delta [s]
    double rudder_angle_max = 35.0 * kDegToRad;  // |delta| limit, set-point clamp [rad]
    double rudder_rate_max = 2.3 * kDegToRad;    // |delta_dot| limit [rad/s]

    void validate_steering(const std::string& owner) const;
};

// Thrust and shaft dynamics; the parameters are validated by their owner.
class Propulsion {
  public:
    Propulsion(const PropulsionParams& p, double water_density);
    // Effective thrust (1 - t_p) T_p (7.51) [N] at shaft speed n [rev/s] and surge speed u [m/s].
    double effective_thrust(double shaft_speed, double u) const;
    // n_p_dot of (7.53) with the set-point clamped to [shaft_speed_min, shaft_speed_max].
    double shaft_acceleration(double shaft_speed, double setpoint) const;
    // Shaft speed n >= 0 whose effective thrust at forward speed u >= 0 equals `thrust` >= 0
    // (positive root of (7.51)); not clamped.
    double shaft_speed_for_thrust(double thrust, double u) const;
    const PropulsionParams& params() const { return p_; }

  private:
    PropulsionParams p_;
    double t_nn_, t_nva_;  // (7.52)
};

// delta_dot of (7.54): (clamp(set-point) - delta) / t_delta, limited to +-rudder_rate_max.
double rudder_rate(const SteeringGearParams& p, double rudder_angle, double setpoint);

}  // namespace detune::plant
