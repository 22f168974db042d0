// Tests of core/src/PermeabilityTensor.cpp: a tensor built from known principal values and axes
// gives them back, the asymmetry of an unsymmetric one, the anisotropy and when it is unbounded.
#include "packfoam/core/PermeabilityTensor.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace packfoam;

namespace {

/// R diag(values) R^T for the rotation by `angle` about z.
Matrix3 rotatedDiagonal(std::array<double, 3> values, double angle)
{
    const double c = std::cos(angle), s = std::sin(angle);
    const double r[3][3] = {{c, -s, 0}, {s, c, 0}, {0, 0, 1}};
    Matrix3 k{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int n = 0; n < 3; ++n) k[i][j] += r[i][n] * values[n] * r[j][n];
    return k;
}

} // namespace

TEST(PermeabilityTensor, GivesBackThePrincipalValuesAndAxesOfARotatedTensor)
{
    const double angle = 0.3;
    const PermeabilityTensor t = permeabilityTensor(rotatedDiagonal({4e-10, 1e-10, 2e-10}, angle), 1e-6);
    EXPECT_NEAR(t.principal[0], 4e-10, 1e-22);
    EXPECT_NEAR(t.principal[1], 2e-10, 1e-22);
    EXPECT_NEAR(t.principal[2], 1e-10, 1e-22);
    // Largest along (cos, sin, 0), then z, smallest along (-sin, cos, 0) with its sign flipped so
    // that the largest component is positive.
    EXPECT_NEAR(t.principalAxes[0][0], std::cos(angle), 1e-12);
    EXPECT_NEAR(t.principalAxes[0][1], std::sin(angle), 1e-12);
    EXPECT_NEAR(t.principalAxes[1][2], 1, 1e-12);
    EXPECT_NEAR(t.principalAxes[2][0], -std::sin(angle), 1e-12);
    EXPECT_NEAR(t.principalAxes[2][1], std::cos(angle), 1e-12);
    ASSERT_TRUE(t.anisotropy);
    EXPECT_NEAR(*t.anisotropy, 4, 1e-10);
    EXPECT_LT(t.asymmetry, 1e-14);
    EXPECT_NEAR(t.meanDiagonal, 7e-10 / 3, 1e-22);
}

TEST(PermeabilityTensor, AsymmetryIsTheLargestSkewOverTheLargestDiagonal)
{
    Matrix3 k{{{2, 0.1, 0}, {0.04, 1, 0}, {0, 0, 1}}};
    const PermeabilityTensor t = permeabilityTensor(k, 1e-6);
    EXPECT_DOUBLE_EQ(t.asymmetry, 0.06 / 2);
    // The principal values are the symmetric part's: k_xy = 0.07.
    const double mean = 1.5, half = std::sqrt(0.25 + 0.07 * 0.07);
    EXPECT_NEAR(t.principal[0], mean + half, 1e-12);
    EXPECT_NEAR(t.principal[1], 1, 1e-12);
    EXPECT_NEAR(t.principal[2], mean - half, 1e-12);
}

TEST(PermeabilityTensor, AnisotropyIsUnboundedWhereADirectionHasNoFlow)
{
    // Slits normal to z: no flow along z.
    const PermeabilityTensor slit = permeabilityTensor({{{1, 0, 0}, {0, 1, 0}, {0, 0, 0}}}, 1e-6);
    EXPECT_FALSE(slit.anisotropy);
    // A smallest value at the runs' tolerance is not told from zero either; above it, it is.
    EXPECT_FALSE(permeabilityTensor({{{1, 0, 0}, {0, 1, 0}, {0, 0, 1e-7}}}, 1e-6).anisotropy);
    const PermeabilityTensor thin = permeabilityTensor({{{1, 0, 0}, {0, 1, 0}, {0, 0, 1e-3}}}, 1e-6);
    ASSERT_TRUE(thin.anisotropy);
    EXPECT_NEAR(*thin.anisotropy, 1e3, 1e-9);
    // Nothing percolates: all zero, nothing to divide by.
    const PermeabilityTensor none = permeabilityTensor(Matrix3{}, 1e-6);
    EXPECT_FALSE(none.anisotropy);
    EXPECT_EQ(none.asymmetry, 0);
}

TEST(PermeabilityTensor, ItsJsonKeysAreTheTensorItsConventionAndTheMeanOfTheDiagonal)
{
    const PermeabilityTensor t = permeabilityTensor(rotatedDiagonal({4e-10, 1e-10, 2e-10}, 0.3), 1e-6);
    Json j;
    writeTensorKeys(j, t);
    EXPECT_DOUBLE_EQ(j["tensor"][0][1].get<double>(), t.k[0][1]);
    EXPECT_DOUBLE_EQ(j["tensor"][1][0].get<double>(), t.k[1][0]);
    EXPECT_EQ(j["tensorConvention"].get<std::string>(), std::string(tensorConvention));
    EXPECT_DOUBLE_EQ(j["principal"]["values"][2].get<double>(), t.principal[2]);
    EXPECT_DOUBLE_EQ(j["principal"]["axes"][0][1].get<double>(), t.principalAxes[0][1]);
    EXPECT_NEAR(j["anisotropy"].get<double>(), 4, 1e-10);
    EXPECT_NEAR(j["permeability"].get<double>(), 7e-10 / 3, 1e-22);
    EXPECT_NEAR(j["permeabilityMilliDarcy"].get<double>(), 7e-10 / 3 / 9.869233e-16, 1e-6);
    // Unbounded anisotropy is written as null, not a number.
    Json slit;
    writeTensorKeys(slit, permeabilityTensor({{{1, 0, 0}, {0, 1, 0}, {0, 0, 0}}}, 1e-6));
    EXPECT_TRUE(slit["anisotropy"].is_null());
    // The log states the convention and every row.
    const auto lines = tensorLogLines(t);
    ASSERT_GE(lines.size(), 5u);
    EXPECT_NE(lines[0].find("column j is the run driven along axis j"), std::string::npos);
    EXPECT_EQ(lines[1].rfind("  x  (", 0), 0u) << lines[1];
}
