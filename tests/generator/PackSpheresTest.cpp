// Tests of generator/src/PackSpheres.cpp: the whole packSpheres run on a case folder —
// outputs written, targets hit, and bad input refused with a clear error that leaves the
// previous results in place.
#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Json.hpp"
#include "packfoam/core/Packing.hpp"
#include "packfoam/core/VoxelImage.hpp"
#include "packfoam/generator/OverlapCheck.hpp"
#include "packfoam/generator/PackSpheres.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "TestSupport.hpp"

#include <cstdlib>
#include <filesystem>

using namespace packfoam;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

const std::string goodDict = test::smallPackDict(3, "voxels 16;\n");

class PackSpheresCase : public test::CaseFolderTest {
protected:
    void SetUp() override
    {
        CaseFolderTest::SetUp();
        writeDict(goodDict);
    }
    void writeDict(const std::string& text) { writeTextFile(dir_ / "system/packDict", text); }
    void run() const
    {
        CaseOptions o;
        o.caseDir = dir_;
        packSpheres(o);
    }
    std::string errorOf(const std::string& dict)
    {
        writeDict(dict);
        return test::errorOf<InputError>([&] { run(); });
    }
};

const char* outputs[] = {"constant/packing.csv", "constant/packing.vtp", "constant/triSurface/packing.stl",
                         "constant/voxels.vti", "postProcessing/packSpheres/report.json",
                         "postProcessing/packSpheres/report.md"};

} // namespace

TEST_F(PackSpheresCase, WritesEveryOutputAndHitsTheTarget)
{
    run();
    for (const char* f : outputs) EXPECT_TRUE(fs::exists(dir_ / f)) << f;
    const Packing p = readPackingCsv(dir_ / "constant/packing.csv");
    EXPECT_TRUE(checkPacking(p).ok());
    const double vMax = sphereVolume(0.1e-3) / p.box.volume();
    EXPECT_NEAR(p.volumeFraction(), 0.2, vMax);
    const Json r = readJson(dir_ / "postProcessing/packSpheres/report.json");
    EXPECT_EQ(r["count"].get<std::size_t>(), p.spheres.size());
    EXPECT_NEAR(r["volumeFraction"]["realised"].get<double>(), p.volumeFraction(), 1e-12);
    EXPECT_EQ(r["position"]["x"]["slabSolidFraction"].size(), 20u);
}

TEST_F(PackSpheresCase, VoxelImageInEveryFormatReadsBackAlike)
{
    writeDict(test::smallPackDict(3, "voxels 16;\nvoxelFormats (vti mhd tiff);\n"));
    run();
    const VoxelGrid vti = readVoxelImage(dir_ / "constant/voxels.vti", {});
    EXPECT_GT(vti.porosity(), 0.5);
    EXPECT_LT(vti.porosity(), 1);
    EXPECT_EQ(fs::file_size(dir_ / "constant/voxels.raw"), vti.cellCount());
    const VoxelGrid mhd = readVoxelImage(dir_ / "constant/voxels.mhd", {});
    EXPECT_EQ(mhd.cells, vti.cells);
    EXPECT_NEAR(mhd.spacing / vti.spacing, 1, 1e-12);
    EXPECT_EQ(mhd.solid, vti.solid);
    VoxelImageOptions tiff;
    tiff.voxelSize = vti.spacing;
    EXPECT_EQ(readVoxelImage(dir_ / "constant/voxels.tif", tiff).solid, vti.solid);
}

TEST_F(PackSpheresCase, TheSameSeedGivesTheSamePacking)
{
    run();
    const std::string first = readTextFile(dir_ / "constant/packing.csv");
    run();
    EXPECT_EQ(readTextFile(dir_ / "constant/packing.csv"), first);
}

TEST_F(PackSpheresCase, BadInputIsRefusedAndThePreviousResultsStay)
{
    run();
    std::vector<std::string> before;
    for (const char* f : outputs) before.push_back(readTextFile(dir_ / f));

    EXPECT_THAT(errorOf("domain (1 1 1)\nradius { distribution uniform; min 0.05; max 0.1; }"),
                HasSubstr("packDict:2"));  // a broken dictionary: missing ';'
    EXPECT_THAT(errorOf("scale 1e-3; domain (1.2 1.2 1.2); volumeFraction 0.6;\n"
                        "radius { distribution uniform; min 0.05; max 0.1; }"),
                HasSubstr("volumeFraction 0.6 is above what compactFilter reaches"));
    EXPECT_THAT(errorOf("scale 1e-3; domain (1.2 1.2 1.2);\nradius { distribution uniform; min 0.2; max 0.1; }"),
                HasSubstr("packDict:2"));  // min > max
    EXPECT_THAT(errorOf("scale 1e-3; domain (1.2 1.2 1.2);\nradius { distribution uniform; min -0.05; max 0.1; }"),
                HasSubstr("min"));         // a negative radius
    EXPECT_THAT(errorOf("scale 1e-3; domain (0.1 1.2 1.2);\nradius { distribution uniform; min 0.05; max 0.1; }"),
                HasSubstr("smaller than one sphere"));
    EXPECT_THAT(errorOf("scale 1e-3; domain (1.2 1.2 1.2); method compact;\nradius { distribution uniform; min 0.05; max 0.1; }"),
                HasSubstr("use one of: compactFilter | densify"));

    for (std::size_t i = 0; i < std::size(outputs); ++i)
        EXPECT_EQ(readTextFile(dir_ / outputs[i]), before[i]) << outputs[i] << " changed after a failed run";
    for (const auto& e : fs::recursive_directory_iterator(dir_))
        EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
}

