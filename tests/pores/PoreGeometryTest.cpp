// Tests of pores/src/PoreGeometry.cpp: tangent spheres and circles against the hand-computable
// cases of touching equal spheres, and the tangency property for unequal ones.
#include "packfoam/pores/PoreGeometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace packfoam;
using namespace packfoam::pores;

TEST(PoreGeometry, ThreeTouchingSpheresGiveTheThroatRadius)
{
    const double a = 0.7;
    const std::array<Sphere, 3> s{{{{0, 0, 0}, a}, {{2 * a, 0, 0}, a}, {{a, std::sqrt(3.0) * a, 0}, a}}};
    const auto t = tangentCircle(s);
    ASSERT_TRUE(t.has_value());
    EXPECT_NEAR(t->radius, (2 / std::sqrt(3.0) - 1) * a, 1e-12);
    EXPECT_NEAR(t->centre.x, a, 1e-12);
    EXPECT_NEAR(t->centre.y, a / std::sqrt(3.0), 1e-12);
    EXPECT_NEAR(t->centre.z, 0, 1e-12);
}

TEST(PoreGeometry, RegularTetrahedronGivesThePoreRadius)
{
    const double a = 1.3;
    const double e = 2 * a; // touching: edge = diameter
    const std::array<Sphere, 4> s{{{{0, 0, 0}, a},
                                   {{e, 0, 0}, a},
                                   {{e / 2, e * std::sqrt(3.0) / 2, 0}, a},
                                   {{e / 2, e * std::sqrt(3.0) / 6, e * std::sqrt(2.0 / 3.0)}, a}}};
    const auto t = tangentSphere(s);
    ASSERT_TRUE(t.has_value());
    EXPECT_NEAR(t->radius, (std::sqrt(1.5) - 1) * a, 1e-12);
}

TEST(PoreGeometry, UnequalSpheresAreAllTouchedByThePore)
{
    const std::array<Sphere, 4> s{{{{0, 0, 0}, 1.0}, {{2.6, 0.1, 0}, 1.5}, {{1.2, 2.4, 0.2}, 0.8}, {{1.1, 0.9, 2.2}, 0.6}}};
    const auto t = tangentSphere(s);
    ASSERT_TRUE(t.has_value());
    EXPECT_GT(t->radius, 0);
    for (const Sphere& q : s) EXPECT_NEAR(norm(t->centre - q.centre) - q.radius, t->radius, 1e-10);

    const std::array<Sphere, 3> f{s[0], s[1], s[2]};
    const auto c = tangentCircle(f);
    ASSERT_TRUE(c.has_value());
    for (const Sphere& q : f) EXPECT_NEAR(norm(c->centre - q.centre) - q.radius, c->radius, 1e-10);
    // The circle lies in the plane of the three centres.
    const Vec3 n = cross(f[1].centre - f[0].centre, f[2].centre - f[0].centre);
    EXPECT_NEAR(dot(c->centre - f[0].centre, n), 0, 1e-10);
    // A throat is narrower than the pores on either side.
    EXPECT_LT(c->radius, t->radius);
}

TEST(PoreGeometry, DegenerateCentresHaveNoTangent)
{
    const std::array<Sphere, 3> line{{{{0, 0, 0}, 0.4}, {{1, 0, 0}, 0.4}, {{2, 0, 0}, 0.4}}};
    EXPECT_FALSE(tangentCircle(line).has_value());
    const std::array<Sphere, 4> plane{{{{0, 0, 0}, 0.3}, {{1, 0, 0}, 0.3}, {{0, 1, 0}, 0.3}, {{1, 1, 0}, 0.3}}};
    EXPECT_FALSE(tangentSphere(plane).has_value());
}

TEST(PoreGeometry, FacetOpeningOfTouchingEqualSpheres)
{
    const double a = 0.5;
    const std::array<Sphere, 3> s{{{{0, 0, 0}, a}, {{2 * a, 0, 0}, a}, {{a, std::sqrt(3.0) * a, 0}, a}}};
    const FacetOpening o = facetOpening(s);
    // Triangle of edge 2a less three 60-degree sectors (half a disc).
    EXPECT_NEAR(o.fluidArea, std::sqrt(3.0) * a * a - std::numbers::pi * a * a / 2, 1e-12);
    EXPECT_NEAR(o.wettedPerimeter, std::numbers::pi * a, 1e-12);
    EXPECT_NEAR(o.hydraulicRadius(), o.fluidArea / o.wettedPerimeter, 1e-15);
}
