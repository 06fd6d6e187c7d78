#include "detune/plant/reduced_ship_params.hpp"

#include <cmath>

#include "require.hpp"

namespace detune::plant {

double SineSum::operator()(double psi) const {
    double sum = 0.0;
    for (int j = 0; j < terms; ++j) sum += a[j] * std::sin(b[j] * psi + c[j]);  // (5.6)-(5.9)
    return sum;
}

SineSum SineSum::constant(double value) {
    SineSum s;
    s.terms = 1;
    s.a[0] = value;
    s.c[0] = 1.5707963267948966;  // value sin(0 psi + pi/2) = value
    return s;
}

namespace {
void validate_sine_sum(const char* field, const SineSum& s) {
    using detail::require;
    require(s.terms >= 0 && s.terms <= SineSum::kMaxTerms, field, "terms must be in [0, 3]",
            static_cast<double>(s.terms));
    for (int j = 0; j < s.terms; ++j) {
        require(std::isfinite(s.a[j]) && std::isfinite(s.b[j]) && std::isfinite(s.c[j]), field,
                "coefficients must be finite", s.a[j] + s.b[j] + s.c[j]);
    }
}

void validate_heading(const HeadingRollParams& h) {
    using detail::require;
    using detail::require_finite;
    using detail::require_positive;
    require_positive("ReducedShipParams.heading.kappa1", h.kappa1);
    require_finite("ReducedShipParams.heading.kappa4", h.kappa4);
    validate_sine_sum("ReducedShipParams.heading.kappa2", h.kappa2);
    validate_sine_sum("ReducedShipParams.heading.kappa3", h.kappa3);
    validate_sine_sum("ReducedShipParams.heading.kappa5", h.kappa5);
    validate_sine_sum("ReducedShipParams.heading.kappa6", h.kappa6);
    require_positive("ReducedShipParams.heading.reference_wave_amplitude", h.reference_wave_amplitude);
    require(std::isfinite(h.psi_min) && h.psi_min >= 0.0, "ReducedShipParams.heading.psi_min",
            "must be finite and >= 0", h.psi_min);
    require(std::isfinite(h.psi_max) && h.psi_max >= h.psi_min && h.psi_max <= 3.141592653589793,
            "ReducedShipParams.heading.psi_max", "must be in [psi_min, pi]", h.psi_max);
}
}  // namespace

HeadingRollParams ReducedShipParams::heading_law() const {
    if (heading) return *heading;
    HeadingRollParams h;  // (4.10) + (9.27) at every heading
    h.kappa1 = k44;
    h.kappa4 = k_phi3;
    h.kappa2 = SineSum::constant(k_phi_t);
    h.kappa3 = SineSum::constant(alpha_phi);
    h.kappa5 = SineSum::constant(k_wphi);
    h.kappa6 = SineSum::constant(alpha_wphi);
    h.reference_wave_amplitude = reference_wave_amplitude;
    return h;
}

using detail::require;
using detail::require_finite;
using detail::require_nonnegative;
using detail::require_nonpositive;
using detail::require_positive;

void ReducedShipParams::validate() const {
    require_positive("ReducedShipParams.gravity", gravity);
    require_positive("ReducedShipParams.water_density", water_density);

    require_positive("ReducedShipParams.mass", mass);
    require_finite("ReducedShipParams.added_mass_surge", added_mass_surge);
    require(mass - added_mass_surge > 0.0, "ReducedShipParams.added_mass_surge", "total surge mass m - a11 must be > 0",
            added_mass_surge);
    require_nonpositive("ReducedShipParams.x_u", x_u);
    require_nonnegative("ReducedShipParams.wetted_surface", wetted_surface);
    require(std::isfinite(form_factor) && form_factor > -1.0, "ReducedShipParams.form_factor",
            "must be finite and > -1 (1 + k_f > 0)", form_factor);
    require_positive("ReducedShipParams.length_pp", length_pp);
    require_positive("ReducedShipParams.kinematic_viscosity", kinematic_viscosity);
    // The ITTC line 0.075/(log10 Rn - 2)^2 is singular at Rn = 100.
    require(std::isfinite(min_reynolds_number) && min_reynolds_number > 1000.0, "ReducedShipParams.min_reynolds_number",
            "must be finite and > 1000", min_reynolds_number);

    validate_propulsion("ReducedShipParams");
    validate_steering("ReducedShipParams");

    require(std::isfinite(nomoto_time_constant) && nomoto_time_constant != 0.0,
            "ReducedShipParams.nomoto_time_constant", "must be finite and nonzero", nomoto_time_constant);
    require_finite("ReducedShipParams.nomoto_gain", nomoto_gain);

    require(roll_law == RollLaw::gm || roll_law == RollLaw::timevarying || roll_law == RollLaw::mathieu ||
                roll_law == RollLaw::heading,
            "ReducedShipParams.roll_law", "unknown roll law", static_cast<double>(roll_law));
    require_positive("ReducedShipParams.reference_wave_amplitude", reference_wave_amplitude);

    require_positive("ReducedShipParams.roll_inertia", roll_inertia);
    require_finite("ReducedShipParams.added_inertia_roll", added_inertia_roll);
    require(roll_inertia - added_inertia_roll > 0.0, "ReducedShipParams.added_inertia_roll",
            "total roll inertia Ix - a44 must be > 0", added_inertia_roll);
    require_nonpositive("ReducedShipParams.roll_damping_linear", roll_damping_linear);
    require_nonpositive("ReducedShipParams.roll_damping_quadratic", roll_damping_quadratic);
    require_positive("ReducedShipParams.displacement", displacement);
    require_positive("ReducedShipParams.gm_mean", gm_mean);
    require_nonnegative("ReducedShipParams.gm_amplitude", gm_amplitude);
    require_nonnegative("ReducedShipParams.gm_cubic", gm_cubic);

    require_positive("ReducedShipParams.m44", m44);
    require_nonnegative("ReducedShipParams.d44", d44);
    require_positive("ReducedShipParams.k44", k44);
    require_nonnegative("ReducedShipParams.k_phi_t", k_phi_t);
    require_finite("ReducedShipParams.alpha_phi", alpha_phi);
    require_nonnegative("ReducedShipParams.k_phi3", k_phi3);
    require_nonnegative("ReducedShipParams.k_wphi", k_wphi);
    require_finite("ReducedShipParams.alpha_wphi", alpha_wphi);
    if (heading) validate_heading(*heading);
    require_positive("ReducedShipParams.omega_e_filter_time_constant", omega_e_filter_time_constant);
}

}  // namespace detune::plant
