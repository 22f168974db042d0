// Tests of lbm/include/packfoam/lbm/Units.hpp: viscosity from tau and permeability scaling.
#include "packfoam/lbm/Units.hpp"

#include <gtest/gtest.h>

using packfoam::lbm::Units;

TEST(Units, ViscosityFromTau)
{
    const Units u = Units::fromTau(1e-5, 1.0);
    EXPECT_DOUBLE_EQ(u.latticeNu, 1.0 / 6);
    EXPECT_DOUBLE_EQ(Units::fromTau(1, 0.8).tau(), 0.8);
}

TEST(Units, PermeabilityScalesWithSpacingSquared)
{
    const Units u = Units::fromTau(2e-5, 1.0);
    EXPECT_DOUBLE_EQ(u.physPermeability(3.0), 3.0 * 4e-10);
    EXPECT_DOUBLE_EQ(u.latticeLength(1e-4), 5.0);
    EXPECT_DOUBLE_EQ(u.physLength(5.0), 1e-4);
}
