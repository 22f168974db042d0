// Tests of render/src/VelocityPicture.cpp: the middle plane cut from a small fields .vti as
// lbmPermeability writes it (the layout, the solid as NaN, the speeds), the same fields as a
// parallel run's .pvti of two pieces, its errors, and the picture drawn by the renderPictures
// program: its size, the solid grey, fast and slow fluid.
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
#include <variant>
#include <vector>

using namespace packfoam;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

constexpr int nx = 8, ny = 6, nz = 4;
constexpr double h = 1e-4;

/// Cells with i < 2 solid; the fluid moves along x at speed i - 2 (in U_Darcy), plus j along y:
/// still at (2, 0), fastest at (7, 5).
std::vector<VtkArray> fieldArrays(bool withSolid)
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
    return arrays;
}

void writeFields(const fs::path& file, bool withSolid = true)
{
    writeVti(file, {nx, ny, nz}, {h, h, h}, {1e-3, 0, 0}, fieldArrays(withSolid));
}

/// The layers first <= k < end of `arrays` (fields over nx x ny x nz cells).
std::vector<VtkArray> layers(const std::vector<VtkArray>& arrays, int first, int end)
{
    std::vector<VtkArray> out;
    for (const VtkArray& a : arrays)
        std::visit(
            [&](const auto& values) {
                using T = typename std::decay_t<decltype(values)>::value_type;
                const auto per = static_cast<std::size_t>(nx * ny * a.components);
                out.push_back({a.name, a.components, std::vector<T>(values.begin() + first * per, values.begin() + end * per)});
            },
            a.data);
    return out;
}

/// The same fields as a parallel run writes them: two pieces cut at layer k = 3 and their .pvti.
void writeParallelFields(const fs::path& file)
{
    const std::vector<VtkArray> arrays = fieldArrays(true);
    constexpr int cut = 3;
    writeVtiPiece(file.parent_path() / "fields/fields_0.vti", {nx, ny, cut}, {0, 0, 0}, {h, h, h}, {1e-3, 0, 0}, layers(arrays, 0, cut));
    writeVtiPiece(file.parent_path() / "fields/fields_1.vti", {nx, ny, nz - cut}, {0, 0, cut}, {h, h, h}, {1e-3, 0, 0},
                  layers(arrays, cut, nz));
    writePvti(file, {nx, ny, nz}, {h, h, h}, {1e-3, 0, 0}, arrays,
              {{{0, 0, 0}, {nx, ny, cut}, "fields/fields_0.vti"}, {{0, 0, cut}, {nx, ny, nz - cut}, "fields/fields_1.vti"}});
}

void expectSameSlice(const render::VelocitySlice& a, const render::VelocitySlice& b)
{
    EXPECT_EQ(a.cells[0], b.cells[0]);
    EXPECT_EQ(a.cells[1], b.cells[1]);
    EXPECT_EQ(a.layer, b.layer);
    EXPECT_DOUBLE_EQ(a.position, b.position);
    EXPECT_DOUBLE_EQ(a.origin[0], b.origin[0]);
    EXPECT_DOUBLE_EQ(a.origin[1], b.origin[1]);
    EXPECT_DOUBLE_EQ(a.maxSpeed, b.maxSpeed);
    ASSERT_EQ(a.speed.size(), b.speed.size());
    for (std::size_t c = 0; c < a.speed.size(); ++c) {
        if (std::isnan(b.speed[c])) EXPECT_TRUE(std::isnan(a.speed[c])) << c;
        else EXPECT_EQ(a.speed[c], b.speed[c]) << c;
    }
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

TEST_F(VelocityPictureTest, ParallelFieldsReadAsTheirWholeImage)
{
    writeParallelFields(dir_ / "fields.pvti");
    // Flow along x: the middle layer z = 2 lies in the first piece; along z: the plane y = 3
    // crosses both.
    for (int flow : {0, 2}) {
        SCOPED_TRACE(flow);
        expectSameSlice(render::readVelocitySlice(dir_ / "fields.pvti", flow), render::readVelocitySlice(dir_ / "fields.vti", flow));
    }
    const render::VelocitySlice s = render::readVelocitySlice(dir_ / "fields.pvti", 2);
    EXPECT_NEAR(s.speed[1 + nz * 5], std::hypot(3.0, 3.0), 1e-6); // (z 1, x 5) in the first piece
    EXPECT_NEAR(s.speed[3 + nz * 5], std::hypot(3.0, 3.0), 1e-6); // (z 3, x 5) in the second
    // Only the pieces that hold the plane are read: without the second, flow along x still
    // reads z = 2; along z the plane needs it.
    fs::remove(dir_ / "fields/fields_1.vti");
    EXPECT_EQ(render::readVelocitySlice(dir_ / "fields.pvti", 0).layer, nz / 2);
    EXPECT_THAT(test::errorOf<IoError>([&] { render::readVelocitySlice(dir_ / "fields.pvti", 2); }),
                HasSubstr("a piece the .pvti lists is missing or unreadable"));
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
