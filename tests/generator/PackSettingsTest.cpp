// Tests of generator/src/PackSettings.cpp: the densifyCoeffs keys and their ranges.
#include "packfoam/core/Dictionary.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/generator/PackSettings.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

using namespace packfoam;

namespace {

PackSettings settingsWith(const std::string& coeffs)
{
    return readPackSettings(Dictionary::parse("scale 1e-3;\ndomain (1 1 1);\nmethod densify;\n"
                                              "radius { distribution constant; radius 0.1; }\n" +
                                                  coeffs,
                                              "packDict"));
}

} // namespace

TEST(PackSettings, DensifyCoeffsSetTheJammingCriterion)
{
    const PackSettings defaults = settingsWith("");
    const PackSettings s = settingsWith("densifyCoeffs { maxSweeps 5000; jammingWindow 500; jammingTolerance 1e-3; }\n");
    EXPECT_EQ(s.densify.maxSweeps, 5000);
    EXPECT_EQ(s.densify.jammingWindow, 500);
    EXPECT_DOUBLE_EQ(s.densify.jammingTolerance, 1e-3);
    EXPECT_NE(defaults.densify.jammingWindow, 500);
    try {
        (void)settingsWith("densifyCoeffs\n{\n    jammingTolerance 0;\n}\n");
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_THAT(e.what(), ::testing::HasSubstr("packDict:7"));
        EXPECT_THAT(e.what(), ::testing::HasSubstr("jammingTolerance"));
    }
    EXPECT_THROW((void)settingsWith("densifyCoeffs { jammingWindow 3; }\n"), InputError);
}
