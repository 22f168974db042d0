// Tests of pores/src/NetworkFlow.cpp: percolation, tortuosity and permeability on hand-made
// networks (series and parallel throats) and on the simple cubic cell, periodic and walled.
#include "packfoam/pores/NetworkFlow.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace packfoam;
using namespace packfoam::pores;

namespace {

Throat throat(int a, int b, int shiftZ, double radius, double area, double perimeter, double length)
{
    Throat t;
    t.pores = {a, b};
    t.shift = {0, 0, shiftZ};
    t.radius = radius;
    t.fluidArea = area;
    t.wettedPerimeter = perimeter;
    t.length = length;
    return t;
}

/// Pores on the z axis of a box 1 x 1 x L, periodic or walled in z.
PoreNetwork chain(std::vector<double> z, double L, bool periodic)
{
    PoreNetwork net;
    net.box.length = {1, 1, L};
    net.box.periodic = {true, true, periodic};
    net.meanSphereRadius = 0.01;
    net.porosity = 0.5;
    for (double zi : z) net.pores.push_back({{0.5, 0.5, zi}, 0.1, 1});
    return net;
}

Packing simpleCubicColumn(double L, double a, int layers, bool periodicZ)
{
    Packing p;
    p.box.length = {L, L, layers * L};
    p.box.periodic = {true, true, periodicZ};
    for (int k = 0; k < layers; ++k) p.spheres.push_back({{L / 2, L / 2, (k + 0.5) * L}, a});
    return p;
}

} // namespace

TEST(NetworkFlow, CriticalRadiusIsTheNarrowestThroatOfTheBestPath)
{
    // Walled chain 0 - 1 - 2 - 3 with throats 3, 1, 2: the path needs r <= 1.
    PoreNetwork net = chain({0.0, 1.0, 2.0, 3.0}, 3.0, false);
    net.throats = {throat(0, 1, 0, 3, 1, 1, 1), throat(1, 2, 0, 1, 1, 1, 1), throat(2, 3, 0, 2, 1, 1, 1)};
    ASSERT_TRUE(criticalThroatRadius(net, 2).has_value());
    EXPECT_DOUBLE_EQ(*criticalThroatRadius(net, 2), 1.0);
    // A wider bypass from 1 to 2 raises it to the next constriction.
    net.throats.push_back(throat(1, 2, 0, 2.5, 1, 1, 1));
    EXPECT_DOUBLE_EQ(*criticalThroatRadius(net, 2), 2.0);
}

TEST(NetworkFlow, PeriodicPercolationNeedsALoopAroundTheBox)
{
    PoreNetwork net = chain({0.0, 0.5}, 1.0, true);
    net.throats = {throat(0, 1, 0, 2, 1, 1, 0.5)};
    EXPECT_FALSE(criticalThroatRadius(net, 2).has_value()); // connected, but not around the box
    net.throats.push_back(throat(1, 0, 1, 0.7, 1, 1, 0.5));
    EXPECT_DOUBLE_EQ(*criticalThroatRadius(net, 2), 0.7);
    EXPECT_FALSE(criticalThroatRadius(net, 0).has_value()); // nothing winds along x
}

TEST(NetworkFlow, SeriesConductancesOnAPeriodicChain)
{
    const double L = 2.0;
    PoreNetwork net = chain({0.0, 0.8}, L, true);
    net.throats = {throat(0, 1, 0, 0.1, 0.3, 0.5, 0.8), throat(1, 0, 1, 0.1, 0.2, 0.9, 1.2)};
    const double g1 = throatConductance(net.throats[0]), g2 = throatConductance(net.throats[1]);
    EXPECT_NEAR(g1, 0.3 * std::pow(0.3 / 0.5, 2) / (2 * 0.8), 1e-15);
    const NetworkPermeability k = networkPermeability(net, 2);
    // k = mu Q / (A G) with Q = g_series * (pressure drop 1) and G = 1 / L, A = 1.
    EXPECT_NEAR(k.permeability, g1 * g2 / (g1 + g2) * L, 1e-9 * k.permeability);
    EXPECT_TRUE(k.percolating);
    EXPECT_NEAR(*geodesicTortuosity(net, 2), 1.0, 1e-12);
}

