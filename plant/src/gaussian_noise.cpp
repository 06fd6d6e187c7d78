#include "detune/plant/gaussian_noise.hpp"

#include <cmath>

#include "detune/plant/angle.hpp"

namespace detune::plant {

double GaussianNoise::standard() {
    // 53-bit uniforms: u1 in (0, 1] (log stays finite), u2 in [0, 1).
    constexpr double kScale = 1.0 / 9007199254740992.0;  // 2^-53
    const double u1 = (static_cast<double>(gen_() >> 11) + 1.0) * kScale;
    const double u2 = static_cast<double>(gen_() >> 11) * kScale;
    // Box-Muller; the sine partner is discarded so each call is self-contained.
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

double quantise(double x, double quantum) {
    return quantum > 0.0 ? quantum * std::round(x / quantum) : x;
}

}  // namespace detune::plant
