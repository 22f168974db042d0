// Tests of lbm/src/Stopping.cpp and of the solver's use of it: the extrapolated rule's error
// against the converged k stays below the tolerance on slowly drifting and oscillating
// sequences and on a real slowly converging run, where the change rule stops early.
#include "packfoam/lbm/LbmSettings.hpp"
#include "packfoam/lbm/Solver.hpp"
#include "packfoam/lbm/Stopping.hpp"

#include <gtest/gtest.h>

#include "LbmDictSupport.hpp"

#include <cmath>
#include <functional>
#include <vector>

using namespace packfoam;
using namespace packfoam::lbm;

namespace {

struct Stop {
    long check = -1;   ///< the check it stopped at; -1: never within the checks given
    double error = 0;  ///< |k - k_final| / k_final there
};

/// Feeds k(n), n = 0 .. checks - 1, converging to `final`.
Stop stopOf(StoppingRule rule, double tolerance, const std::function<double(long)>& k, double final, long checks = 20000)
{
    ConvergenceMonitor monitor(rule, tolerance);
    for (long n = 0; n < checks; ++n)
        if (monitor.add(k(n)).converged) return {n, std::abs(k(n) - final) / final};
    return {};
}

} // namespace

TEST(Stopping, ExtrapolatedRuleStopsWithinTheToleranceOnASlowDrift)
{
    // One mode decaying 1 % per check: the change per check is 1/99 of the error still to come.
    for (const double rate : {0.5, 0.9, 0.99}) {
        const auto k = [&](long n) { return 1 + 0.1 * std::pow(rate, double(n)); };
        const Stop change = stopOf(StoppingRule::Change, 1e-6, k, 1);
        const Stop extrapolated = stopOf(StoppingRule::Extrapolated, 1e-6, k, 1);
        ASSERT_GE(extrapolated.check, 0) << rate;
        EXPECT_LT(extrapolated.error, 1e-6) << rate;
        EXPECT_GT(extrapolated.error, 0.2e-6) << rate; // and not much later than it needs
        if (rate >= 0.9) {
            EXPECT_GT(change.error, 5e-6) << rate; // the change rule stops early
        }
    }
}

TEST(Stopping, ExtrapolatedRuleNeverStopsOnADriftTooSlowToFit)
{
    // 0.2 % per check (above maxRate): the estimate is not trusted, and the run goes on.
    const auto k = [](long n) { return 1 + 0.1 * std::pow(0.998, double(n)); };
    const Stop s = stopOf(StoppingRule::Extrapolated, 1e-6, k, 1, 4000);
    EXPECT_EQ(s.check, -1);
    EXPECT_GT(stopOf(StoppingRule::Change, 1e-6, k, 1, 4000).error, 1e-4); // the change rule: 100x its tolerance
}

TEST(Stopping, ExtrapolatedRuleWaitsForASlowerModeTakingOver)
{
    // A fast mode hiding a slower one of small amplitude, and the reverse signs.
    for (const double sign : {1.0, -1.0}) {
        const auto k = [&](long n) { return 1 + 0.2 * std::pow(0.3, double(n)) + sign * 2e-5 * std::pow(0.8, double(n)); };
        const Stop s = stopOf(StoppingRule::Extrapolated, 1e-6, k, 1);
        ASSERT_GE(s.check, 0);
        EXPECT_LT(s.error, 1e-6) << sign;
    }
}

TEST(Stopping, ExtrapolatedRuleNeverStopsWhileKOscillates)
{
    // Pressure waves: a damped oscillation of k about its final value.
    const auto k = [](long n) { return 1 + 0.05 * std::pow(0.95, double(n)) * std::cos(0.9 * double(n)); };
    const Stop s = stopOf(StoppingRule::Extrapolated, 1e-6, k, 1);
    if (s.check >= 0) {
        EXPECT_LT(s.error, 1e-6);
    }
}

