#pragma once
// Parameters of the surge-roll-yaw ship of Section 7.1 with its actuators (7.51)-(7.54).
// Defaults: the 281 m container ship of Breu (2013), Tables 6.1, 7.1, 9.1 and Section 3.2.1.
#include <optional>

#include "detune/plant/actuators.hpp"
#include "detune/plant/angle.hpp"

namespace detune::plant {

// Which roll equation drives the roll state.
enum class RollLaw {
    gm,           // (7.4): metacentric-height form, quadratic damping, GM_T from (7.3)
    timevarying,  // (4.10)/(6.6) (+ optional direct moment, (9.27)): spring term follows the
                  // integral of the TRUE encounter frequency, valid for time-varying speed
    mathieu,      // (4.11) (+ (9.29)): spring term cos(omega_e,f t + alpha_phi) with a
                  // low-pass-filtered omega_e, as the thesis simulates it (Section 4.1)
    heading,      // (5.1): timevarying spring and direct moment whose coefficients are
                  // functions (5.6)-(5.9) of the heading relative to the waves
};

// kappa(psi) = sum_j a_j sin(b_j psi + c_j), the form of (5.6)-(5.9); psi [rad].
struct SineSum {
    static constexpr int kMaxTerms = 3;  // (5.6) has three terms, (5.7)-(5.9) two
    int terms = 0;
    double a[kMaxTerms] = {0.0, 0.0, 0.0};
    double b[kMaxTerms] = {0.0, 0.0, 0.0};
    double c[kMaxTerms] = {0.0, 0.0, 0.0};
    double operator()(double psi) const;
    // A constant function (one term a sin(0 psi + pi/2)).
    static SineSum constant(double value);
};

// Coefficients of the heading roll law (5.1):
//   m44 phi'' + d44 phi' + [kappa1 + kappa2(psi) cos(theta + kappa3(psi))] phi + kappa4 phi^3
//     = kappa5(psi) sin(theta + kappa6(psi)),   theta = integral of omega_e dt,
// psi = the heading relative to the waves (0 head seas, pi/2 beam seas). m44, d44 are those of
// the timevarying law. Identified functions come from tools/identify.py --kappa (the scenario
// key plant.heading_file loads them); without them the law is built from the timevarying
// coefficients (ReducedShipParams::heading_law()).
struct HeadingRollParams {
    double kappa1 = 0.0;  // [N m/rad] hydrostatic (5.2)-(5.3)
    double kappa4 = 0.0;  // [N m/rad^3] hydrostatic (5.2)-(5.3)
    SineSum kappa2;       // [N m/rad] at reference_wave_amplitude (5.6)
    SineSum kappa3;       // [rad] (5.7)
    SineSum kappa5;       // [N m] at reference_wave_amplitude (5.8)
    SineSum kappa6;       // [rad] (5.9)
    // kappa2 and kappa5 scale with zeta0 / reference_wave_amplitude (as k_phi_t, k_wphi).
    double reference_wave_amplitude = 0.0;  // [m]
    // The functions are evaluated at |psi| clamped to the range they were fitted on.
    double psi_min = 0.0;                 // [rad]
    double psi_max = 1.5707963267948966;  // [rad] (0 ... 90 deg in Chapter 5)
};

struct ReducedShipParams : PropulsionParams, SteeringGearParams {
    // --- environment -------------------------------------------------------------------
    double gravity = 9.81;          // g [m/s^2] (Table 7.1)
    double water_density = 1025.0;  // rho [kg/m^3] (Table 7.1)

    // --- surge (7.1) ---------------------------------------------------------------------
    double mass = 7.6654e7;              // m [kg] (Table 7.1)
    double added_mass_surge = -7.746e6;  // a11(0) [kg] (Table 7.1); m - a11 is the total mass
    double x_u = 0.0;                    // linear surge damping [kg/s] (Table 7.1), <= 0
    // ITTC resistance x_|u|u = -1/2 rho S (1 + k_f) 0.075 / (log10 Rn - 2)^2, Rn = |u| Lpp / nu
    double wetted_surface = 11800.0;        // S [m^2]
    double form_factor = 0.1;               // k_f [-]
    double length_pp = 281.0;               // Lpp [m]
    double kinematic_viscosity = 1.519e-6;  // nu_k [m^2/s]
    // The ITTC line is singular at Rn = 100 and meaningless below turbulent flow, so Rn is
    // floored here. For this hull Rn = 1e6 is |u| = 5.4 mm/s; the force there is ~1e-2 N.
    double min_reynolds_number = 1.0e6;

