// Tests of core/src/Voxeliser.cpp: cell-centre voxelisation against hand-counted cells,
// periodic images across faces, walled faces without images, supersampled solid fractions.
#include "packfoam/core/Voxeliser.hpp"

#include "packfoam/core/Error.hpp"

#include <gtest/gtest.h>

#include "TestSupport.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>
#include <numeric>

using namespace packfoam;

namespace {

Packing cube(double L, bool periodic, std::vector<Sphere> spheres)
{
    Packing p;
    p.box.length = {L, L, L};
    p.box.periodic = {periodic, periodic, periodic};
    p.spheres = std::move(spheres);
    return p;
}

std::size_t solidCount(const VoxelGrid& g) { return std::accumulate(g.solid.begin(), g.solid.end(), std::size_t{0}); }

} // namespace

TEST(Voxeliser, GridSizeFollowsLongestEdge)
{
    Packing p;
    p.box.length = {2.0, 1.0, 0.5};
    const VoxelGrid g = voxelise(p, 8);
    EXPECT_DOUBLE_EQ(g.spacing, 0.25);
    EXPECT_EQ(g.cells, (std::array<int, 3>{8, 4, 2}));
    EXPECT_EQ(g.solid.size(), 64u);
    EXPECT_EQ(solidCount(g), 0u);
    EXPECT_DOUBLE_EQ(g.porosity(), 1.0);
}

TEST(Voxeliser, SingleSphereMarksHandCountedCells)
{
    // Unit cells (h = 1) in a 10^3 box; sphere at (5,5,5) with r = 1.2: centres (i+½) at distance
    // sqrt(3)/2 = 0.866 (8 cells) and sqrt(0.25+0.25+2.25) = 1.658 (> r) -> exactly the 8 cells
    // around the corner (5,5,5).
    const VoxelGrid g = voxelise(cube(10, false, {{{5, 5, 5}, 1.2}}), 10);
    EXPECT_EQ(solidCount(g), 8u);
    for (int k = 4; k <= 5; ++k)
        for (int j = 4; j <= 5; ++j)
            for (int i = 4; i <= 5; ++i) EXPECT_EQ(g.solid[g.index(i, j, k)], 1);
    // r = 1.7 adds the 24 cells at distance 1.658 (one offset of 1.5, two of 0.5).
    EXPECT_EQ(solidCount(voxelise(cube(10, false, {{{5, 5, 5}, 1.7}}), 10)), 32u);
}

TEST(Voxeliser, SphereCentredOnCellCentre)
{
    // Centre (5.5, 5.5, 5.5), r = 1.0 (boundary included): the centre cell plus 6 face neighbours.
    EXPECT_EQ(solidCount(voxelise(cube(10, false, {{{5.5, 5.5, 5.5}, 1.0}}), 10)), 7u);
}

TEST(Voxeliser, PeriodicImageAcrossFace)
{
    // Sphere at x = 0 on a periodic box: half of its 8 cells lie at i = 9 through the image.
    const VoxelGrid g = voxelise(cube(10, true, {{{0, 5, 5}, 1.2}}), 10);
    EXPECT_EQ(solidCount(g), 8u);
    EXPECT_EQ(g.solid[g.index(0, 4, 4)], 1);
    EXPECT_EQ(g.solid[g.index(9, 4, 4)], 1);
    EXPECT_EQ(g.solid[g.index(9, 5, 5)], 1);
    // Walled box: no image, only the 4 cells inside.
    EXPECT_EQ(solidCount(voxelise(cube(10, false, {{{0, 5, 5}, 1.2}}), 10)), 4u);
}

TEST(Voxeliser, PeriodicImageAcrossCorner)
{
    const VoxelGrid g = voxelise(cube(10, true, {{{0, 0, 0}, 1.2}}), 10);
    EXPECT_EQ(solidCount(g), 8u);
    EXPECT_EQ(g.solid[g.index(9, 9, 9)], 1);
    EXPECT_EQ(g.solid[g.index(0, 9, 0)], 1);
}

TEST(Voxeliser, SolidFractionConvergesToSphereVolume)
{
    const double r = 3.1;
    const Packing p = cube(16, true, {{{0.3, 7.9, 15.8}, r}}); // crosses two periodic faces
    const VoxelGrid g = voxelise(p, 16);
    const double exact = sphereVolume(r);
    double previousError = 1e300;
    for (int s : {1, 3, 6}) {
        const auto f = solidFraction(p, g, s);
        const double volume = std::accumulate(f.begin(), f.end(), 0.0); // h = 1
        const double error = std::abs(volume - exact) / exact;
        EXPECT_LT(error, 0.05) << "supersample " << s;
        if (s == 6) {
            EXPECT_LT(error, 0.01);
        }
        if (s > 1) {
            EXPECT_LE(error, previousError * 1.5);
        }
        previousError = error;
        for (float v : f) {
            EXPECT_GE(v, 0.0f);
            EXPECT_LE(v, 1.0f);
        }
    }
    // supersample 1 is the cell-centre test.
    const auto f1 = solidFraction(p, g, 1);
    for (std::size_t c = 0; c < f1.size(); ++c) EXPECT_EQ(f1[c], static_cast<float>(g.solid[c]));
}

TEST(Voxeliser, OverlappingSpheresAreCountedOnce)
{
    const Packing p = cube(8, false, {{{4, 4, 4}, 2}, {{4, 4, 4}, 2}});
    const auto f = solidFraction(p, voxelise(p, 8), 4);
    for (float v : f) EXPECT_LE(v, 1.0f);
}

TEST(Voxeliser, BadArgumentsAreRefused)
{
    const Packing p = cube(1, true, {});
    EXPECT_THROW(voxelise(p, 0), InputError);
    EXPECT_THROW(solidFraction(p, voxelise(p, 4), 0), InputError);
    EXPECT_THROW(solidFraction(p, voxelise(p, 4), 7), InputError);
}
