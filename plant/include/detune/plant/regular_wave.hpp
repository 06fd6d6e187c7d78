#pragma once
// A planar, regular (sinusoidal) deep-water wave: (3.16), (7.7)-(7.9), (7.13), (7.16).

namespace detune::plant {

struct RegularWave {
    double amplitude;       // zeta0 [m], >= 0 (0 = calm water)
    double length;          // lambda [m], > 0
    double direction;       // beta_w [rad]: NED direction the waves TRAVEL TOWARDS.
                            // With psi = 0, direction = pi is head seas (thesis beta_nw = pi).
    double phase = 0.0;     // alpha_zeta [rad]
    double gravity = 9.81;  // g [m/s^2]

    // Builds and validates; throws std::invalid_argument naming the bad field.
    static RegularWave make(double amplitude, double length, double direction, double phase = 0.0,
                            double gravity = 9.81);
    // Throws std::invalid_argument naming the first non-physical field.
    void validate() const;

    // k_w = 2 pi / lambda (7.8) [rad/m].
    double wave_number() const;
    // Deep-water dispersion (7.13): omega0 = sqrt(g k_w) [rad/s].
    double omega0() const;
    // Surface elevation (3.16), positive up [m]:
    // zeta0 cos(omega0 t - k north cos(beta) - k east sin(beta) + phase).
    double elevation(double t, double north, double east) const;
    // Encounter frequency (7.16) for a ship with forward speed u [m/s] on heading psi
    // [rad], sway and side-slip neglected (7.14)-(7.15): omega0 - k u cos(beta - psi).
    // This is also d/dt of the phase of elevation() seen at the ship's position.
    double encounter_frequency(double u, double psi) const;
};

}  // namespace detune::plant
