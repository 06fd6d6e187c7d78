#pragma once
// Deep-water wave fields as sums of regular components, each a term of the pressure field (3.18)
// generalised to any direction (3.16):
//   zeta(t, n, e)   = sum_j a_j cos(theta_j),  theta_j = w_j t - k_j (n cos b_j + e sin b_j) + alpha_j
//   Psi(t, n, e, z) = rho g z + rho g sum_j a_j exp(-k_j max(z, 0)) cos(theta_j)     (z down)
// The hydrostatic part rho g z is integrated up to the instantaneous surface (Assumption 8), the
// dynamic part extends from the mean surface z = 0 (Assumption 9): above it, it keeps its z = 0
// value, so Psi = rho g (z + zeta) vanishes on a crest.
#include <cstdint>
#include <vector>

#include "detune/plant/angle.hpp"
#include "detune/plant/regular_wave.hpp"

namespace detune::plant {

struct WaveComponent {
    double amplitude;  // a_j [m]
    double omega;      // w_j [rad/s]
    double k;          // k_j = w_j^2 / g [rad/m]
    double direction;  // b_j [rad], NED direction the component travels towards
    double phase;      // alpha_j [rad]
};

enum class WaveSpectrum {
    jonswap,  // JONSWAP with peak enhancement gamma, sigma = 0.07 (w <= wp) / 0.09 (w > wp)
    ittc,     // ITTC / two-parameter Bretschneider (Pierson-Moskowitz form in Hs, Tp) = gamma 1
};

// Irregular sea: long-crested (spreading_exponent = 0) or short-crested with the spreading
// function D(b) proportional to cos^s(b - b0) for |b - b0| <= pi/2 (ITTC: s = 2).
struct IrregularSeaParams {
    WaveSpectrum spectrum = WaveSpectrum::jonswap;
    double significant_height = 5.0;  // Hs [m]
    double peak_period = 12.0;        // Tp [s]
    double gamma = 3.3;               // JONSWAP peak enhancement [-] (ignored by ittc)
    double direction = kPi;           // mean direction b0 [rad], travelling towards (NED)
    double spreading_exponent = 0.0;  // s [-]; 0 = long-crested
    int components = 50;              // number of regular components
    std::uint64_t seed = 1;           // component frequencies, directions and phases
    // Frequency band [lo, hi] * wp; the amplitudes are scaled so that sum a_j^2 / 2 = Hs^2 / 16.
    double omega_min_factor = 0.6;
    double omega_max_factor = 3.0;
    double gravity = 9.81;

    void validate() const;  // throws std::invalid_argument naming the field
};

class WaveField {
  public:
    WaveField() = default;  // calm water
    static WaveField calm(double gravity = 9.81);
    static WaveField regular(const RegularWave& w);
    // Components w_j = wlo + (j + U_j) dw (one random frequency in each of N equal bins),
    // directions drawn from D(b) by inverse CDF with one stratum per component (in a seeded
    // random order), phases uniform in [0, 2 pi): all from mt19937_64(seed) through our own
    // uniform mapping, so a seed gives the same sea with every standard library.
    static WaveField irregular(const IrregularSeaParams& p);
    // Any set of components (validated).
    static WaveField from_components(const std::vector<WaveComponent>& c, double gravity = 9.81);

    const std::vector<WaveComponent>& components() const { return c_; }
    double gravity() const { return g_; }
    bool is_calm() const { return c_.empty(); }

    // Surface elevation (3.16), positive up [m].
    double elevation(double t, double north, double east) const;
    // Pressure (3.18) over rho [m^2/s^2 * ...]: Psi / rho at NED point (n, e, z), z down.
    double pressure_over_rho(double t, double north, double east, double down) const;
    // Spectral density of the spectrum of p at w [m^2 s/rad] (for tests and documentation).
    static double spectral_density(const IrregularSeaParams& p, double omega);

    // The component with the largest amplitude (the regular wave itself; the one nearest the
    // peak of an irregular sea): the wave the encounter frequency refers to.
    const WaveComponent& dominant() const;

  private:
    std::vector<WaveComponent> c_;
    double g_ = 9.81;
};

}  // namespace detune::plant
