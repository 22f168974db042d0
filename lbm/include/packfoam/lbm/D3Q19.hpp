// The D3Q19 velocity set: the single table of velocities, weights and opposites used by every
// kernel (Qian, d'Humières & Lallemand 1992). Ordered so that opposite(i) = i+1 for odd i.
#pragma once

#include <array>

namespace packfoam::lbm {

struct D3Q19 {
    static constexpr int q = 19;
    /// Lattice velocities c_i; 0 is the rest population, then opposite pairs (i, i+1), i odd.
    static constexpr std::array<std::array<int, 3>, 19> c{{
        {0, 0, 0},
        {1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1},
        {1, 1, 0}, {-1, -1, 0}, {1, -1, 0}, {-1, 1, 0},
        {1, 0, 1}, {-1, 0, -1}, {1, 0, -1}, {-1, 0, 1},
        {0, 1, 1}, {0, -1, -1}, {0, 1, -1}, {0, -1, 1},
    }};
    /// Weights w_i: 1/3 at rest, 1/18 along the axes, 1/36 along the face diagonals.
    static constexpr std::array<double, 19> w{
        1.0 / 3,
        1.0 / 18, 1.0 / 18, 1.0 / 18, 1.0 / 18, 1.0 / 18, 1.0 / 18,
        1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36,
        1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36, 1.0 / 36,
    };
    /// Speed of sound squared, c_s^2 = 1/3.
    static constexpr double cs2 = 1.0 / 3.0;
    /// The index of -c_i.
    static constexpr int opposite(int i) { return i == 0 ? 0 : (i % 2 == 1 ? i + 1 : i - 1); }
};

namespace detail {
constexpr bool checkD3Q19()
{
    double sum = 0;
    for (int i = 0; i < D3Q19::q; ++i) {
        sum += D3Q19::w[i];
        const int o = D3Q19::opposite(i);
        for (int a = 0; a < 3; ++a)
            if (D3Q19::c[o][a] != -D3Q19::c[i][a]) return false;
        if (D3Q19::w[o] != D3Q19::w[i]) return false;
    }
    return sum > 1 - 1e-15 && sum < 1 + 1e-15;
}
static_assert(checkD3Q19(), "D3Q19 table: opposites or weights are wrong");
} // namespace detail

} // namespace packfoam::lbm
