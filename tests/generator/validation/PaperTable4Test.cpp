// The paper's Table 4 experiment (Section 4.2.2): sphere centres filtered to a normal
// density along x (mean 3 mm, sd 0.5 mm) in a 4.5 mm cube, about 301 spheres; the sample
// must pass Kolmogorov–Smirnov and Shapiro–Wilk as the paper's did (its D = 0.029,
// p = 0.742; W = 0.996, p = 0.610), and its mean and sd must match the target.
#include "packfoam/generator/PackSettings.hpp"
#include "packfoam/generator/PackSpheres.hpp"
#include "packfoam/generator/Statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

using namespace packfoam;

namespace {
// Radii of the paper's Table 1 (0.05-0.15 mm); the volume fraction is chosen so that about
// 301 spheres remain, as in Table 4.
std::string dict(int seed)
{
    return "scale 1e-3; domain (4.5 4.5 4.5); seed " + std::to_string(seed) + "; volumeFraction 0.01735;\n"
           "radius { distribution uniform; min 0.05; max 0.15; }\n"
           "position { x { distribution normal; mean 3; stdDev 0.5; } }\n";
}

std::vector<double> centresX(int seed)
{
    const Dictionary d = Dictionary::parse(dict(seed), "packDict");
    const PackSettings s = readPackSettings(d);
    const auto g = generatePacking(s, d);
    std::vector<double> x;
    for (const auto& sp : g.packing.spheres) x.push_back(sp.centre.x * 1e3);
    return x;
}
} // namespace

TEST(PaperTable4, NormalPositionsAlongXPassKolmogorovSmirnovAndShapiroWilk)
{
    const auto x = centresX(1);
    ASSERT_NEAR(static_cast<double>(x.size()), 301.0, 30.0);
    const Moments m = moments(x);
    const double n = static_cast<double>(x.size());
    EXPECT_NEAR(m.mean, 3.0, 4 * 0.5 / std::sqrt(n));
    EXPECT_NEAR(m.stdDev, 0.5, 4 * 0.5 / std::sqrt(2 * n));
    const auto ks = kolmogorovSmirnov(x, [](double v) { return 0.5 * std::erfc(-(v - 3.0) / (0.5 * std::sqrt(2.0))); });
    const auto sw = shapiroWilk(x);
    std::printf("Table 4 (seed 1): n = %zu, mean %.3f, sd %.3f, skewness %.3f, kurtosis %.3f, "
                "KS D = %.3f p = %.3f, SW W = %.3f p = %.3f\n",
                x.size(), m.mean, m.stdDev, m.skewness, m.excessKurtosis, ks.statistic, ks.pValue, sw.statistic, sw.pValue);
    EXPECT_GT(ks.pValue, 0.01);
    EXPECT_GT(sw.pValue, 0.01);
}

TEST(PaperTable4, RejectionRatesOverSeedsMatchTheLevel)
{
    // Under the null hypothesis each test rejects at 5 % in about 5 % of the seeds.
    int ksRejected = 0, swRejected = 0;
    const int seeds = 40;
    for (int seed = 1; seed <= seeds; ++seed) {
        const auto x = centresX(seed);
        const auto ks = kolmogorovSmirnov(x, [](double v) { return 0.5 * std::erfc(-(v - 3.0) / (0.5 * std::sqrt(2.0))); });
        ksRejected += ks.pValue < 0.05;
        swRejected += shapiroWilk(x).pValue < 0.05;
    }
    // Binomial(40, 0.05): P(X >= 8) < 0.2 %.
    EXPECT_LT(ksRejected, 8);
    EXPECT_LT(swRejected, 8);
}
