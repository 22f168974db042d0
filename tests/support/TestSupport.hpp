// Helpers that several test files share: scratch folders, a fixture with a case folder, the
// message of an expected error, the simple cubic cell, and the renderer of this build.
#pragma once

#include "packfoam/core/Executable.hpp"
#include "packfoam/core/Packing.hpp"
#include "packfoam/core/Renderer.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <numbers>
#include <string>
#include <system_error>
#include <vector>

namespace packfoam::test {

/// Removes, when the test program exits with every test passed, every folder handed to it; after a
/// failure they stay, with the logs the failure messages point to.
inline void removeAtExit(const std::filesystem::path& d)
{
    struct Folders {
        std::vector<std::filesystem::path> paths;
        ~Folders()
        {
            if (!::testing::UnitTest::GetInstance()->Passed()) return;
            for (const auto& p : paths) {
                std::error_code ignored;
                std::filesystem::remove_all(p, ignored);
            }
        }
    };
    static Folders folders;
    if (std::find(folders.paths.begin(), folders.paths.end(), d) == folders.paths.end()) folders.paths.push_back(d);
}

/// An empty folder in the temporary directory, named after `name` and this process (so that
/// test programs run in parallel do not share it); emptied if it was there, removed at exit.
inline std::filesystem::path freshDir(const std::string& name)
{
    const auto d = std::filesystem::temp_directory_path() / ("packfoam-" + name + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(d);
    std::filesystem::create_directories(d);
    removeAtExit(d);
    return d;
}

/// A folder of this process named after `folder` (created, not emptied; removed at exit).
inline std::filesystem::path scratchDir(const std::string& folder)
{
    const auto d = std::filesystem::temp_directory_path() / ("packfoam-" + folder + "-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    removeAtExit(d);
    return d;
}

/// A path for `file` in scratchDir(folder).
inline std::filesystem::path scratchFile(const std::string& folder, const std::string& file)
{
    return scratchDir(folder) / file;
}

/// The message of the E that f throws, or "no error" if it throws nothing.
template <class E, class F>
std::string errorOf(F&& f)
{
    try {
        f();
    } catch (const E& e) {
        return e.what();
    }
    return "no error";
}

/// A fixture with an empty case folder per test (`dir_`, named after the suite, the test and
/// this process), removed after the test.
class CaseFolderTest : public ::testing::Test {
protected:
    void SetUp() override
    {
        const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
        dir_ = freshDir(std::string(info->test_suite_name()) + "-" + info->name());
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }
    std::filesystem::path dir_;
};

/// A small packDict: 1.2 mm cube, volume fraction 0.2, radii uniform in 0.05-0.1 mm, `seed`,
/// then the `extra` entries.
inline std::string smallPackDict(int seed, const std::string& extra = "")
{
    return "\nscale 1e-3;\ndomain (1.2 1.2 1.2);\nseed " + std::to_string(seed) +
           ";\nvolumeFraction 0.2;\nradius { distribution uniform; min 0.05; max 0.1; }\n" + extra;
}

/// Radius of the sphere of a simple cubic cell of edge L at solid fraction c.
inline double simpleCubicRadius(double c, double L = 1e-3) { return std::cbrt(3 * c / (4 * std::numbers::pi)) * L; }

/// One sphere at the centre of a cube of edge L at solid fraction c, periodic on every axis or
/// walled on every axis.
inline Packing simpleCubicCell(double c, bool periodic = true, double L = 1e-3)
{
    Packing p;
    p.box.length = {L, L, L};
    p.box.periodic = {periodic, periodic, periodic};
    p.spheres.push_back({{L / 2, L / 2, L / 2}, simpleCubicRadius(c, L)});
    return p;
}

/// Why no picture can be drawn here (neither DISPLAY nor xvfb-run), or empty: the message of a
/// GTEST_SKIP in the tests that render.
inline std::string noDisplayReason()
{
    const char* display = std::getenv("DISPLAY");
    if ((display && *display) || findExecutable("xvfb-run")) return {};
    return "no DISPLAY and no xvfb-run on PATH: VTK cannot render here; install xvfb and xauth "
           "('apt-get install -y xvfb xauth') to run this test";
}

/// The renderPictures of this build (build/bin), drawing small pictures.
inline RendererOptions testRenderer(int width = 320, int height = 240)
{
    RendererOptions o;
    o.program = std::string(PACKFOAM_BIN_DIR) + "/renderPictures";
    o.width = width;
    o.height = height;
    o.timeoutSeconds = 120;
    return o;
}

} // namespace packfoam::test
