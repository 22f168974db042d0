// The generator's random numbers: one seeded 64-bit Mersenne twister, and uniform
// variates built from its bits so that a seed gives the same packing on every platform.
#pragma once

#include <cstdint>
#include <random>

namespace packfoam {

using Rng = std::mt19937_64;

/// Uniform on [0, 1) with 53 random bits.
inline double uniform01(Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
/// Uniform on [a, b).
inline double uniform(Rng& rng, double a, double b) { return a + (b - a) * uniform01(rng); }

} // namespace packfoam
