// Validation of the pore-network permeability on the simple cubic array against Zick & Homsy
// (1982, Table 2): the facet Hagen-Poiseuille model is a coarse estimate; its error is stated
// in docs/pores.md and bounded here so that a change of the model that worsens it is caught.
#include "packfoam/pores/NetworkFlow.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

using namespace packfoam;
using namespace packfoam::pores;

namespace {

struct ZickHomsy {
    double c, kOverA2;
    double allowed; ///< |relative error| the facet model keeps (measured: docs/pores.md)
};

double networkKOverA2(double c)
{
    const double L = 1e-3;
    const double a = L * std::cbrt(3 * c / (4 * std::numbers::pi));
    Packing p;
    p.box.length = {L, L, L};
    p.box.periodic = {true, true, true};
    p.spheres = {{{L / 2, L / 2, L / 2}, a}};
    return networkPermeability(buildPoreNetwork(p), 2).permeability / (a * a);
}

} // namespace

class SimpleCubicNetwork : public ::testing::TestWithParam<ZickHomsy> {};

TEST_P(SimpleCubicNetwork, PermeabilityAgainstZickHomsy)
{
    const ZickHomsy z = GetParam();
    const double k = networkKOverA2(z.c);
    const double error = k / z.kOverA2 - 1;
    std::printf("c %.4f: network k/a^2 %.5g, Zick & Homsy %.5g, error %+.1f %%\n", z.c, k, z.kOverA2, 100 * error);
    // Measured +42, +12, -14, -43, -66, -80 %: best near c = 0.1-0.2, an underestimate towards
    // touching, where the flow through the cusps beside the narrow throat is not modelled.
    EXPECT_LT(std::abs(error), z.allowed);
}

INSTANTIATE_TEST_SUITE_P(ZickHomsy1982, SimpleCubicNetwork,
                         ::testing::Values(ZickHomsy{0.064, 1.2357, 0.5}, ZickHomsy{0.125, 0.41421, 0.2},
                                           ZickHomsy{0.216, 0.13824, 0.2}, ZickHomsy{0.343, 0.04207, 0.5},
                                           ZickHomsy{0.45, 0.01757, 0.75}, ZickHomsy{0.5236, 0.01008, 0.85}));
