#pragma once
// The 6-DOF panel-model ship of Chapter 3: (3.8)-(3.12) with quaternion kinematics,
// M = M_RB + M_A and D(nu) of Section 3.2.1, C(nu) from M, gravity (3.12) and the pressure-
// induced generalised force k_p (3.25) integrated over the instantaneously wetted hull every
// evaluation (panel_forces.hpp). Actuators: propeller thrust along x (7.51) with shaft dynamics
// (7.53), a rudder (lift ~ angle x speed^2 at the stern) with steering gear (7.54); or, in the
// generalised_force command mode, surge force and yaw moment directly (the form of (3.15)).
// derivative() allocates nothing; one Rk4<PanelShip> steps it.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "detune/plant/actuators.hpp"
#include "detune/plant/hydrostatics.hpp"
#include "detune/plant/mesh.hpp"
#include "detune/plant/panel_forces.hpp"
#include "detune/plant/reduced_ship.hpp"
#include "detune/plant/ship_kinematics.hpp"
#include "detune/plant/wave_field.hpp"

namespace detune::plant {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Rudder force model (not in the thesis, which uses (3.15) or Nomoto (7.6)): lift
// Y = lift_coefficient u |u| delta at (x, 0, z), so the rudder gives sway force Y, roll moment
// -z Y and yaw moment x Y. With x < 0 a positive delta turns the ship to port (r < 0), the sign
// of the Nomoto gain k_n < 0 of Table 7.1. Default lift_coefficient = 0.5 rho A_r dC_L/dalpha with
// A_r = 55 m^2 (1.65 % of Lpp T) and dC_L/dalpha = 3.0 /rad (aspect ratio ~1.8); propeller race
// and rudder drag neglected.
struct RudderForceParams {
    double lift_coefficient = 0.5 * 1025.0 * 55.0 * 3.0;  // [N s^2 / (m^2 rad)]
    double x = -140.5;  // centre of effort, body frame [m] (the AP for the 281 m ship)
    double z = 5.0;     // [m] below the body origin
};

struct PanelShipParams : PropulsionParams, SteeringGearParams {
    double gravity = 9.81;          // g [m/s^2]
    double water_density = 1025.0;  // rho [kg/m^3] (the thesis' Table 7.1 value)
    double mass = 7.7358e7;         // m [kg] (Section 3.2.1)
    // r_bg [m], body frame (Section 3.2.1). The default hull places it for GM_T = 1.84 m instead
    // (default_hull.hpp, docs/hull.md).
    Eigen::Vector3d cg = Eigen::Vector3d(-3.7486, 0.0, -1.120);
    // J_b [kg m^2] about the body origin (Section 3.2.1).
    Eigen::Matrix3d inertia = Eigen::Vector3d(1.41e10, 3.70e11, 3.70e11).asDiagonal();
    Matrix6d added_mass = section_3_2_1_added_mass();  // M_A
    Matrix6d damping = section_3_2_1_damping();        // linear part of D(nu)
    double surge_quadratic_damping = 2.83e4;           // the 2.83e4 |v1| term of D(nu) [kg/m]
    RudderForceParams rudder;
    PanelForceOptions panels;  // water_density is overwritten with the one above
    // Quaternion norm feedback q_dot += gain (1 - |q|^2) q [1/s]; R(q) uses q/|q| anyway.
    double quaternion_gain = 1.0;
    int equilibrium_max_iterations = 50;

    // M_A of Section 3.2.1, symmetrised: the printed M_A35 = -7.80e8 and M_A53 = -7.83e8 are
    // replaced by their mean -7.815e8 (C(nu) of Section 3.1.2 needs M = M^T).
    static Matrix6d section_3_2_1_added_mass();
    static Matrix6d section_3_2_1_damping();
    // M_RB about the body origin (Section 3.1.2): m and m S(r_bg) off the diagonal, J_b.
    Matrix6d rigid_body_mass() const;
    // Throws std::invalid_argument naming the first non-physical field.
    void validate() const;
};

// The gains of Section 3.2.1 for the surge/yaw PID (3.15).
struct Section321Gains {
    double kp = 7.7358e7, ki = 7.7358e6;                     // surge [N s/m], [N/m]
    double kappa_p = 8.18e11, kappa_d = 0.0, kappa_i = 0.0;  // yaw [N m/rad], [N m s/rad], [N m/(rad s)]
};

enum class CommandMode { actuators, generalised_force };

struct PanelShipInput {
    CommandMode mode = CommandMode::actuators;
    double shaft_speed_setpoint = 0.0;   // actuators: n_p,d [rev/s] (clamped)
    double rudder_angle_setpoint = 0.0;  // actuators: delta_r,d [rad] (clamped)
    double surge_force = 0.0;            // generalised_force: tau_c,1 [N]
    double yaw_moment = 0.0;             // generalised_force: tau_c,6 [N m]

