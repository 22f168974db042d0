// Tests of pores/src/RegularTriangulation.cpp: the CGAL triangulation flattened to index arrays.
#include "packfoam/core/Error.hpp"
#include "packfoam/pores/RegularTriangulation.hpp"

#include <gtest/gtest.h>

#include <random>
#include <set>

using namespace packfoam;
using namespace packfoam::pores;

TEST(RegularTriangulation, FourSpheresMakeOneTetrahedron)
{
    const std::vector<Sphere> s{{{0, 0, 0}, 0.5}, {{1, 0, 0}, 0.4}, {{0, 1, 0}, 0.3}, {{0, 0, 1}, 0.2}};
    const TetraMesh m = regularTriangulation(s);
    ASSERT_EQ(m.cells.size(), 1u);
    EXPECT_EQ(m.edges.size(), 6u);
    for (int n : m.neighbours[0]) EXPECT_EQ(n, -1);
    std::set<int> v(m.cells[0].begin(), m.cells[0].end());
    EXPECT_EQ(v, (std::set<int>{0, 1, 2, 3}));
}

TEST(RegularTriangulation, NeighboursAreSymmetricAndEverySphereIsAVertex)
{
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0, 1), r(0.01, 0.05);
    std::vector<Sphere> s;
    while (s.size() < 200) {
        const Sphere c{{u(rng), u(rng), u(rng)}, r(rng)};
        bool free = true;
        for (const Sphere& o : s) free = free && norm(o.centre - c.centre) > o.radius + c.radius;
        if (free) s.push_back(c);
    }
    const TetraMesh m = regularTriangulation(s);
    std::set<int> used;
    for (std::size_t c = 0; c < m.cells.size(); ++c) {
        used.insert(m.cells[c].begin(), m.cells[c].end());
        for (int n : m.neighbours[c]) {
            if (n < 0) continue;
            int back = 0;
            for (int k : m.neighbours[static_cast<std::size_t>(n)]) back += k == static_cast<int>(c);
            EXPECT_EQ(back, 1);
        }
    }
    EXPECT_EQ(used.size(), s.size()); // disjoint spheres are never hidden
}

TEST(RegularTriangulation, RefusesTooFewOrFlatInput)
{
    EXPECT_THROW(regularTriangulation({{{0, 0, 0}, 1}, {{3, 0, 0}, 1}, {{0, 3, 0}, 1}}), InputError);
    EXPECT_THROW(regularTriangulation({{{0, 0, 0}, 1}, {{3, 0, 0}, 1}, {{0, 3, 0}, 1}, {{3, 3, 0}, 1}}), InputError);
    EXPECT_THROW(regularTriangulation({{{0, 0, 0}, 0}, {{3, 0, 0}, 1}, {{0, 3, 0}, 1}, {{0, 0, 3}, 1}}), InputError);
}
