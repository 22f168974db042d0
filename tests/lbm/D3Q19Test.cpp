// Tests of lbm/include/packfoam/lbm/D3Q19.hpp: the opposite rule and the lattice isotropy
// moments that the Chapman-Enskog expansion needs (Krüger et al. 2017, Sec. 3.4).
#include "packfoam/lbm/D3Q19.hpp"

#include <gtest/gtest.h>

using packfoam::lbm::D3Q19;

TEST(D3Q19, OppositeOfOddIsNext)
{
    EXPECT_EQ(D3Q19::opposite(0), 0);
    for (int i = 1; i < 19; i += 2) {
        EXPECT_EQ(D3Q19::opposite(i), i + 1);
        EXPECT_EQ(D3Q19::opposite(i + 1), i);
        for (int a = 0; a < 3; ++a) EXPECT_EQ(D3Q19::c[i][a], -D3Q19::c[i + 1][a]);
    }
}

TEST(D3Q19, VelocitiesAreDistinctAndShort)
{
    for (int i = 0; i < 19; ++i) {
        int len2 = 0;
        for (int a = 0; a < 3; ++a) len2 += D3Q19::c[i][a] * D3Q19::c[i][a];
        EXPECT_LE(len2, 2);
        for (int j = 0; j < i; ++j) EXPECT_NE(D3Q19::c[i], D3Q19::c[j]);
    }
}

TEST(D3Q19, IsotropyMoments)
{
    for (int a = 0; a < 3; ++a) {
        double first = 0;
        for (int i = 0; i < 19; ++i) first += D3Q19::w[i] * D3Q19::c[i][a];
        EXPECT_NEAR(first, 0, 1e-15);
        for (int b = 0; b < 3; ++b) {
            double second = 0;
            for (int i = 0; i < 19; ++i) second += D3Q19::w[i] * D3Q19::c[i][a] * D3Q19::c[i][b];
            EXPECT_NEAR(second, a == b ? D3Q19::cs2 : 0, 1e-15);
            double fourth = 0; // sum w c_a^2 c_b^2 = cs^4 (1 + 2 delta_ab)
            for (int i = 0; i < 19; ++i)
                fourth += D3Q19::w[i] * D3Q19::c[i][a] * D3Q19::c[i][a] * D3Q19::c[i][b] * D3Q19::c[i][b];
            EXPECT_NEAR(fourth, D3Q19::cs2 * D3Q19::cs2 * (a == b ? 3 : 1), 1e-15);
        }
    }
}
