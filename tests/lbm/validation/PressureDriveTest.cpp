// Validation of the pressure drive (density inlet/outlet planes, anti-bounce-back; Ginzburg,
// Verhaeghe & d'Humieres 2008) against the body force (Guo et al. 2002) on the same geometry:
// a slit, a row of simple cubic cells (Zick & Homsy 1982) and the seed paper's walled duct.
// The body force is the accurate drive; the planes carry an end effect that falls as 1/L.
#include "packfoam/core/Voxeliser.hpp"
#include "packfoam/lbm/Solver.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

using namespace packfoam;
using namespace packfoam::lbm;

namespace {

double solveK(LatticeGeometry g, Drive drive, double tolerance = 1e-8)
{
    SolverSettings s;
    s.drive = drive;
    s.tolerance = tolerance;
    s.force = 1e-6;
    s.progress = false;
    const LatticeSolution r = solveLatticePermeability(g, s);
    EXPECT_TRUE(r.converged) << toString(drive);
    std::cout << toString(drive) << ": k = " << r.latticePermeability << " cells^2, " << r.steps << " steps\n";
    return r.latticePermeability;
}

} // namespace

TEST(PressureDrive, SlitApproachesBodyForceAsTheSlitGrows)
{
    // Poiseuille between walls y = 0 and y = 8. The anti-bounce-back planes feel the shear of
    // the diagonal links and put the pressure drop about 0.4 cells inside each face (measured:
    // +5.4 % at L = 16, +1.3 % at L = 64, independent of tau): a first-order end effect.
    std::array<double, 2> excess{};
    for (int n = 0; n < 2; ++n) {
        const auto g = LatticeGeometry::empty({1, 8, 16 << n}, {true, false, true});
        const double body = solveK(g, Drive::BodyForce, 1e-10);
        EXPECT_NEAR(body, (64 + 0.5) / 12, 1e-6 * body); // the nodal midpoint rule of w^2/12
        excess[n] = solveK(g, Drive::Pressure, 1e-10) / body - 1;
    }
    EXPECT_GT(excess[0], 0);
    EXPECT_LT(excess[0], 0.07);
    EXPECT_LT(excess[1], 0.6 * excess[0]);
}

TEST(PressureDrive, RowOfSphereCellsMatchesBodyForce)
{
    // Three simple cubic cells (c = 0.125) in a row along the flow: the inlet and outlet planes
    // cut the pore space between spheres, where the periodic flow is nearly uniform.
    const int n = 16;
    Packing p;
    p.box.length = {1, 1, 3};
    p.box.periodic = {true, true, true};
    const double a = std::cbrt(3 * 0.125 / (4 * std::numbers::pi));
    for (int k = 0; k < 3; ++k) p.spheres.push_back({{0.5, 0.5, 0.5 + k}, a});
    const VoxelGrid grid = voxelise(p, 3 * n);
    auto g = LatticeGeometry::fromVoxels(grid, {true, true, true});
    g.wallCuts = computeWallCuts(p, g, grid.spacing);
    const double body = solveK(g, Drive::BodyForce, 1e-7);
    const double pressure = solveK(g, Drive::Pressure, 1e-7);
    std::cout << "row of 3 cells, " << n << " per cell: pressure / body force - 1 = " << pressure / body - 1 << "\n";
    EXPECT_NEAR(pressure / body, 1, 0.04); // measured +2.9 %: the end effect over 48 cells
}

TEST(PressureDrive, WalledDuctOfTheSeedPaper)
{
    // The paper's set-up (Section 5): walls on the four side faces, flow along z; random spheres.
    Packing p;
    p.box.length = {1, 1, 1};
    p.box.periodic = {false, false, false};
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.12, 0.88);
    while (p.spheres.size() < 12) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        bool free = true;
        for (const auto& s : p.spheres) free = free && norm(c - s.centre) > 0.25;
        if (free) p.spheres.push_back({c, 0.12});
    }
    const VoxelGrid grid = voxelise(p, 24);
    auto g = LatticeGeometry::fromVoxels(grid, {false, false, true});
    g.wallCuts = computeWallCuts(p, g, grid.spacing);
    const double body = solveK(g, Drive::BodyForce, 1e-7);
    const double pressure = solveK(g, Drive::Pressure, 1e-7);
    std::cout << "walled duct: pressure / body force - 1 = " << pressure / body - 1 << "\n";
    // The periodic body-force run joins the end faces, the open planes do not, and the planes'
    // end effect is over 24 cells only: measured +5.2 %.
    EXPECT_NEAR(pressure / body, 1, 0.07);
}
