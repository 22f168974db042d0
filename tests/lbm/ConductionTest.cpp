// Tests of lbm/src/Conduction.cpp: the all-fluid box, closed pores and dead ends that carry no
// current, a blocked sample (F infinite), the lattice Wiener bounds, the solve's independence of the axis it is posed on and of its
// tolerance, the iteration cap and the refusal of a lattice without fluid. The exact results
// (channels, the sphere array) are in validation/FormationFactorTest.cpp.
#include "packfoam/lbm/Conduction.hpp"

#include "TestSupport.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Voxeliser.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>

using namespace packfoam;
using namespace packfoam::lbm;

namespace {

ConductionResult conduction(const LatticeGeometry& g, int flowAxis, double tolerance = ConductionSettings{}.tolerance)
{
    ConductionSettings s;
    s.flowAxis = flowAxis;
    s.tolerance = tolerance;
    return solveConduction(g, s);
}

/// A square channel of w x w cells along z in an n x n x len box, the rest solid.
LatticeGeometry channel(int n, int w, int len, bool periodicFlow)
{
    auto g = LatticeGeometry::empty({n, n, len}, {false, false, periodicFlow});
    for (int k = 0; k < len; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                g.solid[g.index(i, j, k)] = i >= w || j >= w;
    return g;
}

/// One sphere of radius a in a periodic unit cube at `cells` per edge, its centre on a cell corner.
LatticeGeometry sphereCell(double a, int cells)
{
    Packing p;
    p.box.length = {1, 1, 1};
    p.box.periodic = {true, true, true};
    p.spheres.push_back({{0.5, 0.5, 0.5}, a});
    return LatticeGeometry::fromVoxels(voxelise(p, cells), {true, true, true});
}

} // namespace

TEST(Conduction, AllFluidBoxHasUnitFormationFactor)
{
    for (bool periodicFlow : {true, false})
        for (bool periodicSides : {true, false}) {
            const auto g = LatticeGeometry::empty({4, 5, 6}, {periodicSides, periodicSides, periodicFlow});
            const ConductionResult r = conduction(g, 2);
            EXPECT_NEAR(r.formationFactor, 1, 1e-12) << periodicFlow << periodicSides;
            EXPECT_NEAR(r.electricalTortuosity, 1, 1e-12);
            EXPECT_FALSE(r.archieExponent.has_value());
            EXPECT_TRUE(r.converged);
        }
}

TEST(Conduction, ClosedPoreAndOneCellDeadEndCarryNoCurrent)
{
    // A 2 x 2 channel along z in a 6 x 6 x 8 box; a closed pore (one isolated cell, and a 2 x 1 x 2
    // cluster) and a dead end (a side pocket one cell thick along the flow) add fluid, not current.
    for (bool periodicFlow : {true, false}) {
        const auto plain = channel(6, 2, 8, periodicFlow);
        auto g = plain;
        g.solid[g.index(4, 4, 1)] = 0;
        for (int k = 4; k < 6; ++k)
            for (int i = 3; i < 5; ++i) g.solid[g.index(i, 4, k)] = 0;
        for (int i = 2; i < 5; ++i) g.solid[g.index(i, 0, 3)] = 0;
        const ConductionResult a = conduction(plain, 2), b = conduction(g, 2);
        EXPECT_NEAR(b.effectiveConductivity, a.effectiveConductivity, 1e-10) << periodicFlow;
        EXPECT_GT(b.porosity, a.porosity);
        EXPECT_TRUE(b.converged);
    }
}

TEST(Conduction, BlockedSampleHasNoConductivity)
{
    for (bool periodicFlow : {true, false}) {
        auto g = LatticeGeometry::empty({4, 4, 6}, {true, true, periodicFlow});
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i) g.solid[g.index(i, j, 2)] = 1;
        const ConductionResult r = conduction(g, 2);
        EXPECT_NEAR(r.effectiveConductivity, 0, 1e-10) << periodicFlow;
        EXPECT_TRUE(std::isinf(r.formationFactor));
    }
}

TEST(Conduction, CellsJoinedOnlyAtAnEdgeConductNothing)
{
    // D3Q19 links join (0,0,0) and (1,0,1), so the flow percolates; no face does, so no current.
    for (bool periodicFlow : {true, false}) {
        auto g = LatticeGeometry::empty({2, 1, 2}, {false, false, periodicFlow});
        std::fill(g.solid.begin(), g.solid.end(), std::uint8_t{1});
        g.solid[g.index(0, 0, 0)] = 0;
        g.solid[g.index(1, 0, 1)] = 0;
        EXPECT_EQ(findPoreClusters(g, 2).percolatingCount(), 1u);
        const ConductionResult r = conduction(g, 2);
        EXPECT_TRUE(std::isinf(r.formationFactor)) << periodicFlow;
        EXPECT_FALSE(r.archieExponent.has_value());
    }
}

