// Tests of core/src/AtomicFile.cpp and Json.cpp: a failed write keeps the previous file.
#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Json.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace packfoam;
namespace fs = std::filesystem;

namespace {
/// A folder of this test's own: ctest runs tests in parallel.
fs::path testDir()
{
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    return fs::temp_directory_path() / ("packfoamAtomic_" + std::string(info->test_suite_name()) + "_" + info->name());
}
} // namespace

TEST(AtomicFile, AFailedWriteLeavesThePreviousFileAndNoTemporary)
{
    const auto dir = testDir() / "sub";
    fs::remove_all(dir.parent_path());
    const auto f = dir / "result.txt";
    writeTextFile(f, "old");
    EXPECT_THROW(writeFileAtomically(f, [](std::ostream& out) { out << "half"; throw IoError("boom"); }), IoError);
    EXPECT_EQ(readTextFile(f), "old");
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1);
    writeTextFile(f, "new");
    EXPECT_EQ(readTextFile(f), "new");
}

TEST(Json, RefusesNonFiniteNumbersAndKeepsThePreviousFile)
{
    fs::remove_all(testDir());
    const auto f = testDir() / "k.json";
    writeJson(f, Json{{"permeability", 1e-10}});
    EXPECT_THROW(writeJson(f, Json{{"permeability", std::nan("")}}), NumericalError);
    EXPECT_DOUBLE_EQ(readJson(f)["permeability"].get<double>(), 1e-10);
}
