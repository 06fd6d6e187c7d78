#include "detune/plant/reduced_ship.hpp"

#include <algorithm>
#include <cmath>

#include "detune/plant/angle.hpp"
#include "require.hpp"

namespace detune::plant {

ReducedShip::ReducedShip(const ReducedShipParams& params, const RegularWave& wave)
    : p_(params), wave_(wave), propulsion_(p_, p_.water_density) {
    p_.validate();
    wave_.validate();
    surge_mass_ = p_.mass - p_.added_mass_surge;
    roll_mass_gm_ = p_.roll_inertia - p_.added_inertia_roll;
    rho_g_nabla_ = p_.water_density * p_.gravity * p_.displacement;
    const double ratio = amplitude_ratio();
    k_phi_t_eff_ = p_.k_phi_t * ratio;
    gm_a_eff_ = p_.gm_amplitude * ratio;
    k_wphi_eff_ = p_.k_wphi * ratio;
    heading_ = p_.heading_law();
    heading_ratio_ = wave_.amplitude / heading_.reference_wave_amplitude;
}

double ReducedShip::relative_heading(const State& x) const {
    return wrap_pi(x[Heading] - wave_.direction - kPi);
}

double ReducedShip::amplitude_ratio() const {
    return wave_.amplitude / p_.reference_wave_amplitude;
}

double ReducedShip::x_uu(double u) const {
    // ITTC 1957 friction line (Section 7.1), Rn floored (see params).
    const double rn = std::max(std::abs(u) * p_.length_pp / p_.kinematic_viscosity, p_.min_reynolds_number);
    const double l = std::log10(rn) - 2.0;
    return -0.5 * p_.water_density * p_.wetted_surface * (1.0 + p_.form_factor) * 0.075 / (l * l);
}

double ReducedShip::surge_damping_force(double u) const {
    return (p_.x_u + x_uu(u) * std::abs(u)) * u;  // (7.1)
}

double ReducedShip::effective_thrust(double n, double u) const {
    return propulsion_.effective_thrust(n, u);  // (7.51)
}

double ReducedShip::steady_shaft_speed(double speed) const {
    detail::require(std::isfinite(speed) && speed >= 0.0, "steady_shaft_speed.speed", "must be finite and >= 0", speed);
    return propulsion_.shaft_speed_for_thrust(-surge_damping_force(speed), speed);
}

double ReducedShip::encounter_frequency(const State& x) const {
    return wave_.encounter_frequency(x[Surge], x[Heading]);
}

double ReducedShip::natural_roll_frequency() const {
    if (p_.roll_law == RollLaw::gm) return std::sqrt(rho_g_nabla_ * p_.gm_mean / roll_mass_gm_);
    if (p_.roll_law == RollLaw::heading) return std::sqrt(heading_.kappa1 / p_.m44);  // (5.1)
    return std::sqrt(p_.k44 / p_.m44);                                                // (4.10)/(4.11)
}

double ReducedShip::restoring_moment(const State& x, double t) const {
    const double phi = x[Roll];
    switch (p_.roll_law) {
        case RollLaw::gm:  // (7.3)-(7.4)
            return rho_g_nabla_ * (p_.gm_mean + gm_a_eff_ * std::cos(x[WavePhase])) * phi +
                   p_.gm_cubic * phi * phi * phi;
        case RollLaw::timevarying:  // (4.10), (4.12)
            return (p_.k44 + k_phi_t_eff_ * std::cos(x[WavePhase] + p_.alpha_phi)) * phi + p_.k_phi3 * phi * phi * phi;
        case RollLaw::mathieu:  // (4.11), (4.13) with the filtered omega_e (Section 4.1)
            return (p_.k44 + k_phi_t_eff_ * std::cos(x[OmegaEFiltered] * t + p_.alpha_phi)) * phi +
                   p_.k_phi3 * phi * phi * phi;
        case RollLaw::heading: {  // (5.1) spring with (5.6), (5.7) at the clamped |psi|
            const HeadingRollParams& h = heading_;
            const double a = std::clamp(std::abs(relative_heading(x)), h.psi_min, h.psi_max);
            return (h.kappa1 + heading_ratio_ * h.kappa2(a) * std::cos(x[WavePhase] + h.kappa3(a))) * phi +
                   h.kappa4 * phi * phi * phi;
        }
    }
    return 0.0;  // unreachable: roll_law validated
}

double ReducedShip::wave_roll_moment(const State& x, double t) const {
    switch (p_.roll_law) {
        case RollLaw::gm:
            return 0.0;
        case RollLaw::timevarying:  // (9.27)
            return k_wphi_eff_ * std::sin(x[WavePhase] + p_.alpha_wphi);
        case RollLaw::mathieu:  // (9.29)
            return k_wphi_eff_ * std::sin(x[OmegaEFiltered] * t + p_.alpha_wphi);
        case RollLaw::heading: {  // right-hand side of (5.1) with (5.8), (5.9)
            // Identified on one side (waves from starboard, psi > 0); from port the mirrored ship
            // feels the opposite moment. The parametric term is even in psi.
            const HeadingRollParams& h = heading_;
            const double psi = relative_heading(x);
            const double a = std::clamp(std::abs(psi), h.psi_min, h.psi_max);
            const double side = psi < 0.0 ? -1.0 : 1.0;
            return side * heading_ratio_ * h.kappa5(a) * std::sin(x[WavePhase] + h.kappa6(a));
        }
    }
    return 0.0;
}

ReducedShip::State ReducedShip::derivative(const State& x, const Input& in, double t) const {
    State dx;
    const double u = x[Surge];
    const double psi = x[Heading];
    const double r = x[YawRate];
    const double p = x[RollRate];

    // Kinematics, sway neglected (7.14): the ship moves along its heading.
    dx[North] = u * std::cos(psi);
    dx[East] = u * std::sin(psi);
    dx[Heading] = r;

    // Surge (7.1) with the effective thrust (7.51).
    dx[Surge] = (surge_damping_force(u) + effective_thrust(x[ShaftSpeed], u)) / surge_mass_;

    // Nomoto (7.6): t_n r_dot + r = k_n delta.
    dx[YawRate] = (p_.nomoto_gain * x[Rudder] - r) / p_.nomoto_time_constant;

    // Roll.
    dx[Roll] = p;
    const double spring = restoring_moment(x, t);
    if (p_.roll_law == RollLaw::gm) {  // (7.4): k_p, k_|p|p < 0 are damping
        dx[RollRate] =
            (p_.roll_damping_linear * p + p_.roll_damping_quadratic * std::abs(p) * p - spring) / roll_mass_gm_;
    } else {  // (4.10)/(4.11), (9.27)/(9.29), (5.1)
        dx[RollRate] = (wave_roll_moment(x, t) - p_.d44 * p - spring) / p_.m44;
    }

    // Propeller shaft (7.53) and rudder (7.54) with angle and rate saturation.
    dx[ShaftSpeed] = propulsion_.shaft_acceleration(x[ShaftSpeed], in.shaft_speed_setpoint);
    dx[Rudder] = rudder_rate(p_, x[Rudder], in.rudder_angle_setpoint);

    // Wave phase seen by the ship: integral of the TRUE omega_e (7.16) (the argument of (4.10)).
    const double we = wave_.encounter_frequency(u, psi);
    dx[WavePhase] = we;
    // First-order low-pass of omega_e for the Mathieu law (Section 4.1).
    dx[OmegaEFiltered] = (we - x[OmegaEFiltered]) / p_.omega_e_filter_time_constant;
    return dx;
}

ReducedShip::State ReducedShip::initial_state(double speed, double heading, double roll) const {
    detail::require_finite("initial_state.heading", heading);
    detail::require_finite("initial_state.roll", roll);
    const double n = steady_shaft_speed(speed);
    detail::require(n >= p_.shaft_speed_min && n <= p_.shaft_speed_max, "initial_state.speed",
                    "needs a steady shaft speed outside [shaft_speed_min, shaft_speed_max]", speed);
    State x = State::Zero();
    x[Heading] = heading;
    x[Surge] = speed;
    x[Roll] = roll;
    x[ShaftSpeed] = n;
    x[OmegaEFiltered] = wave_.encounter_frequency(speed, heading);
    return x;
}

ShipKinematics ReducedShip::kinematics(const State& x, double t) const {
    ShipKinematics k{};
    k.time = t;
    k.north = x[North];
    k.east = x[East];
    k.down = 0.0;
    k.roll = x[Roll];
    k.pitch = 0.0;
    k.heading = wrap_pi(x[Heading]);
    k.surge = x[Surge];
    k.sway = 0.0;
    k.heave_rate = 0.0;
    // Body rates taken equal to the Euler rates: with pitch 0, p = phi_dot exactly; r ~ psi_dot
    // to first order in roll (the reduced model's own approximation).
    k.roll_rate = x[RollRate];
    k.pitch_rate = 0.0;
    k.yaw_rate = x[YawRate];
    k.sog = std::abs(x[Surge]);
    // No sway: the course is the heading (reversed when going astern).
    k.cog = x[Surge] >= 0.0 ? k.heading : wrap_pi(x[Heading] + kPi);
    k.shaft_speed = x[ShaftSpeed];
    k.rudder_angle = x[Rudder];
    return k;
}

}  // namespace detune::plant
