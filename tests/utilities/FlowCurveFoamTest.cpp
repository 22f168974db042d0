// Tests utilities/src/FlowCurve.cpp with OpenFOAM: the flow curve of the simple cubic array
// (c = 0.216) from creeping flow to Re_p 50 with simpleFoam: every point converges at about the
// Reynolds number asked for, the apparent permeability falls as inertia grows, and the
// Forchheimer fit's k is the creeping run's within 1 %; the case keeps its creeping k. The LBM's
// flow curve on the same cell (lbm/src/LatticeFlowCurve.cpp) loses the same share of its k to
// inertia at Re_p 10.
#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Json.hpp"
#include "packfoam/utilities/FoamPermeability.hpp"
#include "packfoam/utilities/FoamRunner.hpp"
#include "packfoam/utilities/PoreMesh.hpp"
#include "packfoam/lbm/LbmSettings.hpp"
#include "packfoam/lbm/Permeability.hpp"

#include <gtest/gtest.h>

#include "FoamTestSupport.hpp"
#include "TestSupport.hpp"

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

using namespace packfoam;
using namespace packfoam::utilities;
namespace fs = std::filesystem;

/// A case folder per test, removed after it.
using FlowCurveFoam = test::CaseFolderTest;

namespace {

/// The simple cubic cell (c = 0.216, cyclic sides, body force, background 12) meshed serially and
/// run by foamPermeability -run on `ranks` ranks with `reynolds`; its permeability.json.
Json runSimpleCubicCurve(const fs::path& dir, const std::string& reynolds, int ranks)
{
    const auto s = readPoreMeshSettings(Dictionary::parse(
        "sides cyclic; drive bodyForce; background 12; surfaceLevel (1 1); reynolds " + reynolds + ";", "poreMeshDict"));
    writePoreMeshCase(dir, test::simpleCubicCell(0.216, true), s, defaultTemplateDir());
    runPoreMeshing(dir, 1);
    FoamPermeabilityOptions options;
    options.caseOptions.caseDir = dir;
    options.run = true;
    options.parallel = ranks;
    foamPermeability(options);
    return readJson(dir / "postProcessing" / "foamPermeability" / "permeability.json");
}

} // namespace

TEST_F(FlowCurveFoam, SimpleCubicArrayFromCreepingFlowToReynolds50)
{
    if (!openFoamAvailable())
        GTEST_SKIP() << "OpenFOAM's blockMesh/snappyHexMesh/checkMesh/simpleFoam are not on PATH; " << openFoamInstallHint;
    const fs::path& dir = dir_;
    const Json j = runSimpleCubicCurve(dir, "(1 10 50)", 1);
    const Json& curve = j.at("flowCurve");
    const auto re = curve.at("reynolds").get<std::vector<double>>();
    const auto target = curve.at("targetReynolds").get<std::vector<double>>();
    const auto apparent = curve.at("apparentPermeability").get<std::vector<double>>();
    const auto converged = curve.at("converged").get<std::vector<bool>>();
    ASSERT_EQ(re.size(), 4u); // the creeping run and three points
    EXPECT_LT(re[0], 0.1);
    for (std::size_t i = 1; i < re.size(); ++i) {
        EXPECT_TRUE(converged[i]) << i;
        EXPECT_NEAR(re[i] / target[i], 1.0, 0.2) << i; // the drive comes from a fit, not a controller
        EXPECT_LT(apparent[i], apparent[i - 1]) << i;   // inertia adds drag
    }
    // Between creeping flow and Re 1 the apparent k moves by well under 1 %; by Re 50 by several.
    EXPECT_LT(std::abs(apparent[1] / apparent[0] - 1), 0.01);
    EXPECT_GT(1 - apparent[3] / apparent[0], 0.03);
    const Json& f = curve.at("forchheimer");
    EXPECT_LT(std::abs(f.at("permeabilityDeviation").get<double>()), 0.01);
    EXPECT_GT(f.at("beta").get<double>(), 0);

    // The LBM on the same cell: the apparent k's fall from creeping flow to Re_p 10 agrees.
    const lbm::LbmSettings ls = lbm::readLbmSettings(Dictionary::parse(
        "resolution 24; drive bodyForce; sides periodic; tau 0.55; reynolds (1 10); writeFields false; conduction false;",
        "lbmDict"));
    const lbm::PermeabilityResult lr = lbm::computePermeability(test::simpleCubicCell(0.216, true), ls);
    ASSERT_TRUE(lr.flowCurve.has_value());
    const auto lbmApparent = lr.flowCurve->at("apparentPermeability").get<std::vector<double>>();
    const auto lbmRe = lr.flowCurve->at("reynolds").get<std::vector<double>>();
    ASSERT_EQ(lbmApparent.size(), 3u);
    const double foamDrop = 1 - apparent[2] / apparent[0], lbmDrop = 1 - lbmApparent[2] / lbmApparent[0];
    std::cout << "apparent k at Re_p " << re[2] << " (simpleFoam) and " << lbmRe[2] << " (LBM): " << 100 * foamDrop << " % and "
              << 100 * lbmDrop << " % below the creeping k\n";
    EXPECT_NEAR(foamDrop, lbmDrop, 0.1 * lbmDrop + 0.002);

    // The case itself keeps the creeping state: computing k again gives the same k and the curve.
    const Json again = computeFoamPermeability(dir);
    EXPECT_DOUBLE_EQ(again.at("permeability").get<double>(), j.at("permeability").get<double>());
    EXPECT_EQ(again.at("flowCurve").at("reynolds").size(), 4u);
}

TEST_F(FlowCurveFoam, OnTwoRanksWithCyclicSidesAsOnOne)
{
    // In parallel the flow curve decomposes its own folder, whose only state is the creeping run's
    // last (not time 0), and a case with cyclic sides keeps the side pair across the slabs on one
    // rank (else the pair has no faces and its flow-rate function object stops simpleFoam).
    if (!openFoamAvailable())
        GTEST_SKIP() << "OpenFOAM's blockMesh/snappyHexMesh/checkMesh/simpleFoam are not on PATH; " << openFoamInstallHint;
    std::vector<Json> runs;
    for (const int ranks : {1, 2}) {
        runs.push_back(runSimpleCubicCurve(dir_ / ("ranks" + std::to_string(ranks)), "(1)", ranks));
    }
    const auto serial = runs[0].at("flowCurve").at("apparentPermeability").get<std::vector<double>>();
    const auto parallel = runs[1].at("flowCurve").at("apparentPermeability").get<std::vector<double>>();
    ASSERT_EQ(parallel.size(), 2u);
    for (const bool c : runs[1].at("flowCurve").at("converged").get<std::vector<bool>>()) EXPECT_TRUE(c);
    for (std::size_t i = 0; i < 2; ++i) EXPECT_NEAR(parallel[i] / serial[i], 1, 1e-3) << i;
}