    // --- propeller (7.51)-(7.53) and rudder (7.54): the PropulsionParams and
    // SteeringGearParams bases (actuators.hpp), shared with the 6-DOF panel ship.

    // --- yaw, first-order Nomoto (7.6): t_n r_dot + r = k_n delta --------------------------
    double nomoto_time_constant = -160.15;  // t_n [s] (Table 7.1): negative = course-unstable
    double nomoto_gain = -0.1986;           // k_n [1/s] (Table 7.1)

    // --- roll --------------------------------------------------------------------------------
    RollLaw roll_law = RollLaw::timevarying;

    // The wave-dependent roll coefficients below were identified for one wave amplitude
    // (zeta0 = 2.5 m, Tables 4.1/6.1). They scale linearly with the actual amplitude
    // (k_phi_t is proportional to zeta0, Section 4: k_phi_t^2 = zeta0^2 [...]), so calm water
    // (zeta0 = 0) removes parametric and direct excitation. Applies to GM_a, k_phi_t, k_wphi.
    double reference_wave_amplitude = 2.5;  // [m]

    // gm law (7.4), Table 7.1 (omega_phi = sqrt(rho g nabla GM_m / (Ix - a44)) = 0.3012 rad/s)
    double roll_inertia = 1.4014e10;          // I_x [kg m^2]
    double added_inertia_roll = -2.17e9;      // a44(omega_phi) [kg m^2]; Ix - a44 is the total
    double roll_damping_linear = -3.20e8;     // k_p [kg m^2/s], <= 0
    double roll_damping_quadratic = -2.99e8;  // k_|p|p [kg m^2], <= 0
    double displacement = 76468.0;            // nabla [m^3]
    double gm_mean = 1.91;                    // GM_m [m]
    double gm_amplitude = 0.84;               // GM_a [m] at reference_wave_amplitude
    double gm_cubic = 2.9740e9;               // k_phi3 of (7.4) [kg m^2/s^2]

    // timevarying (4.10)/(6.6) and mathieu (4.11) laws, Table 6.1 spring coefficients.
    // m44 is the TOTAL roll inertia J_b11 + M_A44 = 1.41e10 + 2.20e9 (Section 3.2.1), because
    // (6.6) defines m44 as rigid-body plus added inertia. Table 9.1 lists 1.41e10, the
    // rigid-body part alone; with it omega_phi would be 0.3526 rad/s instead of 0.3280.
    double m44 = 1.63e10;       // [kg m^2]
    double d44 = 2.48e8;        // D44 of Section 3.2.1 [kg m^2/s]
    double k44 = 1.7533e9;      // [kg m^2/s^2] (Table 6.1)
    double k_phi_t = 7.1373e8;  // [kg m^2/s^2] at reference_wave_amplitude (Table 6.1)
    double alpha_phi = 0.2741;  // [rad] (Table 6.1)
    double k_phi3 = 2.2627e9;   // [kg m^2/s^2] (Table 6.1)
    // Optional direct wave roll moment k_wphi sin(phase + alpha_wphi) of (9.27)/(9.29);
    // Table 9.1 has k_wphi = 8.627e7 (at psi = 10 deg). Default off.
    double k_wphi = 0.0;         // [kg m^2/s^2] at reference_wave_amplitude
    double alpha_wphi = 0.2741;  // [rad] (Table 9.1)

    // heading law (5.1): identified functions, or none (see heading_law()).
    std::optional<HeadingRollParams> heading;

    // mathieu law: omega_e,f_dot = (omega_e - omega_e,f) / T_f (first-order low-pass)
    double omega_e_filter_time_constant = 50.0;  // T_f [s]

    // The functions the heading law uses: `heading` when set, otherwise constants taken from
    // the timevarying members (kappa1 = k44, kappa4 = k_phi3, kappa2 = k_phi_t,
    // kappa3 = alpha_phi, kappa5 = k_wphi, kappa6 = alpha_wphi at reference_wave_amplitude),
    // so the law is the timevarying law (4.10) + (9.27) at every heading; only the side of
    // the direct moment follows psi (mirrored for waves from port, as for fitted functions).
    HeadingRollParams heading_law() const;

    // Throws std::invalid_argument naming the first non-physical field.
    void validate() const;
};

}  // namespace detune::plant
