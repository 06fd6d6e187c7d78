#include "detune/plant/wave_field.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

#include "require.hpp"

namespace detune::plant {

using detail::require;
using detail::require_finite;
using detail::require_positive;

void IrregularSeaParams::validate() const {
    require(spectrum == WaveSpectrum::jonswap || spectrum == WaveSpectrum::ittc, "IrregularSeaParams.spectrum",
            "unknown spectrum", static_cast<double>(spectrum));
    require(std::isfinite(significant_height) && significant_height >= 0.0, "IrregularSeaParams.significant_height",
            "must be finite and >= 0", significant_height);
    require_positive("IrregularSeaParams.peak_period", peak_period);
    require(std::isfinite(gamma) && gamma >= 1.0, "IrregularSeaParams.gamma", "must be >= 1", gamma);
    require_finite("IrregularSeaParams.direction", direction);
    require(std::isfinite(spreading_exponent) && spreading_exponent >= 0.0, "IrregularSeaParams.spreading_exponent",
            "must be finite and >= 0", spreading_exponent);
    require(components >= 1 && components <= 100000, "IrregularSeaParams.components", "must be in [1, 100000]",
            components);
    require(std::isfinite(omega_min_factor) && omega_min_factor > 0.0, "IrregularSeaParams.omega_min_factor",
            "must be > 0", omega_min_factor);
    require(std::isfinite(omega_max_factor) && omega_max_factor > omega_min_factor,
            "IrregularSeaParams.omega_max_factor", "must be > omega_min_factor", omega_max_factor);
    require_positive("IrregularSeaParams.gravity", gravity);
}

WaveField WaveField::calm(double gravity) {
    require_positive("WaveField.gravity", gravity);
    WaveField w;
    w.g_ = gravity;
    return w;
}

WaveField WaveField::regular(const RegularWave& r) {
    r.validate();
    WaveField w;
    w.g_ = r.gravity;
    if (r.amplitude > 0.0) w.c_.push_back({r.amplitude, r.omega0(), r.wave_number(), r.direction, r.phase});
    return w;
}

WaveField WaveField::from_components(const std::vector<WaveComponent>& c, double gravity) {
    require_positive("WaveField.gravity", gravity);
    for (const auto& x : c) {
        require(std::isfinite(x.amplitude) && x.amplitude >= 0.0, "WaveComponent.amplitude", "must be finite and >= 0",
                x.amplitude);
        require_positive("WaveComponent.omega", x.omega);
        require_positive("WaveComponent.k", x.k);
        require_finite("WaveComponent.direction", x.direction);
        require_finite("WaveComponent.phase", x.phase);
    }
    WaveField w;
    w.g_ = gravity;
    for (const auto& x : c)
        if (x.amplitude > 0.0) w.c_.push_back(x);
    return w;
}

double WaveField::spectral_density(const IrregularSeaParams& p, double w) {
    if (!(w > 0.0)) return 0.0;
    const double wp = 2.0 * kPi / p.peak_period;
    const double r = wp / w;
    // Pierson-Moskowitz shape in Hs, wp: (5/16) Hs^2 wp^4 w^-5 exp(-1.25 (wp/w)^4).
    const double pm = 5.0 / 16.0 * p.significant_height * p.significant_height * std::pow(wp, 4) * std::pow(w, -5.0) *
                      std::exp(-1.25 * r * r * r * r);
    if (p.spectrum == WaveSpectrum::ittc || p.gamma == 1.0) return pm;
    const double sigma = w <= wp ? 0.07 : 0.09;
    const double d = (w - wp) / (sigma * wp);
    // JONSWAP; the normalisation to Hs is done on the discrete components.
    return pm * std::pow(p.gamma, std::exp(-0.5 * d * d));
}

namespace {
// Uniform in [0, 1) from the top 53 bits (same on every standard library).
double uniform(std::mt19937_64& g) {
    return static_cast<double>(g() >> 11) * 0x1.0p-53;
}
}  // namespace

WaveField WaveField::irregular(const IrregularSeaParams& p) {
    p.validate();
    WaveField w;
    w.g_ = p.gravity;
    if (p.significant_height == 0.0) return w;
    std::mt19937_64 gen(p.seed);
    const int n = p.components;
    const double wp = 2.0 * kPi / p.peak_period;
    const double lo = p.omega_min_factor * wp, hi = p.omega_max_factor * wp;
    const double dw = (hi - lo) / n;
    // Direction strata in a random order (Fisher-Yates with our own uniform).
    std::vector<int> strata(n);
    std::iota(strata.begin(), strata.end(), 0);
    for (int i = n - 1; i > 0; --i) {
        const int j = static_cast<int>(uniform(gen) * (i + 1));
        std::swap(strata[i], strata[std::min(j, i)]);
    }
    // Inverse CDF of D(b) ~ cos^s(b) on [-pi/2, pi/2], tabulated once.
    const int nt = 2001;
    std::vector<double> cdf(nt, 0.0), ang(nt);
    for (int i = 0; i < nt; ++i) ang[i] = -0.5 * kPi + kPi * i / (nt - 1);
    for (int i = 1; i < nt; ++i) {
        auto d = [&](double b) { return std::pow(std::max(std::cos(b), 0.0), p.spreading_exponent); };
        cdf[i] = cdf[i - 1] + 0.5 * (d(ang[i - 1]) + d(ang[i])) * (ang[i] - ang[i - 1]);
    }
    for (double& c : cdf) c /= cdf.back();
    double m0 = 0.0;
    for (int j = 0; j < n; ++j) {
        WaveComponent c{};
        c.omega = lo + (j + uniform(gen)) * dw;
        c.k = c.omega * c.omega / p.gravity;
        c.amplitude = std::sqrt(2.0 * spectral_density(p, c.omega) * dw);
        const double u = (strata[j] + uniform(gen)) / n;
        double b = 0.0;
        if (p.spreading_exponent > 0.0) {
            const auto it = std::lower_bound(cdf.begin(), cdf.end(), u);
            const std::size_t i = std::clamp<std::size_t>(it - cdf.begin(), 1, nt - 1);
            const double f = (u - cdf[i - 1]) / std::max(cdf[i] - cdf[i - 1], 1e-300);
            b = ang[i - 1] + f * (ang[i] - ang[i - 1]);
        }
        c.direction = p.direction + b;
        c.phase = 2.0 * kPi * uniform(gen);
        m0 += 0.5 * c.amplitude * c.amplitude;
        w.c_.push_back(c);
    }
    // Discrete m0 = Hs^2 / 16 exactly (the band and the discretisation lose a little energy).
    const double scale = std::sqrt(p.significant_height * p.significant_height / 16.0 / m0);
    for (auto& c : w.c_) c.amplitude *= scale;
    return w;
}

double WaveField::elevation(double t, double n, double e) const {
    double z = 0.0;
    for (const auto& c : c_)
        z += c.amplitude *
             std::cos(c.omega * t - c.k * (n * std::cos(c.direction) + e * std::sin(c.direction)) + c.phase);
    return z;
}

double WaveField::pressure_over_rho(double t, double n, double e, double d) const {
    double p = g_ * d;
    const double zc = std::max(d, 0.0);
    for (const auto& c : c_)
        p += g_ * c.amplitude * std::exp(-c.k * zc) *
             std::cos(c.omega * t - c.k * (n * std::cos(c.direction) + e * std::sin(c.direction)) + c.phase);
    return p;
}

const WaveComponent& WaveField::dominant() const {
    if (c_.empty()) throw std::logic_error("WaveField::dominant: calm water has no component");
    return *std::max_element(c_.begin(), c_.end(),
                             [](const WaveComponent& a, const WaveComponent& b) { return a.amplitude < b.amplitude; });
}

}  // namespace detune::plant
