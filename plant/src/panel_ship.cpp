#include "detune/plant/panel_ship.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

#include "detune/plant/angle.hpp"
#include "require.hpp"

namespace detune::plant {

using detail::require;
using detail::require_finite;
using detail::require_nonnegative;
using detail::require_positive;

Matrix6d PanelShipParams::section_3_2_1_added_mass() {
    Matrix6d m;
    m << 0, 0, 0, 0, 0, 0, 0, 7.59e7, 0, 6.43e7, 0, -1.04e9, 0, 0, 7.80e7, 0, -7.815e8, 0, 0, 6.43e7, 0, 2.20e9, 0,
        -9.08e9, 0, 0, -7.815e8, 0, 3.39e11, 0, 0, -1.04e9, 0, -9.08e9, 0, 4.48e11;
    return m;
}

Matrix6d PanelShipParams::section_3_2_1_damping() {
    Matrix6d d;
    d << 5.66e3, 0, 0, 0, 0, 0, 0, 3.31e7, 0, 1.50e7, 0, 1.22e8, 0, 0, 4.66e7, 0, -1.05e9, 0, 0, 1.50e7, 0, 2.48e8, 0,
        -2.27e9, 0, 0, -4.03e8, 0, 2.73e11, 0, 0, -5.03e8, 0, -2.79e9, 0, 1.35e11;
    return d;
}

namespace {
Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
    Eigen::Matrix3d s;
    s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
    return s;
}
}  // namespace

Matrix6d PanelShipParams::rigid_body_mass() const {
    Matrix6d m = Matrix6d::Zero();
    m.topLeftCorner<3, 3>() = mass * Eigen::Matrix3d::Identity();
    m.topRightCorner<3, 3>() = -mass * skew(cg);
    m.bottomLeftCorner<3, 3>() = mass * skew(cg);
    m.bottomRightCorner<3, 3>() = inertia;
    return m;
}

