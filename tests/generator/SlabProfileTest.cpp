// Tests of generator/src/SlabProfile.cpp: spherical-segment volumes against hand-computed
// caps, slab profiles that average to the volume fraction, and periodic wrap-around.
#include "packfoam/core/Error.hpp"
#include "packfoam/generator/SlabProfile.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>

using namespace packfoam;

namespace {
constexpr double pi = std::numbers::pi;

/// Cap of height h of a sphere of radius r: pi h^2 (3 r - h) / 3 (Archimedes).
double capVolume(double r, double h) { return pi * h * h * (3 * r - h) / 3; }

double mean(const std::vector<double>& v)
{
    return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}
} // namespace

TEST(SlabProfile, SliceVolumesMatchHandComputedCaps)
{
    const double r = 1.5;
    EXPECT_NEAR(sphereSliceVolume(r, -2 * r, 2 * r), 4 * pi * r * r * r / 3, 1e-12);
    EXPECT_NEAR(sphereSliceVolume(r, 0, r), 2 * pi * r * r * r / 3, 1e-12);      // hemisphere
    EXPECT_NEAR(sphereSliceVolume(r, 0, 10), 2 * pi * r * r * r / 3, 1e-12);
    EXPECT_NEAR(sphereSliceVolume(r, r - 0.4, r), capVolume(r, 0.4), 1e-12);     // top cap
    EXPECT_NEAR(sphereSliceVolume(r, -r, -r + 0.3), capVolume(r, 0.3), 1e-12);   // bottom cap
    EXPECT_NEAR(sphereSliceVolume(r, -0.2, 0.5),
                4 * pi * r * r * r / 3 - capVolume(r, r - 0.5) - capVolume(r, r - 0.2), 1e-12);
    EXPECT_EQ(sphereSliceVolume(r, 2, 3), 0.0);
    EXPECT_EQ(sphereSliceVolume(r, 0.3, 0.3), 0.0);
}

TEST(SlabProfile, ThinSlicesAreDiscsAccurately)
{
    const double r = 2e-4, h = 1e-12 * r;
    // Equator: pi r^2 h (relative correction h^2 / (12 r^2), far below round-off).
    EXPECT_NEAR(sphereSliceVolume(r, -h / 2, h / 2) / (pi * r * r * h), 1, 1e-9);
    // Off-centre: pi H (r^2 - x^2 - x H - H^2 / 3) with H = b - a (exact for these doubles).
    // The expanded form pi (r^2 x - x^3 / 3) between a and b is off by about 2e-8 here.
    const double R = 1, a = 0.6, b = a + std::ldexp(1.0, -30), thick = b - a;
    EXPECT_NEAR(sphereSliceVolume(R, a, b) /
                    (pi * thick * (R * R - a * a - a * thick - thick * thick / 3)),
                1, 1e-12);
}

TEST(SlabProfile, RejectsBadArguments)
{
    EXPECT_THROW(sphereSliceVolume(-1, 0, 1), InputError);
    EXPECT_THROW(sphereSliceVolume(1, 0.5, 0.2), InputError);
    EXPECT_THROW(sphereSliceVolume(1, std::nan(""), 0.2), InputError);
    Packing p;
    p.box.length = {1, 1, 1};
    EXPECT_THROW(slabSolidFraction(p, 3, 10), InputError);
    EXPECT_THROW(slabSolidFraction(p, -1, 10), InputError);
    EXPECT_THROW(slabSolidFraction(p, 0, 0), InputError);
}

TEST(SlabProfile, MeanOverSlabsIsTheVolumeFraction)
{
    // Random (overlapping does not matter here) spheres inside a walled box.
    Packing p;
    p.box.length = {1e-3, 2e-3, 1.5e-3};
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < 200; ++i) {
        const double r = 5e-5 + 1e-4 * u(rng);
        p.spheres.push_back({{r + (p.box.length.x - 2 * r) * u(rng), r + (p.box.length.y - 2 * r) * u(rng),
                              r + (p.box.length.z - 2 * r) * u(rng)}, r});
    }
    for (int axis = 0; axis < 3; ++axis)
        for (int slabs : {1, 7, 64}) {
            const auto f = slabSolidFraction(p, axis, slabs);
            ASSERT_EQ(f.size(), static_cast<std::size_t>(slabs));
            EXPECT_NEAR(mean(f), p.volumeFraction(), 1e-12) << "axis " << axis << ", " << slabs << " slabs";
            for (double v : f) EXPECT_GE(v, 0);
        }
    // The same holds with every axis periodic and spheres crossing the faces.
    p.box.periodic = {true, true, true};
    for (auto& s : p.spheres) s.centre = s.centre + Vec3{0.5e-3, 0.9e-3, 0.2e-3};
    for (int axis = 0; axis < 3; ++axis)
        EXPECT_NEAR(mean(slabSolidFraction(p, axis, 13)), p.volumeFraction(), 1e-12);
}

TEST(SlabProfile, OneSphereGivesItsCapsAndCentralSlices)
{
    Packing p;
    p.box.length = {1, 1, 1};
    p.spheres = {{{0.5, 0.5, 0.5}, 0.3}};
    const auto f = slabSolidFraction(p, 2, 4); // slabs of width 0.25, volume 0.25
    EXPECT_NEAR(f[0], capVolume(0.3, 0.05) / 0.25, 1e-12);
    EXPECT_NEAR(f[3], f[0], 1e-12);
    EXPECT_NEAR(f[1], (sphereVolume(0.3) / 2 - capVolume(0.3, 0.05)) / 0.25, 1e-12);
}

TEST(SlabProfile, PeriodicAxisWrapsTheCutPart)
{
    // A sphere cut by z = 0 in a box periodic on z: its bottom cap reappears at the top.
    Packing p;
    p.box.length = {1, 1, 2};
    p.box.periodic = {false, false, true};
    p.spheres = {{{0.5, 0.5, 0.1}, 0.3}};
    const int slabs = 8; // width 0.25
    const auto f = slabSolidFraction(p, 2, slabs);
    EXPECT_NEAR(mean(f), p.volumeFraction(), 1e-12);
    const double slabVolume = 0.25;
    EXPECT_NEAR(f[slabs - 1] * slabVolume, capVolume(0.3, 0.2), 1e-12) << "wrapped cap at the top";
    for (int s = 2; s < slabs - 1; ++s) EXPECT_EQ(f[s], 0.0);

    // Shifting the sphere by a whole number of slabs rotates the profile.
    Packing q = p;
    q.spheres[0].centre.z += 3 * 0.25;
    const auto g = slabSolidFraction(q, 2, slabs);
    for (int s = 0; s < slabs; ++s) EXPECT_NEAR(g[(s + 3) % slabs], f[s], 1e-12);

    // Walled on z the cut part is lost.
    p.box.periodic[2] = false;
    const auto w = slabSolidFraction(p, 2, slabs);
    EXPECT_NEAR(mean(w) * p.box.volume(), sphereVolume(0.3) - capVolume(0.3, 0.2), 1e-12);
}
