// Tests of the force-biased densification: targets of 0.64 (equal spheres, periodic) and
// 0.60 (uniform radii, walled) are reached without any overlap, within one sphere volume,
// with the radii exactly as drawn; jamming mode; a target beyond jamming is an error.
#include "packfoam/generator/Densify.hpp"

#include "packfoam/core/Error.hpp"
#include "packfoam/generator/OverlapCheck.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

namespace packfoam {
namespace {

const RadiusSampler equal = [](Rng&) { return 0.1e-3; };
const RadiusSampler uniformLaw = [](Rng& g) { return uniform(g, 0.05e-3, 0.15e-3); };

void expectValid(const Box& box, const DensifyResult& r)
{
    const Packing packing{box, r.spheres, {}};
    const PackingCheck check = checkPackingBruteForce(packing);
    EXPECT_EQ(check.overlaps, 0u);
    EXPECT_EQ(check.outside, 0u);
    EXPECT_NEAR(r.volumeFraction, packing.volumeFraction(), 1e-12);
}

TEST(Densify, EqualSpheresReach064InAPeriodicBox)
{
    const Box box{{2.5e-3, 2.5e-3, 2.5e-3}, {true, true, true}};
    Rng rng(1);
    const DensifyResult r = densifyToFraction(box, equal, 0.64, DensifyCoeffs{}, rng);
    expectValid(box, r);
    EXPECT_LE(std::abs(r.volumeFraction * box.volume() - 0.64 * box.volume()), sphereVolume(0.1e-3));
    EXPECT_GT(r.spheres.size(), 2000u);
    EXPECT_FALSE(r.jammed);
    for (const Sphere& s : r.spheres)
        EXPECT_EQ(s.radius, 0.1e-3); // never rescaled
}

TEST(Densify, UniformRadiiReach060InAWalledBoxWithTheRadiiAsDrawn)
{
    const Box box{{3e-3, 3e-3, 3e-3}, {false, false, false}};
    std::vector<double> drawn;
    const RadiusSampler recording = [&](Rng& g) {
        drawn.push_back(uniformLaw(g));
        return drawn.back();
    };
    Rng rng(2);
    const DensifyResult r = densifyToFraction(box, recording, 0.60, DensifyCoeffs{}, rng);
    expectValid(box, r);
    EXPECT_LE(std::abs(r.volumeFraction - 0.60) * box.volume(), sphereVolume(0.15e-3));
    // The kept radii are the first draws, unchanged (the last draw may be left out).
    std::vector<double> kept;
    for (const Sphere& s : r.spheres)
        kept.push_back(s.radius);
    ASSERT_GE(drawn.size(), kept.size());
    drawn.resize(kept.size());
    std::sort(kept.begin(), kept.end());
    std::sort(drawn.begin(), drawn.end());
    EXPECT_EQ(kept, drawn);
}

TEST(Densify, TargetAboveJammingIsANumericalErrorStatingTheFraction)
{
    const Box box{{1.2e-3, 1.2e-3, 1.2e-3}, {true, true, true}};
    DensifyCoeffs c;
    c.jammingWindow = 500;
    Rng rng(3);
    try {
        densifyToFraction(box, equal, 0.70, c, rng);
        FAIL() << "expected NumericalError";
    } catch (const NumericalError& e) {
        const std::string what = e.what();
        const std::string key = "jammed at a volume fraction of ";
        const std::size_t at = what.find(key);
        ASSERT_NE(at, std::string::npos) << what;
        const double reached = std::stod(what.substr(at + key.size()));
        EXPECT_GT(reached, 0.60) << what;
        EXPECT_LT(reached, 0.70) << what;
    }
}

TEST(Densify, RejectsBadInput)
{
    const Box box{{1e-3, 1e-3, 1e-3}, {true, true, true}};
    Rng rng(4);
    EXPECT_THROW(densifyToFraction(box, equal, 0.95, DensifyCoeffs{}, rng), InputError);
    EXPECT_THROW(densifyToFraction(box, equal, 0, DensifyCoeffs{}, rng), InputError);
    EXPECT_THROW(densifyToFraction(box, [](Rng&) { return -1.0; }, 0.3, DensifyCoeffs{}, rng), InputError);
}

DensifyCoeffs quickJamming()
{
    DensifyCoeffs c;
    c.jammingWindow = 500; // a shorter wait before a try is called jammed
    return c;
}

TEST(Densify, JammingModeUniformRadiiWalledBox)
{
    const Box box{{3e-3, 3e-3, 3e-3}, {false, false, false}};
    Rng rng(5);
    const DensifyResult r = densifyToJamming(box, uniformLaw, quickJamming(), rng);
    expectValid(box, r);
    EXPECT_TRUE(r.jammed);
    EXPECT_GE(r.volumeFraction, 0.60);
    EXPECT_LT(r.volumeFraction, 0.70);
}

TEST(Densify, JammingModeEqualSpheresPeriodicBox)
{
    const Box box{{2.5e-3, 2.5e-3, 2.5e-3}, {true, true, true}};
    Rng rng(6);
    const DensifyResult r = densifyToJamming(box, equal, quickJamming(), rng);
    expectValid(box, r);
    EXPECT_TRUE(r.jammed);
    EXPECT_GE(r.volumeFraction, 0.635); // about 0.64 for this protocol and size
    EXPECT_LT(r.volumeFraction, 0.70);
}

} // namespace
} // namespace packfoam
