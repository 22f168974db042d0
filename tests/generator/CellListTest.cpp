// Tests of CellList: candidate pairs and neighbours against brute force, periodic boxes only
// one or two cells wide included (no pair may be missed or visited twice).
#include "packfoam/generator/CellList.hpp"

#include "packfoam/core/Error.hpp"
#include "packfoam/generator/Random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <utility>

namespace packfoam {
namespace {

struct Case {
    Vec3 length;
    std::array<bool, 3> periodic;
    double cell;
};

std::vector<Vec3> randomPoints(const Box& box, std::size_t n, Rng& rng)
{
    std::vector<Vec3> p(n);
    for (Vec3& q : p)
        for (int k = 0; k < 3; ++k)
            q[k] = uniform(rng, 0, box.length[k]);
    return p;
}

class CellListPairs : public ::testing::TestWithParam<Case> {};

TEST_P(CellListPairs, VisitsEveryClosePairExactlyOnce)
{
    const Case c = GetParam();
    const Box box{c.length, c.periodic};
    Rng rng(7);
    const std::vector<Vec3> p = randomPoints(box, 300, rng);
    CellList cells(box, c.cell);
    cells.build(p);

    std::multiset<std::pair<std::size_t, std::size_t>> visited;
    cells.forEachPair([&](std::size_t i, std::size_t j) {
        ASSERT_NE(i, j);
        visited.insert({std::min(i, j), std::max(i, j)});
    });
    // No pair twice.
    for (const auto& pr : visited)
        EXPECT_EQ(visited.count(pr), 1u) << pr.first << ' ' << pr.second;
    // Every pair closer than the cell size (minimum image) is among them.
    std::size_t close = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (std::size_t j = i + 1; j < p.size(); ++j)
            if (norm(box.separation(p[i], p[j])) < c.cell) {
                ++close;
                EXPECT_EQ(visited.count({i, j}), 1u) << "missed pair " << i << ' ' << j;
            }
    EXPECT_GT(close, 0u);
}

TEST_P(CellListPairs, NeighboursOfAPointIncludeAllCloseOnesOnce)
{
    const Case c = GetParam();
    const Box box{c.length, c.periodic};
    Rng rng(11);
    const std::vector<Vec3> p = randomPoints(box, 200, rng);
    CellList cells(box, c.cell);
    cells.build(p);
    for (const Vec3& q : randomPoints(box, 20, rng)) {
        std::multiset<std::size_t> seen;
        cells.forEachNear(q, [&](std::size_t j) { seen.insert(j); });
        for (std::size_t j : seen)
            EXPECT_EQ(seen.count(j), 1u);
        for (std::size_t j = 0; j < p.size(); ++j) {
            if (norm(box.separation(q, p[j])) < c.cell) {
                EXPECT_EQ(seen.count(j), 1u) << "missed " << j;
            }
        }
    }
}

INSTANTIATE_TEST_SUITE_P(
    Boxes, CellListPairs,
    ::testing::Values(Case{{1, 1, 1}, {false, false, false}, 0.15},
                      Case{{1, 1, 1}, {true, true, true}, 0.15},
                      Case{{1, 0.7, 2}, {true, false, true}, 0.2},
                      Case{{0.5, 0.5, 0.5}, {true, true, true}, 0.3},   // one cell per axis
                      Case{{0.5, 0.5, 0.5}, {true, true, true}, 0.24},  // two cells per axis
                      Case{{0.5, 0.8, 0.5}, {true, false, true}, 0.26}, // mixed, 1 and 3 cells
                      Case{{0.6, 0.6, 0.6}, {false, false, false}, 0.29}));

TEST(CellList, CellsAreAtLeastTheRequestedSize)
{
    const Box box{{1, 2, 3}, {true, false, true}};
    const CellList cells(box, 0.3);
    for (int k = 0; k < 3; ++k)
        EXPECT_GE(cells.cellSize()[k], 0.3);
    EXPECT_EQ(cells.cellsPerAxis()[1], 6);
}

TEST(CellList, RejectsANonPositiveCellSize)
{
    const Box box{{1, 1, 1}, {false, false, false}};
    EXPECT_THROW(CellList(box, 0), InputError);
    EXPECT_THROW(CellList(box, -1), InputError);
}

} // namespace
} // namespace packfoam
