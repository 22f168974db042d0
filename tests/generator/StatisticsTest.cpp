// Tests of the goodness-of-fit statistics: hand-computable moments, chi-square and KS values,
// p-values uniform under H0 (rejection rates at 5% within binomial bounds), Shapiro-Wilk's
// power against non-normal samples and its worked example (Shapiro & Wilk 1965).
#include "packfoam/generator/Statistics.hpp"

#include "packfoam/core/Error.hpp"
#include "packfoam/generator/Random.hpp"

#include <boost/math/distributions/binomial.hpp>
#include <boost/math/distributions/normal.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace packfoam;

namespace {

double uniformCdf(double x) { return std::clamp(x, 0.0, 1.0); }

/// Standard normal variates from portable uniforms (inversion).
std::vector<double> normalSample(Rng& rng, std::size_t n)
{
    const boost::math::normal_distribution<double> z;
    std::vector<double> v(n);
    for (auto& x : v) x = boost::math::quantile(z, std::max(uniform01(rng), 1e-300));
    return v;
}

std::vector<double> uniformSample(Rng& rng, std::size_t n)
{
    std::vector<double> v(n);
    for (auto& x : v) x = uniform01(rng);
    return v;
}

/// Expects `rejected` of `trials` at level 0.05 to be a plausible Binomial(trials, 0.05)
/// draw: outside the central 1 - 1e-4 range the test fails.
void expectBinomialRate(int rejected, int trials, const char* what)
{
    const boost::math::binomial_distribution<double> b(trials, 0.05);
    const double lo = boost::math::quantile(b, 0.5e-4), hi = boost::math::quantile(boost::math::complement(b, 0.5e-4));
    EXPECT_GE(rejected, std::floor(lo)) << what;
    EXPECT_LE(rejected, std::ceil(hi)) << what;
}

} // namespace

TEST(Moments, HandComputedValues)
{
    // 1,1,1,5: mean 2, central moments m2 = 3, m3 = 6, m4 = 21, so g1 = 2/sqrt(3),
    // G1 = sqrt(12)/2 g1 = 2 and g2 = -2/3, G2 = 3/2 (5 g2 + 6) = 4.
    const auto m = moments({1, 1, 1, 5});
    EXPECT_EQ(m.n, 4u);
    EXPECT_DOUBLE_EQ(m.mean, 2.0);
    EXPECT_DOUBLE_EQ(m.stdDev, 2.0); // sqrt(12 / 3)
    EXPECT_NEAR(m.skewness, 2.0, 1e-12);
    EXPECT_NEAR(m.excessKurtosis, 4.0, 1e-12);
    EXPECT_NEAR(m.skewnessStdError, std::sqrt(72.0 / 70.0), 1e-12);
    // 1..5: symmetric (G1 = 0), m2 = 2, m4 = 6.8, g2 = -1.3, G2 = 2/3 (6 g2 + 6) = -1.2.
    const auto s = moments({1, 2, 3, 4, 5});
    EXPECT_NEAR(s.skewness, 0.0, 1e-14);
    EXPECT_NEAR(s.excessKurtosis, -1.2, 1e-12);
    EXPECT_NEAR(s.stdDev, std::sqrt(2.5), 1e-14);
    EXPECT_TRUE(std::isnan(moments({1, 2}).skewness));
    EXPECT_THROW(moments({1}), InputError);
}

TEST(Moments, NormalSampleHasSmallSkewAndKurtosis)
{
    Rng rng(2);
    const auto m = moments(normalSample(rng, 20000));
    EXPECT_NEAR(m.mean, 0, 5 / std::sqrt(20000.0));
    EXPECT_NEAR(m.stdDev, 1, 0.03);
    EXPECT_LT(std::abs(m.skewness), 5 * m.skewnessStdError);
    EXPECT_LT(std::abs(m.excessKurtosis), 5 * m.kurtosisStdError);
}

TEST(ChiSquare, HandComputedValue)
{
    // (10-20)^2/20 + 0 + (30-20)^2/20 = 10; with 2 dof the upper tail is exp(-x/2).
    const auto r = chiSquare({10, 20, 30}, {20, 20, 20});
    EXPECT_DOUBLE_EQ(r.statistic, 10.0);
    EXPECT_EQ(r.dof, 2);
    EXPECT_NEAR(r.pValue, std::exp(-5.0), 1e-12);
    EXPECT_EQ(chiSquare({5, 5}, {5, 5}).pValue, 1.0);
    EXPECT_THROW(chiSquare({1, 2}, {1, 0}), InputError);
    EXPECT_THROW(chiSquare({1, 2}, {1, 2}, 2), InputError);
    EXPECT_THROW(chiSquare({1, 2}, {1, 2, 3}), InputError);
}

TEST(ChiSquare, AgainstCdfBinsEqualWidths)
{
    // Counts 1, 2, 3, 4 in four quarters of [0, 1] (values outside are not counted):
    // expected 2.5 each, chi-square (2.25 + 0.25 + 0.25 + 2.25) / 2.5 = 2, dof 3.
    const std::vector<double> x{0.1, 0.3, 0.4, 0.6, 0.6, 0.7, 0.8, 0.9, 0.95, 1.0, -0.5, 1.5};
    const auto r = chiSquareAgainstCdf(x, uniformCdf, 0, 1, 4);
    EXPECT_NEAR(r.statistic, 2.0, 1e-12);
    EXPECT_EQ(r.dof, 3);
    EXPECT_THROW(chiSquareAgainstCdf(x, uniformCdf, 1, 0, 4), InputError);
    EXPECT_THROW(chiSquareAgainstCdf(x, uniformCdf, 0, 1, 1), InputError);
}