TEST(Conduction, SameSampleAlongEachAxisGivesTheSameFormationFactor)
{
    // A sphere cell solved along z, and the same cell shifted so that the sphere is off centre,
    // posed along x and y: the cube's symmetry makes all equal.
    Packing p;
    p.box.length = {1, 1, 1};
    p.box.periodic = {true, true, true};
    p.spheres.push_back({{0.4, 0.3, 0.6}, 0.4});
    const auto g = LatticeGeometry::fromVoxels(voxelise(p, 20), {true, true, true});
    const double fz = conduction(g, 2).formationFactor;
    // Rotate the voxels (x, y, z) -> (z, x, y) and solve along x: the same problem.
    auto rotated = g;
    for (int k = 0; k < 20; ++k)
        for (int j = 0; j < 20; ++j)
            for (int i = 0; i < 20; ++i) rotated.solid[rotated.index(k, i, j)] = g.solid[g.index(i, j, k)];
    EXPECT_NEAR(conduction(rotated, 0).formationFactor / fz, 1, 1e-8);
    EXPECT_GT(fz, 1);
}

TEST(Conduction, FormationFactorIsSettledAtTheDefaultTolerance)
{
    for (bool periodicFlow : {true, false}) {
        auto g = sphereCell(0.45, 24);
        g.periodic[2] = periodicFlow;
        const double loose = conduction(g, 2, ConductionSettings{}.tolerance).formationFactor;
        const double tight = conduction(g, 2, 1e-13).formationFactor;
        EXPECT_NEAR(loose / tight, 1, 1e-7) << periodicFlow;
    }
}

TEST(Conduction, SphereRowLiesWithinTheLatticeWienerBounds)
{
    // Thomson's principle with the straight current of the fully open columns bounds sigma from
    // below; Dirichlet's with the linear potential bounds it from above by the open flow faces
    // per cross-section. Both hold exactly on the lattice, periodic or walled along the flow.
    Packing p;
    p.box.length = {1, 1, 2};
    p.box.periodic = {true, true, true};
    p.spheres.push_back({{0.5, 0.5, 0.5}, 0.4});
    p.spheres.push_back({{0.5, 0.5, 1.5}, 0.4});
    const VoxelGrid grid = voxelise(p, 32);
    for (bool periodicFlow : {true, false}) {
        const auto g = LatticeGeometry::fromVoxels(grid, {true, true, periodicFlow});
        const int n = g.cells[0], len = g.cells[2];
        double openColumns = 0, openFaces = 0;
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                bool open = true;
                for (int k = 0; k < len; ++k) {
                    const bool fluid = !g.solid[g.index(i, j, k)];
                    open = open && fluid;
                    if (k + 1 < len) openFaces += fluid && !g.solid[g.index(i, j, k + 1)];
                    else if (periodicFlow) openFaces += fluid && !g.solid[g.index(i, j, 0)];
                }
                if (!periodicFlow) openFaces += !g.solid[g.index(i, j, 0)] + !g.solid[g.index(i, j, len - 1)];
                openColumns += open;
            }
        const double cross = n * n, sections = periodicFlow ? len : len + 1;
        const ConductionResult r = conduction(g, 2);
        EXPECT_TRUE(r.converged);
        EXPECT_GT(r.effectiveConductivity, openColumns / cross) << periodicFlow;
        EXPECT_LT(r.effectiveConductivity, openFaces / (sections * cross)) << periodicFlow;
        ASSERT_TRUE(r.archieExponent.has_value());
        EXPECT_GT(*r.archieExponent, 1);
    }
}

TEST(Conduction, IterationCapIsReported)
{
    ConductionSettings s;
    s.maxIterations = 2;
    const ConductionResult r = solveConduction(sphereCell(0.45, 16), s);
    EXPECT_FALSE(r.converged);
    EXPECT_LE(r.iterations, 2);
    EXPECT_GT(r.relativeResidual, s.tolerance);
}

TEST(Conduction, LatticeWithoutFluidIsRefused)
{
    auto g = LatticeGeometry::empty({3, 3, 3}, {true, true, true});
    std::fill(g.solid.begin(), g.solid.end(), std::uint8_t{1});
    EXPECT_NE(test::errorOf<InputError>([&] { conduction(g, 2); }).find("no fluid cell"), std::string::npos);
}