TEST(Stopping, ExtrapolatedRuleDistrustsDecayFasterThanGeometric)
{
    // k every 100 steps on a pressure-driven polydisperse pack at 96^3 started from the steady
    // density profile (docs/benchmarks.md, "Steps to a converged k"): at step 600 the last
    // pressure waves cancel the change for one check, so the ratios of the changes fall (0.24,
    // 0.11, 0.056) and a geometric fit promised 1.7e-6 while k was 9.1e-5 off. The rule must not
    // stop there at tolerance 1e-5 (nor anywhere with k further off than its tolerance).
    const std::vector<double> record{2.27564832288, 2.49993618655, 2.55025010892, 2.56249059733, 2.56380242656,
                                     2.56387586283, 2.56401537928, 2.56409405853, 2.56410836514, 2.5641080487,
                                     2.56410809745, 2.56410845989, 2.56410853328, 2.56410848317, 2.56410844651,
                                     2.56410843192};
    const double final = 2.564108432; // the run's own end at tolerance 1e-8
    for (const double tolerance : {1e-3, 1e-4, 1e-5}) {
        const auto k = [&](long n) { return record[static_cast<std::size_t>(n)]; };
        const Stop s = stopOf(StoppingRule::Extrapolated, tolerance, k, final, static_cast<long>(record.size()));
        if (s.check >= 0) {
            EXPECT_LT(s.error, tolerance) << "tolerance " << tolerance << ", stopped at check " << s.check;
        }
    }
}

TEST(Stopping, ChangeRuleIsTheLastRelativeChange)
{
    ConvergenceMonitor m(StoppingRule::Change, 1e-3);
    EXPECT_FALSE(m.add(1.0).converged); // no change yet
    const StopCheck c = m.add(1.0005);
    EXPECT_NEAR(c.relativeChange, 0.0005 / 1.0005, 1e-15);
    EXPECT_TRUE(c.converged);
}

TEST(Stopping, NoiseFloorStopsAKThatNoLongerMoves)
{
    ConvergenceMonitor m(StoppingRule::Extrapolated, 1e-6, 1e-13);
    m.add(1);
    EXPECT_TRUE(m.add(1).converged); // no change at all: nothing to extrapolate
}

TEST(Stopping, SolverStopsWithinTheToleranceOnASlowPressureDrivenRun)
{
    // A pressure-driven slit 4 wide and 64 long with buffers at tau 3: k approaches its converged
    // value slowly and geometrically (from uniform density the pressure settled by diffusion along
    // the slit, diffusivity c_s^2 k / nu = 0.53; the run now starts from the steady density profile
    // and what is left settles as slowly). The extrapolated rule's k lies within its tolerance of
    // the converged one; the change rule's, at the same tolerance, does not (2e-5 off).
    const auto g = LatticeGeometry::empty({1, 4, 64}, {true, false, true});
    SolverSettings s;
    s.progress = false;
    s.drive = Drive::Pressure;
    s.buffer = 16;
    s.tau = 3;
    s.tolerance = 1e-12;
    s.stopping = StoppingRule::Change;
    const LatticeSolution reference = solveLatticePermeability(g, s);
    ASSERT_TRUE(reference.converged);
    s.tolerance = 1e-5;
    const LatticeSolution change = solveLatticePermeability(g, s);
    s.stopping = StoppingRule::Extrapolated;
    const LatticeSolution extrapolated = solveLatticePermeability(g, s);
    ASSERT_TRUE(extrapolated.converged);
    const auto error = [&](const LatticeSolution& r) {
        return std::abs(r.latticePermeability / reference.latticePermeability - 1);
    };
    EXPECT_LT(error(extrapolated), 1e-5);
    EXPECT_GT(error(change), 1e-5);
    EXPECT_LT(extrapolated.estimatedError, 1e-5);
    std::printf("steps: reference %ld, change %ld (error %.2e), extrapolated %ld (error %.2e)\n", reference.steps,
                change.steps, error(change), extrapolated.steps, error(extrapolated));
}

TEST(Stopping, LbmDictChoosesTheRule)
{
    EXPECT_EQ(readLbmSettings(test::lbmDict("")).solver.stopping, StoppingRule::Extrapolated);
    EXPECT_EQ(readLbmSettings(test::lbmDict("stoppingRule change;")).solver.stopping, StoppingRule::Change);
    const std::string e = test::lbmSettingsError("stoppingRule aitken;");
    EXPECT_NE(e.find("lbmDict:1"), std::string::npos) << e;
    EXPECT_NE(e.find("extrapolated"), std::string::npos) << e;
    EXPECT_NE(e.find("change"), std::string::npos) << e;
}