TEST(KolmogorovSmirnov, HandComputedSmallSamples)
{
    // One point u: D = max(u, 1 - u) and P(D >= d) = 2 (1 - d) for d >= 1/2.
    auto r = kolmogorovSmirnov({0.9}, uniformCdf);
    EXPECT_NEAR(r.statistic, 0.9, 1e-15);
    EXPECT_NEAR(r.pValue, 0.2, 1e-12);
    r = kolmogorovSmirnov({0.3}, uniformCdf);
    EXPECT_NEAR(r.statistic, 0.7, 1e-15);
    EXPECT_NEAR(r.pValue, 0.6, 1e-12);
    // Two points at the quartiles: D = 1/4.
    EXPECT_NEAR(kolmogorovSmirnov({0.75, 0.25}, uniformCdf).statistic, 0.25, 1e-15);
    EXPECT_THROW(kolmogorovSmirnov({}, uniformCdf), InputError);
}

TEST(KolmogorovSmirnov, PValueMatchesTheKolmogorovLimit)
{
    // The 5% and 1% points of Kolmogorov's limiting law are 1.3581 and 1.6276.
    const double n = 1e6;
    EXPECT_NEAR(kolmogorovSmirnovPValue(1000000, 1.3581 / std::sqrt(n)), 0.05, 1e-3);
    EXPECT_NEAR(kolmogorovSmirnovPValue(1000000, 1.6276 / std::sqrt(n)), 0.01, 3e-4);
    // Exact and limiting branches agree where they meet (n d = 50).
    const double d = 50.0 / 2000;
    EXPECT_NEAR(kolmogorovSmirnovPValue(2000, d * (1 - 1e-9)), kolmogorovSmirnovPValue(2000, d), 2e-3);
    // Monotone in d.
    double last = 1;
    for (double c = 0.3; c < 2.5; c += 0.1) {
        const double p = kolmogorovSmirnovPValue(200, c / std::sqrt(200.0));
        EXPECT_LE(p, last + 1e-12);
        last = p;
    }
}

TEST(KolmogorovSmirnov, WeightedWithEqualWeightsIsTheOrdinaryTest)
{
    Rng rng(4);
    const auto x = uniformSample(rng, 300);
    const auto a = kolmogorovSmirnov(x, uniformCdf);
    const auto b = kolmogorovSmirnovWeighted(x, std::vector<double>(x.size(), 2.5), uniformCdf);
    EXPECT_NEAR(a.statistic, b.statistic, 1e-14);
    EXPECT_NEAR(a.pValue, b.pValue, 1e-12);
    EXPECT_THROW(kolmogorovSmirnovWeighted(x, {1.0}, uniformCdf), InputError);
}

TEST(PValues, RejectAboutFivePercentUnderH0)
{
    Rng rng(12345);
    const int trials = 400;
    int ksSmall = 0, ksLarge = 0, chi = 0, sw = 0;
    for (int t = 0; t < trials; ++t) {
        if (kolmogorovSmirnov(uniformSample(rng, 50), uniformCdf).pValue < 0.05) ++ksSmall;
        if (kolmogorovSmirnov(uniformSample(rng, 3000), uniformCdf).pValue < 0.05) ++ksLarge;
        if (chiSquareAgainstCdf(uniformSample(rng, 200), uniformCdf, 0, 1, 10).pValue < 0.05) ++chi;
        if (shapiroWilk(normalSample(rng, 30)).pValue < 0.05) ++sw;
    }
    expectBinomialRate(ksSmall, trials, "KS exact, n = 50");
    expectBinomialRate(ksLarge, trials, "KS Stephens, n = 3000");
    expectBinomialRate(chi, trials, "chi-square, 10 bins");
    expectBinomialRate(sw, trials, "Shapiro-Wilk, n = 30");
}

TEST(ShapiroWilk, AcceptsNormalAndRejectsOtherLaws)
{
    Rng rng(8);
    const auto normal = shapiroWilk(normalSample(rng, 300));
    EXPECT_GT(normal.statistic, 0.98);
    EXPECT_LE(normal.statistic, 1.0);
    EXPECT_GT(normal.pValue, 1e-3);
    const auto uni = shapiroWilk(uniformSample(rng, 300));
    EXPECT_LT(uni.pValue, 1e-3);
    std::vector<double> expo = uniformSample(rng, 300);
    for (auto& x : expo) x = -std::log1p(-x);
    EXPECT_LT(shapiroWilk(expo).pValue, 1e-6);
}

TEST(ShapiroWilk, InvariantUnderAffineMaps)
{
    Rng rng(9);
    auto x = normalSample(rng, 40);
    const auto a = shapiroWilk(x);
    for (auto& v : x) v = 3 - 2 * v;
    const auto b = shapiroWilk(x);
    EXPECT_NEAR(a.statistic, b.statistic, 1e-12);
    EXPECT_NEAR(a.pValue, b.pValue, 1e-10);
}

TEST(ShapiroWilk, ExactCasesAndWorkedExample)
{
    // n = 3 equally spaced: W = 1 and p = 1 (Royston 1995's exact n = 3 law).
    const auto three = shapiroWilk({1, 2, 3});
    EXPECT_NEAR(three.statistic, 1.0, 1e-12);
    EXPECT_NEAR(three.pValue, 1.0, 1e-9);
    // Shapiro & Wilk (1965), Biometrika 52, worked example: weights of 11 men [lb];
    // W = 0.79, significant at the 1% level.
    const auto men = shapiroWilk({148, 154, 158, 160, 161, 162, 166, 170, 182, 195, 236});
    EXPECT_NEAR(men.statistic, 0.79, 0.005);
    EXPECT_LT(men.pValue, 0.01);
    EXPECT_THROW(shapiroWilk({1, 2}), InputError);
    EXPECT_THROW(shapiroWilk({2, 2, 2, 2}), InputError);
}