void PanelShipParams::validate() const {
    const std::string o = "PanelShipParams";
    require_positive("PanelShipParams.gravity", gravity);
    require_positive("PanelShipParams.water_density", water_density);
    require_positive("PanelShipParams.mass", mass);
    require(cg.allFinite(), "PanelShipParams.cg", "must be finite", 0.0);
    require(inertia.allFinite() &&
                (inertia - inertia.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * inertia.cwiseAbs().maxCoeff(),
            "PanelShipParams.inertia", "must be finite and symmetric", 0.0);
    require(inertia.llt().info() == Eigen::Success, "PanelShipParams.inertia", "must be positive definite", 0.0);
    require(added_mass.allFinite() && (added_mass - added_mass.transpose()).cwiseAbs().maxCoeff() <=
                                          1e-9 * std::max(1.0, added_mass.cwiseAbs().maxCoeff()),
            "PanelShipParams.added_mass", "must be finite and symmetric", 0.0);
    const Matrix6d m = rigid_body_mass() + added_mass;
    require(m.llt().info() == Eigen::Success, "PanelShipParams.added_mass", "M_RB + M_A must be positive definite",
            0.0);
    require(damping.allFinite(), "PanelShipParams.damping", "must be finite", 0.0);
    require_nonnegative("PanelShipParams.surge_quadratic_damping", surge_quadratic_damping);
    require_finite("PanelShipParams.rudder.lift_coefficient", rudder.lift_coefficient);
    require_finite("PanelShipParams.rudder.x", rudder.x);
    require_finite("PanelShipParams.rudder.z", rudder.z);
    require(std::isfinite(quaternion_gain) && quaternion_gain >= 0.0 && quaternion_gain <= 20.0,
            "PanelShipParams.quaternion_gain", "must be in [0, 20] (RK4 stability at dt 0.05 s)", quaternion_gain);
    require(equilibrium_max_iterations >= 1 && equilibrium_max_iterations <= 1000,
            "PanelShipParams.equilibrium_max_iterations", "must be in [1, 1000]", equilibrium_max_iterations);
    validate_propulsion(o);
    validate_steering(o);
}

namespace {
PanelForceOptions with_density(PanelForceOptions o, double rho) {
    o.water_density = rho;
    return o;
}
const PanelShipParams& validated(const PanelShipParams& p) {
    p.validate();
    return p;
}
}  // namespace

PanelShip::PanelShip(const Mesh& hull, const PanelShipParams& params, const WaveField& waves)
    : p_(validated(params)),
      propulsion_(p_, p_.water_density),
      panels_(hull, waves, with_density(p_.panels, p_.water_density)) {
    require(std::abs(waves.gravity() - p_.gravity) <= 1e-12 * p_.gravity, "PanelShip.waves.gravity",
            "must equal PanelShipParams.gravity", waves.gravity());
    p_.panels.water_density = p_.water_density;
    M_ = p_.rigid_body_mass() + p_.added_mass;
    Minv_ = M_.inverse();
    eq_ = solve_equilibrium(hull, MassProperties{p_.mass, p_.cg}, p_.water_density, p_.gravity,
                            p_.equilibrium_max_iterations);
    if (!eq_.converged)
        throw std::runtime_error(hull.source + ": no calm-water equilibrium for mass " + std::to_string(p_.mass) +
                                 " kg within " + std::to_string(p_.equilibrium_max_iterations) + " iterations");
    k44_ = p_.water_density * p_.gravity * eq_.props.volume * eq_.gm_t;
    m44_ = M_(3, 3);
}

Eigen::Matrix3d PanelShip::rotation(const State& x) {
    const Eigen::Quaterniond q(x[Qw], x[Qx], x[Qy], x[Qz]);
    return q.normalized().toRotationMatrix();
}

Eigen::Vector3d PanelShip::euler(const State& x) const {
    const Eigen::Matrix3d R = rotation(x);
    return Eigen::Vector3d(std::atan2(R(2, 1), R(2, 2)), -std::asin(std::clamp(R(2, 0), -1.0, 1.0)),
                           std::atan2(R(1, 0), R(0, 0)));
}

double PanelShip::continuous_heading(const State& x) const {
    const double psi = euler(x).z();
    return psi + 2.0 * kPi * std::round((x[YawContinuous] - psi) / (2.0 * kPi));
}

double PanelShip::surge_resistance(double u) const {
    return (p_.damping(0, 0) + p_.surge_quadratic_damping * std::abs(u)) * u;
}

double PanelShip::steady_shaft_speed(double speed) const {
    require(std::isfinite(speed) && speed >= 0.0, "steady_shaft_speed.speed", "must be finite and >= 0", speed);
    return propulsion_.shaft_speed_for_thrust(surge_resistance(speed), speed);
}

Eigen::Vector3d PanelShip::rudder_force(double delta, double u) const {
    const double y = p_.rudder.lift_coefficient * u * std::abs(u) * delta;
    return Eigen::Vector3d(y, -p_.rudder.z * y, p_.rudder.x * y);
}

Vector6d PanelShip::gravity_force(const State& x) const {
    // (3.12) with the moment r_bg x (R^T e_z) m g, the gravity moment about the body origin (the
    // printed order (R^T e_z) x r_bg would make a CG above the origin stabilising).
    const Eigen::Vector3d ez = rotation(x).transpose().col(2);
    Vector6d kg;
    kg.head<3>() = p_.mass * p_.gravity * ez;
    kg.tail<3>() = p_.mass * p_.gravity * p_.cg.cross(ez);
    return kg;
}

Vector6d PanelShip::pressure_force(const State& x, double t) const {
    return panels_.evaluate(x.segment<3>(North), rotation(x), t);
}

Vector6d PanelShip::restoring_force(const State& x, double t) const {
    return pressure_force(x, t) - gravity_force(x);
}

PanelShip::State PanelShip::derivative(const State& x, const Input& in, double t) const {
    State dx;
    const Eigen::Quaterniond q(x[Qw], x[Qx], x[Qy], x[Qz]);
    const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
    const Vector6d nu = x.segment<6>(U);
    const Eigen::Vector3d v = nu.head<3>(), w = nu.tail<3>();

    // (3.8): p_dot = R v; quaternion q_dot = 1/2 q (x) [0, w] + gain (1 - |q|^2) q.
    dx.segment<3>(North) = R * v;
    const double corr = p_.quaternion_gain * (1.0 - q.squaredNorm());
    dx[Qw] = 0.5 * (-q.x() * w.x() - q.y() * w.y() - q.z() * w.z()) + corr * q.w();
    dx[Qx] = 0.5 * (q.w() * w.x() + q.y() * w.z() - q.z() * w.y()) + corr * q.x();
    dx[Qy] = 0.5 * (q.w() * w.y() - q.x() * w.z() + q.z() * w.x()) + corr * q.y();
    dx[Qz] = 0.5 * (q.w() * w.z() + q.x() * w.y() - q.y() * w.x()) + corr * q.z();
    // psi_dot of (3.11): (q sin phi + r cos phi) / cos theta.
    const double phi = std::atan2(R(2, 1), R(2, 2));
    const double cth = std::sqrt(R(2, 1) * R(2, 1) + R(2, 2) * R(2, 2));
    dx[YawContinuous] = (w.y() * std::sin(phi) + w.z() * std::cos(phi)) / std::max(cth, 1e-9);

    // k = k_p - k_g (3.9), (3.12), (3.25).
    const Eigen::Vector3d ez = R.transpose().col(2);
    last_kp_ = panels_.evaluate(x.segment<3>(North), R, t);
    last_k_.head<3>() = last_kp_.head<3>() - p_.mass * p_.gravity * ez;
    last_k_.tail<3>() = last_kp_.tail<3>() - p_.mass * p_.gravity * p_.cg.cross(ez);

    // C(nu) nu of Section 3.1.2 without forming C: a1 = M11 v + M12 w, a2 = M21 v + M22 w,
    // C nu = [w x a1; v x a1 + w x a2].
    const Vector6d a = M_ * nu;
    const Eigen::Vector3d a1 = a.head<3>(), a2 = a.tail<3>();
    Vector6d cnu;
    cnu.head<3>() = w.cross(a1);
    cnu.tail<3>() = v.cross(a1) + w.cross(a2);
    // D(nu) nu of Section 3.2.1.
    Vector6d dnu = p_.damping * nu;
    dnu[0] += p_.surge_quadratic_damping * std::abs(v.x()) * v.x();

    // tau_c.
    Vector6d tau = Vector6d::Zero();
    if (in.mode == CommandMode::generalised_force) {
        tau[0] = in.surge_force;
        tau[5] = in.yaw_moment;
    } else {
        tau[0] = propulsion_.effective_thrust(x[ShaftSpeed], v.x());  // (7.51), along x
        const Eigen::Vector3d yrn = rudder_force(x[Rudder], v.x());
        tau[1] = yrn[0];
        tau[3] = yrn[1];
        tau[5] = yrn[2];
    }
    dx.segment<6>(U) = Minv_ * (tau - cnu - dnu - last_k_);  // (3.9)

    dx[ShaftSpeed] = propulsion_.shaft_acceleration(x[ShaftSpeed], in.shaft_speed_setpoint);
    dx[Rudder] = rudder_rate(p_, x[Rudder], in.rudder_angle_setpoint);
    return dx;
}

PanelShip::State PanelShip::initial_state(double speed, double heading, double roll, CommandMode mode) const {
    require_finite("initial_state.heading", heading);
    require_finite("initial_state.roll", roll);
    double n = steady_shaft_speed(speed);
    if (mode == CommandMode::actuators) {
        require(n >= p_.shaft_speed_min && n <= p_.shaft_speed_max, "initial_state.speed",
                "needs a steady shaft speed outside [shaft_speed_min, shaft_speed_max]", speed);
    } else {
        n = std::clamp(n, p_.shaft_speed_min, p_.shaft_speed_max);
    }
    State x = State::Zero();
    x[Down] = eq_.pose.heave;
    const Eigen::Quaterniond q = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(eq_.pose.pitch, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(eq_.pose.roll + roll, Eigen::Vector3d::UnitX());
    x[Qw] = q.w();
    x[Qx] = q.x();
    x[Qy] = q.y();
    x[Qz] = q.z();
    x[U] = speed;
    x[ShaftSpeed] = n;
    x[YawContinuous] = heading;
    return x;
}

ShipKinematics PanelShip::kinematics(const State& x, double t) const {
    const Eigen::Vector3d e = euler(x);
    const Eigen::Vector3d vn = rotation(x) * x.segment<3>(U);
    ShipKinematics k{};
    k.time = t;
    k.north = x[North];
    k.east = x[East];
    k.down = x[Down];
    k.roll = e.x();
    k.pitch = e.y();
    k.heading = wrap_pi(e.z());
    k.surge = x[U];
    k.sway = x[V];
    k.heave_rate = x[W];
    k.roll_rate = x[P];
    k.pitch_rate = x[Q];
    k.yaw_rate = x[R];
    k.sog = std::hypot(vn.x(), vn.y());
    k.cog = k.sog > 0.0 ? wrap_pi(std::atan2(vn.y(), vn.x())) : k.heading;
    k.shaft_speed = x[ShaftSpeed];
    k.rudder_angle = x[Rudder];
    return k;
}

double PanelShip::encounter_frequency(const State& x) const {
    if (waves().is_calm()) return 0.0;
    const WaveComponent& c = waves().dominant();
    const Eigen::Vector3d vn = rotation(x) * x.segment<3>(U);
    return c.omega - c.k * (std::cos(c.direction) * vn.x() + std::sin(c.direction) * vn.y());
}

double PanelShip::natural_roll_frequency() const {
    return k44_ > 0.0 ? std::sqrt(k44_ / m44_) : 0.0;
}

double PanelShip::wave_elevation(const State& x, double t) const {
    return waves().elevation(t, x[North], x[East]);
}

double PanelShip::wave_phase(const State& x, double t) const {
    if (waves().is_calm()) return 0.0;
    const WaveComponent& c = waves().dominant();
    return c.omega * t - c.k * (x[North] * std::cos(c.direction) + x[East] * std::sin(c.direction)) + c.phase;
}

PanelShipInput SurgeYawPid::command(double u, double u_d, double psi, double psi_d, double r) const {
    // (3.15) with psi_d_dot = 0.
    const double e_psi = wrap_pi(psi - psi_d);
    return PanelShipInput::generalised_force(-(g_.kp * (u - u_d) + g_.ki * iu_),
                                             -(g_.kappa_p * e_psi + g_.kappa_d * r + g_.kappa_i * ipsi_));
}

void SurgeYawPid::step(double u, double u_d, double psi, double psi_d, double dt) {
    iu_ += (u - u_d) * dt;
    ipsi_ += wrap_pi(psi - psi_d) * dt;
}

}  // namespace detune::plant
