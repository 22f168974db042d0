// The paper's Table 3 experiment (Materials 2022, 15, 4733, Section 4.2.1): 3485 radii
// uniform on (0.05, 0.15), Pearson chi-square over 10 equal bins, 9 degrees of freedom.
// The paper reports chi-square 11.72, p = 0.230; our draws differ, the verdict must not.
#include "packfoam/generator/SizeDistribution.hpp"
#include "packfoam/generator/Statistics.hpp"

#include <boost/math/distributions/binomial.hpp>
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

using namespace packfoam;

namespace {

TestResult table3(const SizeDistribution& law, std::uint64_t seed)
{
    Rng rng(seed);
    std::vector<double> r(3485);
    for (auto& v : r) v = law.sample(rng);
    return chiSquareAgainstCdf(r, [&](double x) { return law.cdf(x); }, 0.05, 0.15, 10);
}

SizeDistribution paperLaw()
{
    const auto dict = Dictionary::parse("radius { distribution uniform; min 0.05; max 0.15; }", "packDict");
    return SizeDistribution::fromDict(dict.subDict("radius"), 1);
}

} // namespace

TEST(PaperTable3, UniformRadiiPassTheChiSquareTest)
{
    const auto law = paperLaw();
    const auto r = table3(law, 1);
    std::printf("Table 3, seed 1: chi-square %.3f, dof %d, p %.3f (paper: 11.72, 9, 0.230)\n",
                r.statistic, r.dof, r.pValue);
    EXPECT_EQ(r.dof, 9);
    // Seed 1 of our generator gives p just below 0.05 (chi-square 17.0), the 1-in-20 event
    // a 5% test is built to allow; one seed is asserted at the 1% level and the 5% verdict
    // is judged over many seeds below.
    EXPECT_GT(r.pValue, 0.01);
}

TEST(PaperTable3, RejectionRateOverSeedsIsFivePercent)
{
    const auto law = paperLaw();
    const int seeds = 50;
    int rejected = 0;
    for (int s = 1; s <= seeds; ++s)
        if (table3(law, static_cast<std::uint64_t>(s)).pValue < 0.05) ++rejected;
    // Binomial(50, 0.05): outside the central 1 - 1e-4 range would mean a biased sampler.
    const boost::math::binomial_distribution<double> b(seeds, 0.05);
    const double hi = boost::math::quantile(boost::math::complement(b, 0.5e-4));
    std::printf("Table 3, seeds 1..%d: %d rejected at 5%% (at most %.0f allowed)\n", seeds, rejected, hi);
    EXPECT_LE(rejected, hi);
}
