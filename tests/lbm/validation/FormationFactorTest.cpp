// Validation of the conduction solve (lbm/src/Conduction.cpp) against exact results: straight
// slits and channels along the axes conduct as their open area, F = 1/eps, with the flow axis
// periodic or between Dirichlet planes; an all-fluid box has F = 1; the simple cubic array of
// insulating spheres against Rayleigh's (1892) multipole solution with the coefficients of
// McKenzie, McPhedran & Derrick (1978), and the staircase's first-order convergence to it.
#include "packfoam/core/Voxeliser.hpp"
#include "packfoam/lbm/Conduction.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <numbers>

using namespace packfoam;
using namespace packfoam::lbm;

namespace {

ConductionResult conduction(const LatticeGeometry& g, int flowAxis)
{
    ConductionSettings s;
    s.flowAxis = flowAxis;
    return solveConduction(g, s);
}

/// sigma_eff / sigma_fluid of the simple cubic array of insulating spheres at solid fraction f:
/// Rayleigh (1892) as extended by McKenzie, McPhedran & Derrick (1978),
/// 1 + 3f / (1/T1 - f - 1.305 T3 f^(10/3) / (1 - 0.0723 T3 f^(14/3)) - 0.0420 T5 f^(14/3)),
/// T_n = (s - 1)/(s + (n + 1)/n) with s = sigma_sphere/sigma_fluid = 0. The f^(14/3) terms move
/// it by less than 2e-5 at f = 0.27 and the neglected ones (f^6 and beyond) by less still.
double rayleighArray(double f)
{
    const auto t = [](double n) { return -1 / ((n + 1) / n); };
    const double f103 = std::pow(f, 10.0 / 3.0), f143 = std::pow(f, 14.0 / 3.0);
    const double d = 1 / t(1) - f - 1.305 * t(3) * f103 / (1 - 0.0723 * t(3) * f143) - 0.0420 * t(5) * f143;
    return 1 + 3 * f / d;
}

constexpr double arrayRadius = 0.4; ///< solid fraction 4/3 pi a^3 = 0.268

/// F of the voxelised array at `cells` per unit cell against Rayleigh's, F / F_exact - 1, each
/// resolution solved once per test program.
double arrayError(int cells)
{
    static std::map<int, double> done;
    if (auto it = done.find(cells); it != done.end()) return it->second;
    Packing p;
    p.box.length = {1, 1, 1};
    p.box.periodic = {true, true, true};
    p.spheres.push_back({{0.5, 0.5, 0.5}, arrayRadius}); // centred on a cell corner
    const auto g = LatticeGeometry::fromVoxels(voxelise(p, cells), {true, true, true});
    const ConductionResult r = conduction(g, 2);
    EXPECT_TRUE(r.converged);
    const double f = 4 * std::numbers::pi * std::pow(arrayRadius, 3) / 3;
    const double exact = 1 / rayleighArray(f);
    const double error = r.formationFactor / exact - 1;
    std::cout << "SC array a = " << arrayRadius << ", " << cells << "^3: F " << r.formationFactor << " (Rayleigh " << exact
              << "), F/F_exact - 1 = " << error << ", porosity " << r.porosity << " (exact " << 1 - f << "), "
              << r.iterations << " iterations, " << r.wallTime << " s\n";
    return done[cells] = error;
}

/// A straight pore along `flowAxis` in a 6 x 7 x 8 box: a slit (solid the first two layers
/// normal to the next axis) or a rectangular channel (also the first three normal to the third).
LatticeGeometry straightPore(int flowAxis, bool periodicFlow, bool periodicSides, bool channel)
{
    std::array<bool, 3> periodic{periodicSides, periodicSides, periodicSides};
    periodic[static_cast<std::size_t>(flowAxis)] = periodicFlow;
    auto g = LatticeGeometry::empty({6, 7, 8}, periodic);
    const auto a1 = static_cast<std::size_t>((flowAxis + 1) % 3), a2 = static_cast<std::size_t>((flowAxis + 2) % 3);
    for (std::size_t c = 0; c < g.cellCount(); ++c) {
        const auto x = g.coordinates(c);
        g.solid[c] = x[a1] < 2 || (channel && x[a2] < 3);
    }
    return g;
}

} // namespace

TEST(FormationFactor, AllFluidBoxIsOne)
{
    for (int flow = 0; flow < 3; ++flow)
        for (bool periodicFlow : {true, false}) {
            std::array<bool, 3> periodic{false, true, false};
            periodic[static_cast<std::size_t>(flow)] = periodicFlow;
            const ConductionResult r = conduction(LatticeGeometry::empty({5, 6, 7}, periodic), flow);
            EXPECT_NEAR(r.formationFactor, 1, 1e-12) << "flow " << flow;
        }
}

TEST(FormationFactor, StraightSlitsAndChannelsConductAsTheirOpenArea)
{
    for (int flow = 0; flow < 3; ++flow)
        for (bool periodicFlow : {true, false})
            for (bool periodicSides : {true, false})
                for (bool channel : {false, true}) {
                    const auto g = straightPore(flow, periodicFlow, periodicSides, channel);
                    const ConductionResult r = conduction(g, flow);
                    EXPECT_TRUE(r.converged);
                    EXPECT_NEAR(r.formationFactor * g.porosity(), 1, 1e-10)
                        << "flow " << flow << (periodicFlow ? " periodic" : " walled") << (channel ? " channel" : " slit");
                    EXPECT_NEAR(r.electricalTortuosity, 1, 1e-10);
                    ASSERT_TRUE(r.archieExponent.has_value());
                    EXPECT_NEAR(*r.archieExponent, 1, 1e-9);
                }
}

TEST(FormationFactor, SimpleCubicArrayConvergesToRayleigh)
{
    // Measured (docs/lbm.md): +2.25 %, +1.26 %, +1.18 % at 32, 48, 64 cells per cell, the
    // staircase's first order (0.92 from 32 to 64) with the voxel porosity's scatter on top.
    const double e32 = arrayError(32), e48 = arrayError(48), e64 = arrayError(64);
    const double order = std::log(std::abs(e32) / std::abs(e64)) / std::log(2.0);
    std::cout << "SC array: observed order " << order << " (32 to 64)\n";
    EXPECT_LT(std::abs(e48), std::abs(e32));
    EXPECT_LT(std::abs(e64), std::abs(e48));
    EXPECT_LT(std::abs(e64), 0.015);
    EXPECT_GT(order, 0.6);
    EXPECT_LT(order, 1.5);
}

// The accuracy table of docs/lbm.md: build/tests/FormationFactorTest
// --gtest_also_run_disabled_tests --gtest_filter='*AccuracyTable*'.
TEST(FormationFactor, DISABLED_AccuracyTable)
{
    for (int cells : {16, 24, 32, 48, 64, 96, 128}) arrayError(cells);
}
