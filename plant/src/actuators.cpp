#include "detune/plant/actuators.hpp"

#include <algorithm>
#include <cmath>

#include "require.hpp"

namespace detune::plant {

namespace {
std::string f(const std::string& owner, const char* field) {
    return owner + "." + field;
}
}  // namespace

void PropulsionParams::validate_propulsion(const std::string& o) const {
    using detail::require;
    require(std::isfinite(thrust_deduction) && thrust_deduction >= 0.0 && thrust_deduction < 1.0,
            f(o, "thrust_deduction").c_str(), "must be in [0, 1)", thrust_deduction);
    require(std::isfinite(wake_fraction) && wake_fraction >= 0.0 && wake_fraction < 1.0, f(o, "wake_fraction").c_str(),
            "must be in [0, 1)", wake_fraction);
    detail::require_positive(f(o, "propeller_diameter").c_str(), propeller_diameter);
    detail::require_positive(f(o, "alpha1").c_str(), alpha1);     // (7.52): T_|n|n > 0
    detail::require_nonpositive(f(o, "alpha2").c_str(), alpha2);  // (7.52): T_|n|va < 0
    detail::require_positive(f(o, "shaft_time_constant").c_str(), shaft_time_constant);
    detail::require_finite(f(o, "shaft_speed_min").c_str(), shaft_speed_min);
    require(std::isfinite(shaft_speed_max) && shaft_speed_max >= shaft_speed_min, f(o, "shaft_speed_max").c_str(),
            "must be finite and >= shaft_speed_min", shaft_speed_max);
}

void SteeringGearParams::validate_steering(const std::string& o) const {
    detail::require_positive(f(o, "rudder_time_constant").c_str(), rudder_time_constant);
    detail::require_positive(f(o, "rudder_angle_max").c_str(), rudder_angle_max);
    detail::require_positive(f(o, "rudder_rate_max").c_str(), rudder_rate_max);
}

Propulsion::Propulsion(const PropulsionParams& p, double rho) : p_(p) {
    const double d = p_.propeller_diameter;
    t_nn_ = rho * d * d * d * d * p_.alpha1;  // (7.52)
    t_nva_ = rho * d * d * d * p_.alpha2;     // (7.52)
}

double Propulsion::effective_thrust(double n, double u) const {
    const double va = (1.0 - p_.wake_fraction) * u;                                              // advance speed
    return (1.0 - p_.thrust_deduction) * (t_nn_ * std::abs(n) * n + t_nva_ * std::abs(n) * va);  // (7.51)
}

double Propulsion::shaft_acceleration(double n, double setpoint) const {
    const double n_d = std::clamp(setpoint, p_.shaft_speed_min, p_.shaft_speed_max);
    return (n_d - n) / p_.shaft_time_constant;  // (7.53)
}

double Propulsion::shaft_speed_for_thrust(double thrust, double u) const {
    // (1 - t_p)(T_nn n^2 + T_nva n va) = thrust, n >= 0: a n^2 + b n - c = 0.
    const double a = t_nn_;
    const double b = t_nva_ * (1.0 - p_.wake_fraction) * u;
    const double c = thrust / (1.0 - p_.thrust_deduction);
    const double s = std::sqrt(b * b + 4.0 * a * c);
    // Pick the cancellation-free form of the positive root.
    return b <= 0.0 ? (s - b) / (2.0 * a) : (2.0 * c) / (b + s);
}

double rudder_rate(const SteeringGearParams& p, double delta, double setpoint) {
    const double d_d = std::clamp(setpoint, -p.rudder_angle_max, p.rudder_angle_max);
    return std::clamp((d_d - delta) / p.rudder_time_constant, -p.rudder_rate_max, p.rudder_rate_max);
}

}  // namespace detune::plant
