#pragma once
// Seeded Gaussian noise source for one sensor, reproducible across standard libraries.
#include <cstdint>
#include <random>

namespace detune::plant {

// std::mt19937_64 (its output sequence is fixed by the standard) followed by our own
// uniform mapping and Box-Muller transform, so the sample sequence does not depend on the
// library's std::normal_distribution.
class GaussianNoise {
  public:
    explicit GaussianNoise(std::uint64_t seed) : gen_(seed) {}
    // One N(0, 1) sample.
    double standard();
    // One N(0, sigma^2) sample; sigma = 0 returns exactly 0 and still consumes one draw, so the
    // sequence of the other channels does not depend on which noises are switched off.
    double sample(double sigma) { return sigma * standard(); }

  private:
    std::mt19937_64 gen_;
};

// SplitMix64 finaliser: derives well-separated per-sensor seeds from one scenario seed.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream);

// Rounds x to the nearest multiple of quantum; quantum 0 = no quantisation.
double quantise(double x, double quantum);

}  // namespace detune::plant
