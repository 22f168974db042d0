// Tests of lbm/src/Permeability.cpp: lbmDict keys and their errors, the non-percolating case
// (k = 0 with the reason), and the app's files: permeability.json and fields.vti, and nothing
// written when the run fails.
#include "packfoam/lbm/Permeability.hpp"

#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Json.hpp"
#include "packfoam/core/Log.hpp"

#include <gtest/gtest.h>

#include <filesystem>

using namespace packfoam;
using namespace packfoam::lbm;
namespace fs = std::filesystem;

namespace {

Dictionary dict(const std::string& text) { return Dictionary::parse(text, "lbmDict"); }

std::string errorOf(const std::string& text)
{
    try {
        readLbmSettings(dict(text));
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

fs::path makeCase(const std::string& name, const std::string& lbmDict, double radius)
{
    const fs::path dir = fs::temp_directory_path() / ("packfoam_lbm_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "system");
    writeTextFile(dir / "system" / "lbmDict", lbmDict);
    Packing p;
    p.box.length = {1e-3, 1e-3, 1e-3};
    p.box.periodic = {true, true, true};
    p.spheres.push_back({{5e-4, 5e-4, 5e-4}, radius});
    writePackingCsv(dir / "constant" / "packing.csv", p);
    return dir;
}

} // namespace

TEST(LbmSettings, DefaultsAndKeys)
{
    const LbmSettings s = readLbmSettings(dict("resolution 24; flowDirection x; sides periodic; collision BGK; "
                                               "tau 0.8; precision float; tolerance 1e-5; maxSteps 500;"));
    EXPECT_EQ(s.resolution, 24);
    EXPECT_EQ(s.solver.flowAxis, 0);
    EXPECT_FALSE(s.wallSides);
    EXPECT_EQ(s.solver.collision, CollisionModel::Bgk);
    EXPECT_DOUBLE_EQ(s.solver.tau, 0.8);
    EXPECT_EQ(s.solver.precision, Precision::Float);
    EXPECT_EQ(s.solver.maxSteps, 500);
    const LbmSettings d = readLbmSettings(dict(""));
    EXPECT_EQ(d.solver.collision, CollisionModel::Trt);
    EXPECT_DOUBLE_EQ(d.solver.magic, 0.1875);
    EXPECT_TRUE(d.wallSides);
    EXPECT_EQ(d.solver.flowAxis, 2);
}

TEST(LbmSettings, BadValuesNameFileLineAndFix)
{
    const std::string tau = errorOf("collision TRT;\ntau 0.5;");
    EXPECT_NE(tau.find("lbmDict:2"), std::string::npos) << tau;
    EXPECT_NE(tau.find("tau"), std::string::npos) << tau;
    const std::string drive = errorOf("drive pressure;");
    EXPECT_NE(drive.find("bodyForce"), std::string::npos) << drive;
    EXPECT_NE(errorOf("collision LBGK;").find("collision"), std::string::npos);
    EXPECT_NE(errorOf("flowDirection w;").find("flowDirection"), std::string::npos);
    EXPECT_NE(errorOf("resolution 2;").find("resolution"), std::string::npos);
    EXPECT_NE(errorOf("precision half;").find("precision"), std::string::npos);
}

TEST(Permeability, ClosedPoreSpaceGivesZeroWithReason)
{
    // A sphere wider than the duct between walls closes every cross-section.
    Packing p;
    p.box.length = {1, 1, 1};
    p.box.periodic = {false, false, true};
    p.spheres.push_back({{0.5, 0.5, 0.5}, 0.72});
    LbmSettings s = readLbmSettings(dict("resolution 12; sides wall;"));
    s.solver.progress = false;
    const PermeabilityResult r = computePermeability(p, s);
    EXPECT_FALSE(r.percolating);
    EXPECT_EQ(r.permeability, 0.0);
    EXPECT_NE(r.note.find("percolate"), std::string::npos) << r.note;
    const Json j = permeabilityJson(r, s);
    EXPECT_EQ(j["permeability"].get<double>(), 0.0);
    EXPECT_FALSE(j["percolating"].get<bool>());
}

TEST(Permeability, AppWritesResultAndFields)
{
    setQuiet(true);
    const fs::path dir =
        makeCase("ok", "resolution 12; sides periodic; drive bodyForce; tolerance 1e-5; precision float;", 3e-4);
    CaseOptions options;
    options.caseDir = dir;
    runLbmPermeability(options);
    const Json j = readJson(dir / "postProcessing" / "lbmPermeability" / "permeability.json");
    for (const char* key : {"permeability", "porosity", "converged", "wallTime", "method", "mlups", "steps",
                            "resolution", "tau", "collision", "tortuosity", "Re", "Mach"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j["converged"].get<bool>());
    EXPECT_GT(j["permeability"].get<double>(), 0);
    EXPECT_LT(j["Re"].get<double>(), 0.1);
    EXPECT_LT(j["Mach"].get<double>(), 0.01);
    EXPECT_GE(j["tortuosity"].get<double>(), 1.0);
    EXPECT_TRUE(fs::exists(dir / "postProcessing" / "lbmPermeability" / "fields.vti"));
    fs::remove_all(dir);
}

TEST(Permeability, FailedRunWritesNothing)
{
    setQuiet(true);
    const fs::path dir = makeCase("mach", "resolution 12; sides periodic; latticeForce 0.009; maxSteps 4000;", 2e-4);
    const fs::path result = dir / "postProcessing" / "lbmPermeability" / "permeability.json";
    writeTextFile(result, "{\"previous\": true}\n");
    CaseOptions options;
    options.caseDir = dir;
    EXPECT_THROW(runLbmPermeability(options), NumericalError);
    EXPECT_TRUE(readJson(result).contains("previous"));
    fs::remove_all(dir);
}