TEST_F(PackSpheresCase, TheAppExitsWithOneAndPrintsTheErrorOnBadInput)
{
    writeDict("domain (1 1 1);\nradius { distribution uniform; min 0.2; max 0.1; }\n");
    const std::string cmd = std::string(PACKFOAM_BIN_DIR) + "/packSpheres -case " + dir_.string() + " 2> "
        + (dir_ / "err.txt").string() + " > /dev/null";
    const int status = std::system(cmd.c_str());
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 1);
    EXPECT_THAT(readTextFile(dir_ / "err.txt"), HasSubstr("Error: "));
    const std::string usage = std::string(PACKFOAM_BIN_DIR) + "/packSpheres -nonsense > /dev/null 2>&1";
    const int u = std::system(usage.c_str());
    EXPECT_EQ(WEXITSTATUS(u), 2);
}

TEST_F(PackSpheresCase, DensifyReachesARandomCloseTargetAndKeepsTheSizeLaw)
{
    writeDict("scale 1e-3; domain (1.5 1.5 1.5); periodic true; seed 2; volumeFraction 0.6; method densify;\n"
              "radius { distribution uniform; min 0.05; max 0.15; }\nstl no;\n");
    run();
    const Packing p = readPackingCsv(dir_ / "constant/packing.csv");
    EXPECT_TRUE(checkPacking(p).ok());
    EXPECT_NEAR(p.volumeFraction(), 0.6, sphereVolume(0.15e-3) / p.box.volume());
    const Json r = readJson(dir_ / "postProcessing/packSpheres/report.json");
    EXPECT_GT(r["size"]["byNumber"]["kolmogorovSmirnov"]["pValue"].get<double>(), 1e-3);
    // Below jamming the spheres need not touch, but a dense pack has many near neighbours.
    EXPECT_GT(r["contacts"]["meanCoordinationGap5Percent"].get<double>(), 4.0);
}

// The picture of the report: drawn by the callback the app passes (renderPictures); a renderer
// that cannot run leaves the report whole, with one line saying why.
TEST_F(PackSpheresCase, ReportSurvivesAMissingRendererAndSaysSo)
{
    CaseOptions o;
    o.caseDir = dir_;
    RendererOptions missing;
    missing.program = (dir_ / "nowhere/renderPictures").string();
    packSpheres(o, {}, [&](const fs::path& csv, const fs::path& png) { return renderPackingPicture(csv, png, missing); });
    for (const char* f : outputs) EXPECT_TRUE(fs::exists(dir_ / f)) << f;
    EXPECT_FALSE(fs::exists(dir_ / "postProcessing/packSpheres/packing.png"));
    const std::string md = readTextFile(dir_ / "postProcessing/packSpheres/report.md");
    EXPECT_THAT(md, HasSubstr("No picture of the packing: renderPictures is not an executable at"));
    EXPECT_THAT(md, HasSubstr("## Sizes")); // the rest is there
    const Json r = readJson(dir_ / "postProcessing/packSpheres/report.json");
    EXPECT_FALSE(r["picture"]["made"].get<bool>());
}

TEST_F(PackSpheresCase, PicturesFalseDrawsNothingAndDropsAnEarlierPicture)
{
    writeTextFile(dir_ / "postProcessing/packSpheres/packing.png", "an earlier run's");
    writeDict(goodDict + "pictures false;\n");
    CaseOptions o;
    o.caseDir = dir_;
    bool called = false;
    packSpheres(o, {}, [&](const fs::path&, const fs::path&) {
        called = true;
        return RenderOutcome{};
    });
    EXPECT_FALSE(called);
    EXPECT_FALSE(fs::exists(dir_ / "postProcessing/packSpheres/packing.png"));
    EXPECT_THAT(readTextFile(dir_ / "postProcessing/packSpheres/report.md"), HasSubstr("No picture of the packing: pictures false."));
}

TEST_F(PackSpheresCase, ReportShowsThePicture)
{
    if (const std::string why = test::noDisplayReason(); !why.empty()) GTEST_SKIP() << why;
    CaseOptions o;
    o.caseDir = dir_;
    packSpheres(o, {}, [](const fs::path& csv, const fs::path& png) {
        return renderPackingPicture(csv, png, test::testRenderer(240, 180));
    });
    EXPECT_GT(fs::file_size(dir_ / "postProcessing/packSpheres/packing.png"), 0u);
    EXPECT_THAT(readTextFile(dir_ / "postProcessing/packSpheres/report.md"),
                HasSubstr("![The packing: spheres coloured by radius](packing.png)"));
    EXPECT_TRUE(readJson(dir_ / "postProcessing/packSpheres/report.json")["picture"]["made"].get<bool>());
}
