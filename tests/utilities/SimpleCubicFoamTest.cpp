// Validation of poreMesh + simpleFoam + foamPermeability on the simple cubic array at c = 0.216
// against Zick & Homsy (1982), Table 2: k/a^2 = 0.13824. One sphere in a periodic cell, flow in
// z by a body force, symmetry sides; backgrounds 16/24/32; errors from above, falling, GCI.
#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/GridConvergence.hpp"
#include "packfoam/core/Log.hpp"
#include "packfoam/utilities/FoamPermeability.hpp"
#include "packfoam/utilities/FoamRunner.hpp"
#include "packfoam/utilities/PoreMesh.hpp"

#include <gtest/gtest.h>

#include "FoamTestSupport.hpp"
#include "TestSupport.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>

using namespace packfoam;
using namespace packfoam::utilities;
namespace fs = std::filesystem;

/// A case folder per test, removed after it (also when a run fails).
using SimpleCubicFoam = test::CaseFolderTest;

TEST_F(SimpleCubicFoam, ConvergesToZickHomskyFromAbove)
{
    if (!openFoamAvailable())
        GTEST_SKIP() << "OpenFOAM's blockMesh/snappyHexMesh/checkMesh/simpleFoam are not on PATH; " << openFoamInstallHint;
    const double c = 0.216, L = 1e-3;
    const double a = test::simpleCubicRadius(c, L);
    const double kExact = 0.13824 * a * a; // Zick & Homsy (1982), Table 2
    const Packing p = test::simpleCubicCell(c, true, L);

    const std::vector<int> backgrounds{16, 24, 32};
    std::vector<double> k, err;
    for (int n : backgrounds) {
        const fs::path dir = dir_ / ("sc-" + std::to_string(n));
        const auto s = readPoreMeshSettings(Dictionary::parse(
            "flowDirection z; sides symmetry; background " + std::to_string(n) + "; surfaceLevel (0 0);", "poreMeshDict"));
        writePoreMeshCase(dir, p, s, defaultTemplateDir());
        const Json mesh = runPoreMeshing(dir);
        EXPECT_EQ(mesh["regions"].get<int>(), 1);
        EXPECT_LT(std::abs(mesh["lostFraction"].get<double>()), 0.01) << "background " << n;
        runSimpleFoam(dir, 1);
        const Json j = computeFoamPermeability(dir);
        EXPECT_TRUE(j["converged"].get<bool>()) << "background " << n;
        k.push_back(j["permeability"].get<double>());
        err.push_back(k.back() / kExact - 1);
        std::cout << "background " << n << ": " << j["cells"] << " cells, " << j["iterations"] << " iterations, "
                  << j["wallTime"] << " s, k error " << formatNumber(100 * err.back(), 3) << " %\n";
    }
    // Castellated + snapped meshes with the default two prism layers over-predict k (+4.3 % at 16,
    // +2.4 % at 24, +1.5 % at 32 cells; docs/validation.md, "Prism layers"). The bound of 2 % at
    // 32 leaves a margin over the 1.47 % measured (without layers: 2.7 %).
    for (std::size_t i = 0; i < err.size(); ++i) EXPECT_GT(err[i], 0) << "background " << backgrounds[i];
    EXPECT_GT(err[0], err[1]);
    EXPECT_GT(err[1], err[2]);
    EXPECT_LT(err[2], 0.02);
    const auto r = richardson(k[2], k[1], k[0], 1.0 / 32, 1.0 / 24, 1.0 / 16);
    ASSERT_TRUE(r.has_value());
    const Richardson& g = *r;
    std::cout << "observed order " << formatNumber(g.order, 3) << ", extrapolated error "
              << formatNumber(100 * (g.extrapolated / kExact - 1), 3) << " %, GCI(32) " << formatNumber(100 * g.gciFine, 3)
              << " %\n";
    // Between first and third order, and the extrapolation closer to the exact value than the finest mesh.
    EXPECT_GT(g.order, 1.0);
    EXPECT_LT(g.order, 3.5);
    EXPECT_LT(std::abs(g.extrapolated / kExact - 1), err[2]);
}

TEST_F(SimpleCubicFoam, PrismLayersHalveTheSnappedMeshError)
{
    if (!openFoamAvailable())
        GTEST_SKIP() << "OpenFOAM's blockMesh/snappyHexMesh/checkMesh/simpleFoam are not on PATH; " << openFoamInstallHint;
    // Background 16 (6 cells per radius): +11.6 % without layers, +4.3 % with two (measured).
    const double c = 0.216, L = 1e-3;
    const double a = test::simpleCubicRadius(c, L);
    const double kExact = 0.13824 * a * a; // Zick & Homsy (1982), Table 2
    const Packing p = test::simpleCubicCell(c, true, L);
    std::array<double, 2> err{};
    for (int layers : {0, 2}) {
        const fs::path dir = dir_ / ("sc-layers-" + std::to_string(layers));
        const auto s = readPoreMeshSettings(Dictionary::parse(
            "flowDirection z; sides symmetry; background 16; surfaceLevel (0 0); layers " + std::to_string(layers) + ";",
            "poreMeshDict"));
        writePoreMeshCase(dir, p, s, defaultTemplateDir());
        const Json mesh = runPoreMeshing(dir);
        if (layers > 0) EXPECT_GT(mesh["layersMean"].get<double>(), 0.9 * layers); // grown on the whole sphere
        else EXPECT_FALSE(mesh.contains("layersMean"));
        runSimpleFoam(dir, 1);
        const Json j = computeFoamPermeability(dir);
        EXPECT_TRUE(j["converged"].get<bool>());
        EXPECT_EQ(j["layers"].get<int>(), layers);
        err[layers / 2] = j["permeability"].get<double>() / kExact - 1;
        std::cout << "layers " << layers << ": " << j["cells"] << " cells, k error " << formatNumber(100 * err[layers / 2], 3) << " %\n";
    }
    EXPECT_GT(err[1], 0);
    EXPECT_LT(err[1], 0.5 * err[0]);
}

