// Validation: one sphere in a periodic cube is the simple cubic array; its permeability
// k/a^2 = 2/(9 c K) against Zick & Homsy (1982), Table 2 (../shared/reference/permeability.md).
// Also: TRT's tau independence, BGK's tau dependence, and the observed order of convergence.
#include "packfoam/core/Voxeliser.hpp"
#include "packfoam/lbm/Solver.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>

using namespace packfoam;
using namespace packfoam::lbm;

namespace {

/// Zick & Homsy (1982), Table 2: k / a^2.
double zickHomsy(double c) { return c == 0.125 ? 0.41421 : 0.13824; }

struct ArrayRun {
    double relativeError; ///< k / k_ZH - 1
    double radiusCells;
};

ArrayRun runArray(double c, int cells, CollisionModel model, double tau)
{
    Packing p;
    p.box.length = {1, 1, 1};
    p.box.periodic = {true, true, true};
    const double a = std::cbrt(3 * c / (4 * std::numbers::pi));
    p.spheres.push_back({{0.5, 0.5, 0.5}, a}); // centred on a cell corner
    const VoxelGrid grid = voxelise(p, cells);
    const auto g = LatticeGeometry::fromVoxels(grid, {true, true, true});
    SolverSettings s;
    s.collision = model;
    s.tau = tau;
    s.tolerance = 1e-7;
    s.progress = false;
    s.force = 1e-6;
    const LatticeSolution r = solveLatticePermeability(g, s);
    EXPECT_TRUE(r.converged);
    const double aCells = a * cells;
    const ArrayRun run{r.latticePermeability / (aCells * aCells) / zickHomsy(c) - 1, aCells};
    std::cout << "c " << c << ", " << cells << "^3 (a = " << aCells << " cells), " << toString(model) << " tau " << tau
              << ": k/k_ZH - 1 = " << run.relativeError << ", " << r.steps << " steps, " << r.mlups << " MLUPS\n";
    return run;
}

} // namespace

TEST(SimpleCubicArray, DiluteWithinTwoPercentAtTenCells)
{
    const ArrayRun r = runArray(0.125, 32, CollisionModel::Trt, 1.0);
    EXPECT_GT(r.radiusCells, 9.5);
    EXPECT_LT(std::abs(r.relativeError), 0.02);
}

TEST(SimpleCubicArray, DenseWithinThreePercentAtTwelveCells)
{
    // Halfway bounce-back on the staircase sphere: about -2.8 % here (first order in 1/a).
    const ArrayRun r = runArray(0.216, 32, CollisionModel::Trt, 1.0);
    EXPECT_LT(std::abs(r.relativeError), 0.03);
}

TEST(SimpleCubicArray, TrtIsIndependentOfTauBgkIsNot)
{
    const double trtLow = runArray(0.216, 24, CollisionModel::Trt, 0.7).relativeError;
    const double trtHigh = runArray(0.216, 24, CollisionModel::Trt, 1.6).relativeError;
    EXPECT_LT(std::abs((1 + trtHigh) / (1 + trtLow) - 1), 0.003);
    const double bgkLow = runArray(0.216, 24, CollisionModel::Bgk, 0.7).relativeError;
    const double bgkHigh = runArray(0.216, 24, CollisionModel::Bgk, 1.6).relativeError;
    EXPECT_GT(std::abs((1 + bgkHigh) / (1 + bgkLow) - 1), 0.01);
}

TEST(SimpleCubicArray, ErrorFallsWithResolution)
{
    // Observed order p = log(e_coarse / e_fine) / log(2) across 16^3 and 32^3.
    const double coarse = runArray(0.216, 16, CollisionModel::Trt, 1.0).relativeError;
    const double fine = runArray(0.216, 32, CollisionModel::Trt, 1.0).relativeError;
    const double order = std::log(std::abs(coarse) / std::abs(fine)) / std::log(2.0);
    std::cout << "observed order of convergence: " << order << "\n";
    EXPECT_LT(std::abs(fine), std::abs(coarse));
    EXPECT_GT(order, 0.7);
}
