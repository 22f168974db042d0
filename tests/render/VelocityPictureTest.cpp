// Tests of render/src/VelocityPicture.cpp: the middle plane cut from a small fields .vti as
// lbmPermeability writes it (the layout, the solid as NaN, the speeds), its errors, and the
// picture drawn by the renderPictures program: its size, the solid grey, fast and slow fluid.
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Renderer.hpp"
#include "packfoam/core/VtkWriter.hpp"
#include "packfoam/render/Pictures.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "PictureSupport.hpp"
#include "TestSupport.hpp"

#include <cmath>
#include <filesystem>

using namespace packfoam;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

constexpr int nx = 8, ny = 6, nz = 4;
constexpr double h = 1e-4;

/// Cells with i < 2 solid; the fluid moves along x at speed i - 2 (in U_Darcy), plus j along y:
/// still at (2, 0), fastest at (7, 5).
void writeFields(const fs::path& file, bool withSolid = true)
{
    std::vector<float> velocity(3 * nx * ny * nz, 0.0f);
    std::vector<std::uint8_t> solid(nx * ny * nz, 0);
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) {
                const int c = i + nx * (j + ny * k);
                if (i < 2) {
                    solid[c] = 1;
                    continue;
                }
                velocity[3 * c] = float(i - 2);
                velocity[3 * c + 1] = float(j);
            }
    std::vector<VtkArray> arrays{{"velocityOverDarcyVelocity", 3, velocity}, {"latticePressure", 1, std::vector<float>(nx * ny * nz)}};
    if (withSolid) arrays.push_back({"solid", 1, solid});
    writeVti(file, {nx, ny, nz}, {h, h, h}, {1e-3, 0, 0}, arrays);
}

class VelocityPictureTest : public test::CaseFolderTest {
protected:
    void SetUp() override
    {
        CaseFolderTest::SetUp();
        writeFields(dir_ / "fields.vti");
    }
};

TEST_F(VelocityPictureTest, MiddlePlaneAlongTheFlow)
{
    const render::VelocitySlice s = render::readVelocitySlice(dir_ / "fields.vti", 0);
    EXPECT_EQ(s.verticalAxis, 1);
    EXPECT_EQ(s.normalAxis, 2);
    EXPECT_EQ(s.cells[0], nx);
    EXPECT_EQ(s.cells[1], ny);
    EXPECT_EQ(s.layer, nz / 2);
    EXPECT_NEAR(s.position, (nz / 2 + 0.5) * h, 1e-12);
    EXPECT_NEAR(s.origin[0], 1e-3, 1e-12);
    ASSERT_EQ(s.speed.size(), std::size_t(nx * ny));
    EXPECT_TRUE(std::isnan(s.speed[1 + nx * 3])); // solid
    EXPECT_NEAR(s.speed[4 + nx * 3], std::hypot(2.0, 3.0), 1e-6);
    EXPECT_NEAR(s.maxSpeed, std::hypot(5.0, 5.0), 1e-6);
}

TEST_F(VelocityPictureTest, FlowAlongZRunsAcrossThePicture)
{
    const render::VelocitySlice s = render::readVelocitySlice(dir_ / "fields.vti", 2);
    EXPECT_EQ(s.verticalAxis, 0);
    EXPECT_EQ(s.normalAxis, 1);
    EXPECT_EQ(s.cells[0], nz);
    EXPECT_EQ(s.cells[1], nx);
    EXPECT_EQ(s.layer, ny / 2);
    // horizontal z fastest, vertical x: cell (z 1, x 5) holds |(3, 3, 0)|.
    EXPECT_NEAR(s.speed[1 + nz * 5], std::hypot(3.0, 3.0), 1e-6);
    EXPECT_TRUE(std::isnan(s.speed[1 + nz * 1]));
}

TEST_F(VelocityPictureTest, MissingFileOrArrayIsRefused)
{
    EXPECT_THAT(test::errorOf<IoError>([&] { render::readVelocitySlice(dir_ / "none.vti", 0); }),
                HasSubstr("run lbmPermeability with writeFields true"));
    writeFields(dir_ / "noSolid.vti", false);
    EXPECT_THAT(test::errorOf<InputError>([&] { render::readVelocitySlice(dir_ / "noSolid.vti", 0); }),
                HasSubstr("has no cell array 'solid'"));
    EXPECT_THROW(render::readVelocitySlice(dir_ / "fields.vti", 3), InputError);
}

TEST_F(VelocityPictureTest, PictureShowsSolidGreyAndTheFlow)
{
    if (const std::string why = test::noDisplayReason(); !why.empty()) GTEST_SKIP() << why;
    const fs::path png = dir_ / "velocity.png";
    const RenderOutcome outcome = renderVelocityPicture(dir_ / "fields.vti", 0, png, test::testRenderer(400, 300));
    ASSERT_TRUE(outcome.made) << outcome.reason;
    const test::Picture picture = test::readPicture(png);
    EXPECT_EQ(picture.width, 400);
    EXPECT_EQ(picture.height, 300);
    // The solid's grey (0.62), the slow fluid's dark purple and the fast fluid's yellow.
    const auto grey = [](int r, int g, int b) { return std::abs(r - 158) < 8 && std::abs(g - 158) < 8 && std::abs(b - 158) < 8; };
    const auto purple = [](int r, int g, int b) { return r < 110 && g < 90 && b > 60 && b > g + 20; };
    const auto yellow = [](int r, int g, int b) { return r > 180 && g > 180 && b < 110; };
    EXPECT_GT(picture.count(grey), 500u);
    EXPECT_GT(picture.count(purple), 100u);
    EXPECT_GT(picture.count(yellow), 100u);
}

TEST(PictureSize, ParsedOrRefused)
{
    const render::PictureSize s = render::parsePictureSize("640x480");
    EXPECT_EQ(s.width, 640);
    EXPECT_EQ(s.height, 480);
    for (const char* bad : {"640", "640x", "8x480", "640x480x3", "640*480", "99999x10"})
        EXPECT_THROW(render::parsePictureSize(bad), InputError) << bad;
}

} // namespace