TEST_F(SimpleCubicFoam, DenseArrayWithinTwoPercentWithOneSurfaceLevel)
{
    if (!openFoamAvailable())
        GTEST_SKIP() << "OpenFOAM's blockMesh/snappyHexMesh/checkMesh/simpleFoam are not on PATH; " << openFoamInstallHint;
    // c = 0.45: the spheres are 0.05 L apart, the narrowest throats of the ordered arrays short of
    // touching. Zick & Homsy (1982), Table 2: K = 28.1. Background 32 with one surface level
    // (30 surface cells per radius, 3 across the gap) measured +1.34 % (56 800 cells).
    const double c = 0.45, L = 1e-3;
    const double a = std::cbrt(3 * c / (4 * std::numbers::pi)) * L;
    const double kExact = 2 * a * a / (9 * c * 28.1);
    Packing p;
    p.box.length = {L, L, L};
    p.box.periodic = {true, true, true};
    p.spheres.push_back({{L / 2, L / 2, L / 2}, a});
    const fs::path& dir = dir_;
    const auto s = readPoreMeshSettings(
        Dictionary::parse("flowDirection z; sides cyclic; drive bodyForce; background 32; surfaceLevel (1 1);", "poreMeshDict"));
    writePoreMeshCase(dir, p, s, defaultTemplateDir());
    runPoreMeshing(dir);
    runSimpleFoam(dir, 1);
    const Json j = computeFoamPermeability(dir);
    EXPECT_TRUE(j["converged"].get<bool>());
    const double err = j["permeability"].get<double>() / kExact - 1;
    std::cout << j["cells"] << " cells, " << j["iterations"] << " iterations, k error " << formatNumber(100 * err, 3) << " %\n";
    EXPECT_GT(err, 0);    // snapped meshes approach from above
    EXPECT_LT(err, 0.02); // within 2 % at 30 surface cells per radius
}

TEST_F(SimpleCubicFoam, AMeshingThatFailsHalfWayLeavesNoMeshForTheSolver)
{
    // A snappyHexMesh that fails (here its dictionary is broken after the case was written) must
    // not leave blockMesh's background box for foamPermeability to take as the pore mesh.
    if (!openFoamAvailable())
        GTEST_SKIP() << "OpenFOAM's blockMesh/snappyHexMesh/checkMesh/simpleFoam are not on PATH; " << openFoamInstallHint;
    const fs::path dir = dir_ / "broken";
    const auto s = readPoreMeshSettings(
        Dictionary::parse("flowDirection z; sides symmetry; background 8; surfaceLevel (0 0);", "poreMeshDict"));
    writePoreMeshCase(dir, test::simpleCubicCell(0.216, true, 1e-3), s, defaultTemplateDir());
    writeTextFile(dir / "system" / "snappyHexMeshDict", "FoamFile { version 2.0; format ascii; class dictionary; "
                                                        "object snappyHexMeshDict; }\ncastellatedMesh yes;\n");
    EXPECT_THROW(runPoreMeshing(dir), ExternalError);
    EXPECT_TRUE(fs::exists(dir / "constant" / "polyMesh" / "owner")); // blockMesh's box is there
    for (const std::string& e : {test::errorOf<IoError>([&] { runSimpleFoam(dir, 1); }),
                                 test::errorOf<IoError>([&] { computeFoamPermeability(dir); }),
                                 test::errorOf<IoError>([&] { exportMesh(dir, "vtk"); })}) {
        EXPECT_NE(e.find("did not finish meshing"), std::string::npos) << e;
        EXPECT_NE(e.find("-run again; or, if you have meshed the case by hand since, remove"), std::string::npos) << e;
    }
    EXPECT_FALSE(fs::exists(dir / "postProcessing" / "foamPermeability" / "permeability.json"));

    // Writing the case again starts afresh: the old mesh and its record are gone.
    writePoreMeshCase(dir, test::simpleCubicCell(0.216, true, 1e-3), s, defaultTemplateDir());
    EXPECT_FALSE(fs::exists(dir / "postProcessing" / "poreMesh" / "mesh.json"));
    EXPECT_FALSE(fs::exists(dir / "constant" / "polyMesh"));
}
