// Tests of lbm/src/Lattice.cpp: fluid-node numbering, the AA slots (a bijection with halfway
// bounce-back at solids and walls) and the percolation check.
#include "packfoam/lbm/Lattice.hpp"

#include "packfoam/lbm/D3Q19.hpp"

#include <gtest/gtest.h>

#include <set>

using namespace packfoam::lbm;

namespace {

LatticeGeometry sample()
{
    auto g = LatticeGeometry::empty({5, 4, 3}, {true, false, true});
    g.solid[g.index(2, 1, 1)] = 1;
    g.solid[g.index(0, 3, 2)] = 1;
    return g;
}

} // namespace

TEST(SparseLattice, NumbersFluidCellsInOrder)
{
    const auto g = sample();
    const SparseLattice lattice(g);
    EXPECT_EQ(lattice.nodeCount(), g.cellCount() - 2);
    EXPECT_EQ(lattice.nodeOfCell()[g.index(2, 1, 1)], -1);
    for (std::size_t n = 0; n < lattice.nodeCount(); ++n) {
        EXPECT_EQ(lattice.nodeOfCell()[lattice.cellOfNode()[n]], static_cast<std::int32_t>(n));
        if (n > 0) {
            EXPECT_LT(lattice.cellOfNode()[n - 1], lattice.cellOfNode()[n]);
        }
    }
}

TEST(SparseLattice, AaSlotsAreABijectionWithBounceBack)
{
    const auto g = sample();
    const SparseLattice lattice(g);
    const std::size_t n = lattice.nodeCount(), stride = n + 3, slotStride = n + 5;
    const auto slots = lattice.aaSlots(stride, slotStride);
    std::set<std::int32_t> seen;
    for (int q = 1; q < 19; ++q)
        for (std::size_t node = 0; node < n; ++node) {
            const std::int32_t s = slots[(q - 1) * slotStride + node];
            EXPECT_TRUE(seen.insert(s).second) << "slot " << s << " used twice";
            const std::size_t target = static_cast<std::size_t>(s) % stride;
            const int qTarget = static_cast<int>(static_cast<std::size_t>(s) / stride);
            EXPECT_LT(target, n);
            const int c = lattice.cellOfNode()[node];
            const int i = c % 5, j = (c / 5) % 4, k = c / 20;
            const auto m = g.neighbour(i, j, k, D3Q19::c[q]);
            if (m && !g.solid[*m]) {
                EXPECT_EQ(qTarget, q);
                EXPECT_EQ(static_cast<std::int32_t>(target), lattice.nodeOfCell()[*m]);
            } else {
                EXPECT_EQ(qTarget, D3Q19::opposite(q)); // halfway bounce-back
                EXPECT_EQ(target, node);
            }
        }
    EXPECT_EQ(seen.size(), 18 * n);
}

TEST(LatticeGeometry, NeighbourWrapsOnlyOnPeriodicAxes)
{
    const auto g = sample();
    EXPECT_EQ(g.neighbour(4, 0, 0, {1, 0, 0}), g.index(0, 0, 0));
    EXPECT_FALSE(g.neighbour(0, 3, 0, {0, 1, 0}).has_value());
    EXPECT_FALSE(g.neighbour(0, 0, 0, {0, -1, 0}).has_value());
    EXPECT_EQ(g.neighbour(0, 0, 0, {0, 0, -1}), g.index(0, 0, 2));
}

TEST(Percolation, OpenChannelPercolates)
{
    EXPECT_FALSE(findPercolationFailure(sample(), 2).has_value());
}

TEST(Percolation, SolidPlaneBlocksFlow)
{
    auto g = LatticeGeometry::empty({6, 6, 8}, {true, true, true});
    for (int j = 0; j < 6; ++j)
        for (int i = 0; i < 6; ++i) g.solid[g.index(i, j, 4)] = 1;
    const auto why = findPercolationFailure(g, 2);
    ASSERT_TRUE(why.has_value());
    EXPECT_NE(why->find("no fluid path"), std::string::npos) << *why;
    // Along x the same lattice is open.
    EXPECT_FALSE(findPercolationFailure(g, 0).has_value());
    // One hole in the plane opens it again.
    g.solid[g.index(3, 3, 4)] = 0;
    EXPECT_FALSE(findPercolationFailure(g, 2).has_value());
}

TEST(Percolation, DiagonalLinkCarriesFlow)
{
    // Two fluid columns touching only along an edge are joined by D3Q19's diagonal links.
    auto g = LatticeGeometry::empty({4, 4, 4}, {false, false, false});
    for (auto& s : g.solid) s = 1;
    for (int k = 0; k < 2; ++k) g.solid[g.index(1, 1, k)] = 0;
    for (int k = 2; k < 4; ++k) g.solid[g.index(2, 1, k)] = 0;
    EXPECT_FALSE(findPercolationFailure(g, 2).has_value());
    g.solid[g.index(2, 1, 2)] = 1;
    g.solid[g.index(2, 2, 2)] = 0; // only a corner contact (not a D3Q19 link) remains
    EXPECT_TRUE(findPercolationFailure(g, 2).has_value());
}

TEST(Percolation, AllSolid)
{
    auto g = LatticeGeometry::empty({3, 3, 3}, {true, true, true});
    for (auto& s : g.solid) s = 1;
    EXPECT_TRUE(findPercolationFailure(g, 2).has_value());
}
