#pragma once
// Reduced-order ship: surge (7.1), roll (7.4) | (4.10) | (4.11), Nomoto yaw (7.6), with
// propeller (7.51)-(7.53) and rudder (7.54) dynamics, moving in NED along its heading
// (sway neglected, (7.14)), excited by one regular wave through the encounter frequency (7.16).
#include <Eigen/Core>

#include "detune/plant/actuators.hpp"
#include "detune/plant/reduced_ship_params.hpp"
#include "detune/plant/regular_wave.hpp"
#include "detune/plant/ship_kinematics.hpp"

namespace detune::plant {

struct ActuatorInput {
    double shaft_speed_setpoint;   // n_p,d [rev/s], clamped to [shaft_speed_min, shaft_speed_max]
    double rudder_angle_setpoint;  // delta_r,d [rad], clamped to +-rudder_angle_max
};

class ReducedShip {
  public:
    enum Index : int {
        North,           // [m] NED
        East,            // [m] NED
        Heading,         // psi [rad], continuous (not wrapped) so it integrates smoothly
        Surge,           // u [m/s]
        YawRate,         // r [rad/s]
        Roll,            // phi [rad]
        RollRate,        // p [rad/s]
        ShaftSpeed,      // n_p [rev/s]
        Rudder,          // delta_r [rad]
        WavePhase,       // integral of the true omega_e dt [rad]; 0 at the initial state
        OmegaEFiltered,  // omega_e,f [rad/s], low-pass of omega_e (used by the mathieu law)
        kStates
    };
    using State = Eigen::Matrix<double, kStates, 1>;
    using Input = ActuatorInput;

    // Validates both; throws std::invalid_argument naming the bad field.
    ReducedShip(const ReducedShipParams& params, const RegularWave& wave);

    State derivative(const State& x, const Input& u, double t) const;

    // Steady straight-line state at forward speed `speed` [m/s] (>= 0) on `heading` [rad]
    // with roll angle `roll` [rad]: shaft speed = steady_shaft_speed(speed), rudder 0, yaw
    // rate 0, roll rate 0, position 0, wave phase 0, omega_e,f = omega_e.
    // Throws std::invalid_argument if that shaft speed is outside the shaft limits.
    State initial_state(double speed, double heading, double roll) const;

    // True encounter frequency (7.16) from the state's u and psi [rad/s].
    double encounter_frequency(const State& x) const;
    // omega_phi of the active roll law [rad/s]: sqrt(rho g nabla GM_m / (Ix - a44)) for gm,
    // sqrt(kappa1 / m44) for heading (5.1),
    // sqrt(k44 / m44) otherwise.
    double natural_roll_frequency() const;
    // Shaft speed [rev/s] giving zero surge acceleration at forward speed `speed` >= 0 (positive
    // root of (7.1) with (7.51)); NOT clamped to the shaft limits. Throws for speed < 0.
    double steady_shaft_speed(double speed) const;
    // Roll spring torque of the active law [N m], the k_4 of (4.12)-(4.13) (linear time-varying
    // term plus cubic term); excludes damping and the direct wave moment.
    double restoring_moment(const State& x, double t) const;
    // Direct wave roll moment k_wphi sin(. + alpha_wphi) of (9.27)/(9.29) [N m]; 0 for gm.
    double wave_roll_moment(const State& x, double t) const;
    // Heading relative to the waves [rad], the psi of Chapter 5: 0 in head seas, +-pi/2 in beam
    // seas, positive with the waves coming from starboard (wrap(psi - beta_w - pi)).
    double relative_heading(const State& x) const;
    // Surge forces of (7.1) [N]: effective thrust (1 - t_p) T_p (7.51) and damping.
    double effective_thrust(double shaft_speed, double u) const;
    double surge_damping_force(double u) const;  // (x_u + x_|u|u |u|) u, <= 0 for u >= 0
    double x_uu(double u) const;                 // ITTC x_|u|u(u) [kg/m]

    // Sensor snapshot; pitch, heave and sway are zero in this model, sog = |u|, cog = heading.
    ShipKinematics kinematics(const State& x, double t) const;

    const ReducedShipParams& params() const { return p_; }
    const RegularWave& wave() const { return wave_; }

  private:
    double amplitude_ratio() const;  // zeta0 / reference_wave_amplitude

    ReducedShipParams p_;
    RegularWave wave_;
    // Derived constants, computed once.
    double surge_mass_;                           // m - a11
    Propulsion propulsion_;                       // (7.51)-(7.53)
    double roll_mass_gm_;                         // Ix - a44
    double rho_g_nabla_;                          // rho g nabla
    double k_phi_t_eff_, gm_a_eff_, k_wphi_eff_;  // scaled by zeta0 / reference amplitude
    HeadingRollParams heading_;                   // p_.heading_law(): the functions of the heading law (5.1)
    double heading_ratio_;                        // zeta0 / heading_.reference_wave_amplitude (kappa2, kappa5)
};

}  // namespace detune::plant