TEST(NetworkFlow, ParallelConductancesOnAWalledChain)
{
    // Pores at 0.1 (inlet) and 2.9 (outlet), held at p = (L - z) / L; two parallel throats.
    const double L = 3.0;
    PoreNetwork net = chain({0.1, 1.5, 2.9}, L, false);
    net.throats = {throat(0, 1, 0, 0.1, 0.3, 0.5, 1.4), throat(1, 2, 0, 0.1, 0.3, 0.5, 1.4),
                   throat(0, 1, 0, 0.1, 0.1, 0.4, 1.4)};
    const double ga = throatConductance(net.throats[0]) + throatConductance(net.throats[2]);
    const double gb = throatConductance(net.throats[1]);
    const double dp = 2.8 / L; // pressure difference between the two held pores
    const NetworkPermeability k = networkPermeability(net, 2);
    EXPECT_NEAR(k.permeability, ga * gb / (ga + gb) * dp * L, 1e-9 * k.permeability);
}

TEST(NetworkFlow, SimpleCubicCellIsStraightAndPercolatesAtItsFaceThroat)
{
    const double L = 1e-3, a = 0.35e-3;
    const PoreNetwork net = buildPoreNetwork(simpleCubicColumn(L, a, 1, true));
    for (int axis = 0; axis < 3; ++axis) {
        ASSERT_TRUE(criticalThroatRadius(net, axis).has_value());
        EXPECT_NEAR(*criticalThroatRadius(net, axis), L / std::sqrt(2.0) - a, 1e-12 * L);
        EXPECT_NEAR(*geodesicTortuosity(net, axis), 1.0, 1e-9);
    }
    EXPECT_NEAR(meanPoreRadius(net), std::sqrt(3.0) / 2 * L - a, 1e-12 * L);
    // The cubic cell is isotropic.
    const double kz = networkPermeability(net, 2).permeability;
    EXPECT_NEAR(networkPermeability(net, 0).permeability, kz, 1e-9 * kz);
}

TEST(NetworkFlow, WalledFlowAxisGivesThePeriodicPermeability)
{
    // A column of the cubic array, walled in z: the held linear pressure at its end pores makes
    // the mean gradient that the periodic jump makes.
    const double L = 1.0, a = 0.36;
    const double periodic = networkPermeability(buildPoreNetwork(simpleCubicColumn(L, a, 1, true)), 2).permeability;
    const PoreNetwork walled = buildPoreNetwork(simpleCubicColumn(L, a, 6, false));
    const NetworkPermeability k = networkPermeability(walled, 2);
    EXPECT_NEAR(k.permeability, periodic, 1e-6 * periodic);
    EXPECT_NEAR(*criticalThroatRadius(walled, 2), L / std::sqrt(2.0) - a, 1e-12);
    EXPECT_NEAR(*geodesicTortuosity(walled, 2), 1.0, 1e-9);
}

TEST(NetworkFlow, KappaHatFollowsThePaper)
{
    EXPECT_DOUBLE_EQ(kappaHat(1, 1, 1, 1), 1.0 / 8);
    EXPECT_NEAR(kappaHat(2e-4, 5e-4, 0.4, 1.5) / kappaHat(2e-4, 5e-4, 0.4, 1.0), std::pow(1.5, -2.44), 1e-12);
    EXPECT_NEAR(kappaHat(2e-4, 5e-4, 0.4, 1.0) / kappaHat(2e-4, 5e-4, 0.2, 1.0), std::pow(2.0, 2.14), 1e-12);
    EXPECT_NEAR(kappaHat(1, 0, 1, 1), 0.94 * 0.94 / 8, 1e-15);
}

TEST(NetworkFlow, SummaryCarriesTheReportKeys)
{
    const Json j = poreNetworkSummary(simpleCubicColumn(1e-3, 0.3e-3, 1, true), 2);
    for (const char* key : {"rMin", "rMax", "tortuosity", "kappaHat", "porosity", "poreCount", "throatCount",
                            "coordinationNumber", "networkPermeability", "definitions"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_GT(j["kappaHat"].get<double>(), 0);
    EXPECT_EQ(j["flowDirection"], "z");
}