    static PanelShipInput actuators(const ActuatorInput& a) {
        PanelShipInput i;
        i.shaft_speed_setpoint = a.shaft_speed_setpoint;
        i.rudder_angle_setpoint = a.rudder_angle_setpoint;
        return i;
    }
    static PanelShipInput generalised_force(double surge_force, double yaw_moment) {
        PanelShipInput i;
        i.mode = CommandMode::generalised_force;
        i.surge_force = surge_force;
        i.yaw_moment = yaw_moment;
        return i;
    }
};

class PanelShip {
  public:
    enum Index : int {
        North,
        East,
        Down,  // p^n of the body origin [m], NED
        Qw,
        Qx,
        Qy,
        Qz,  // unit quaternion body -> NED
        U,
        V,
        W,
        P,
        Q,
        R,              // nu = [u v w p q r] body frame [m/s, rad/s]
        ShaftSpeed,     // n_p [rev/s]
        Rudder,         // delta_r [rad]
        YawContinuous,  // integral of psi_dot (3.11): unwrapped heading for logs [rad]
        kStates
    };
    using State = Eigen::Matrix<double, kStates, 1>;
    using Input = PanelShipInput;

    // Validates; solves the calm-water equilibrium (throws std::runtime_error if it does not
    // converge). Sizes every work array.
    PanelShip(const Mesh& hull, const PanelShipParams& params, const WaveField& waves);

    State derivative(const State& x, const Input& u, double t) const;

    // Calm-water static equilibrium (heave, pitch, roll of the solve) plus `roll` [rad], heading
    // `heading`, surge `speed` >= 0, the steady shaft speed (thrust = D11(u) u), rudder 0, at the
    // NED origin. In actuators mode throws std::invalid_argument if that shaft speed is outside
    // the shaft limits; in generalised_force mode it is clamped to them.
    State initial_state(double speed, double heading, double roll = 0.0,
                        CommandMode mode = CommandMode::actuators) const;

    ShipKinematics kinematics(const State& x, double t) const;
    Eigen::Vector3d euler(const State& x) const;      // [phi, theta, psi], psi in (-pi, pi]
    double continuous_heading(const State& x) const;  // psi unwrapped with YawContinuous
    static Eigen::Matrix3d rotation(const State& x);  // R(q / |q|), body -> NED

    // (3.29) for the dominant wave component: w - k (cos b, sin b) . (N_dot, E_dot) [rad/s];
    // for calm water, 0.
    double encounter_frequency(const State& x) const;
    // sqrt(k44 / m44): k44 = rho g nabla GM_T of the calm-water equilibrium, m44 = J_b11 + M_A44.
    double natural_roll_frequency() const;
    double roll_stiffness() const { return k44_; }
    double roll_inertia() const { return m44_; }

    double surge_resistance(double u) const;  // D11(u) u [N] (Section 3.2.1)
    double steady_shaft_speed(double speed) const;
    Eigen::Vector3d rudder_force(double rudder_angle, double u) const;  // [Y, K, N]

    // Generalised forces in the body frame (moments about the body origin).
    const Vector6d& last_pressure_force() const { return last_kp_; }  // k_p of the last derivative()
    const Vector6d& last_restoring_force() const { return last_k_; }  // k = k_p - k_g, same call
    Vector6d pressure_force(const State& x, double t) const;          // k_p at x (one panel evaluation)
    Vector6d restoring_force(const State& x, double t) const;         // k = k_p - k_g at x
    Vector6d gravity_force(const State& x) const;                     // k_g (3.12)
    // Wave elevation at the body origin [m] and phase of the dominant component there [rad].
    double wave_elevation(const State& x, double t) const;
    double wave_phase(const State& x, double t) const;

    const Equilibrium& equilibrium() const { return eq_; }
    const Matrix6d& mass_matrix() const { return M_; }
    const PanelShipParams& params() const { return p_; }
    const PanelForceModel& panels() const { return panels_; }
    const WaveField& waves() const { return panels_.waves(); }

  private:
    PanelShipParams p_;
    Propulsion propulsion_;
    PanelForceModel panels_;
    Equilibrium eq_;
    Matrix6d M_, Minv_;
    double k44_, m44_;
    mutable Vector6d last_kp_ = Vector6d::Zero(), last_k_ = Vector6d::Zero();
};

// The surge/yaw PID (3.15) with the Section 3.2.1 gains: returns the generalised_force input
// holding u_d and psi_d. Its integrals are its own state, advanced by step() once per plant step.
class SurgeYawPid {
  public:
    explicit SurgeYawPid(const Section321Gains& g = {}) : g_(g) {}
    // Starts the surge integral at the value that holds `resistance` [N] at u = u_d.
    void preload_surge(double resistance) { iu_ = -resistance / g_.ki; }
    PanelShipInput command(double u, double u_d, double psi, double psi_d, double r) const;
    void step(double u, double u_d, double psi, double psi_d, double dt);

  private:
    Section321Gains g_;
    double iu_ = 0.0, ipsi_ = 0.0;
};

}  // namespace detune::plant
