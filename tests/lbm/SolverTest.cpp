// Tests of lbm/src/Solver.cpp: refused settings, detection of NaN and of a Mach number above
// the limit (an error, never a result), linearity in the force, convergence reporting, and the
// superficial velocity's transverse components (body force, and the sample's with buffers).
#include "packfoam/lbm/Solver.hpp"

#include "packfoam/core/Error.hpp"

#include <gtest/gtest.h>

#include "TestSupport.hpp"

#include <cmath>

using namespace packfoam;
using namespace packfoam::lbm;

namespace {

LatticeGeometry slit(int width)
{
    return LatticeGeometry::empty({1, width, 2}, {true, false, true});
}

SolverSettings quiet()
{
    SolverSettings s;
    s.progress = false;
    return s;
}

} // namespace

TEST(Solver, RefusesTauAtOrBelowHalf)
{
    for (double tau : {0.5, 0.3, -1.0}) {
        SolverSettings s = quiet();
        s.tau = tau;
        const std::string what = test::errorOf<InputError>([&] { solveLatticePermeability(slit(4), s); });
        EXPECT_NE(what.find("tau"), std::string::npos) << "tau " << tau << ": " << what;
    }
}

TEST(Solver, RefusesNonPeriodicFlowAxis)
{
    auto g = LatticeGeometry::empty({4, 4, 4}, {true, true, false});
    EXPECT_THROW(solveLatticePermeability(g, quiet()), InputError);
}

TEST(Solver, MachAboveLimitIsAnError)
{
    SolverSettings s = quiet();
    s.force = 1e-2; // Poiseuille peak u = F w^2 / (8 nu) = 0.2 in a 8-wide slit at tau 1
    s.maxSteps = 4000;
    const std::string what = test::errorOf<NumericalError>([&] { solveLatticePermeability(slit(8), s); });
    EXPECT_NE(what.find("Mach"), std::string::npos) << what;
}

TEST(Solver, DivergenceIsAnError)
{
    SolverSettings s = quiet();
    s.tau = 0.5001;
    s.collision = CollisionModel::Bgk;
    s.force = 5e-3;
    s.maxMach = 1e300; // let it blow up to see the NaN check
    s.maxSteps = 20000;
    auto g = LatticeGeometry::empty({6, 6, 6}, {true, true, true});
    g.solid[g.index(3, 3, 3)] = 1;
    EXPECT_THROW(solveLatticePermeability(g, s), NumericalError);
}

TEST(Solver, PermeabilityIsIndependentOfForceInStokesFlow)
{
    SolverSettings s = quiet();
    s.tolerance = 1e-10;
    s.force = 1e-7;
    const auto a = solveLatticePermeability(slit(6), s);
    s.force = 1e-5;
    const auto b = solveLatticePermeability(slit(6), s);
    ASSERT_TRUE(a.converged);
    ASSERT_TRUE(b.converged);
    EXPECT_NEAR(a.latticePermeability / b.latticePermeability, 1, 1e-8);
    EXPECT_GT(a.mlups, 0);
    EXPECT_GT(b.superficialVelocity, a.superficialVelocity * 50);
}

TEST(Solver, UnconvergedRunSaysSo)
{
    SolverSettings s = quiet();
    s.maxSteps = 20;
    s.checkInterval = 10;
    const auto r = solveLatticePermeability(slit(16), s);
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.steps, 20);
}

TEST(Solver, PressureDriveWithBuffersMeasuresOnTheSampleFaces)
{
    const auto g = LatticeGeometry::empty({1, 6, 16}, {true, false, true}); // a slit 16 long
    SolverSettings s = quiet();
    s.tolerance = 1e-10;
    const double body = solveLatticePermeability(g, s).latticePermeability;
    s.drive = Drive::Pressure;
    s.buffer = 0;
    const auto bare = solveLatticePermeability(g, s);
    EXPECT_EQ(bare.latticePermeability, bare.wholeDomainPermeability); // the imposed drho over L
    EXPECT_GT(bare.latticePermeability / body - 1, 0.03);               // the planes' end layers
    s.buffer = 8;
    s.keepFields = true;
    const auto buffered = solveLatticePermeability(g, s);
    ASSERT_TRUE(buffered.converged);
    EXPECT_NEAR(buffered.latticePermeability / body, 1, 1e-4); // the end layers stay in the buffers
    EXPECT_EQ(buffered.bufferCells, 8);
    EXPECT_DOUBLE_EQ(buffered.planes[0], 0);
    EXPECT_DOUBLE_EQ(buffered.planes[1], 16);
    EXPECT_EQ(buffered.fluidNodes, 6u * 32u);        // the buffers are stepped
    EXPECT_EQ(buffered.density.size(), 6u * 16u);    // the fields are the sample's
    EXPECT_EQ(buffered.velocity.size(), 3u * 6u * 16u);
    EXPECT_GT(buffered.wholeDomainPermeability, buffered.latticePermeability); // with the buffers' end layers
}

TEST(Solver, PressureDriveStartsFromTheSteadyDensityProfile)
{
    // At rest with the steady flow's density drop across the sample, so that the sample feels the
    // drive from the first step. From uniform density the planes' pressure steps would take about
    // 17 steps (10 cells at c_s) to cross the buffers; the sample's gradient after two steps would
    // be near zero. Empty buffers (a sample not periodic along the flow) carry none of the drop;
    // buffers that continue a periodic sample carry their share.
    // Each kernel's node order and precision.
    for (const bool periodic : {false, true})
        for (const auto kernel : {KernelChoice::Aa, KernelChoice::Reference})
            for (const auto precision : {Precision::Double, Precision::Float}) {
                if (kernel == KernelChoice::Reference && precision == Precision::Float) continue; // double only
                const auto g = LatticeGeometry::empty({1, 6, 40}, {true, false, periodic});
                SolverSettings s = quiet();
                s.drive = Drive::Pressure;
                s.buffer = 10;
                s.maxSteps = 2;
                s.checkInterval = 2;
                s.kernel = kernel;
                s.precision = precision;
                const auto r = solveLatticePermeability(g, s);
                // 5 %: the profile's kink at the sample's faces and two steps of flow.
                EXPECT_NEAR(r.pressureGradient / s.force, 1, 0.05)
                    << "periodic " << periodic << ", reference kernel " << (kernel == KernelChoice::Reference)
                    << ", float " << (precision == Precision::Float);
            }
}

TEST(Solver, BufferRangeAndBodyForceRefusal)
{
    const auto g = LatticeGeometry::empty({1, 6, 8}, {true, false, true});
    SolverSettings s = quiet();
    s.drive = Drive::Pressure;
    for (int b : {-1, maxBufferCells + 1}) {
        s.buffer = b;
        EXPECT_THROW(solveLatticePermeability(g, s), InputError) << b;
    }
    s.drive = Drive::BodyForce;
    s.buffer = 2;
    const std::string what = test::errorOf<InputError>([&] { solveLatticePermeability(g, s); });
    EXPECT_NE(what.find("buffer 2"), std::string::npos) << what;
    EXPECT_NE(what.find("drive pressure"), std::string::npos) << what;
}

TEST(Solver, SuperficialVelocityVectorCarriesTheTransverseFlux)
{
    // Slits at 45 degrees in x-y, periodic: driven along x, the flow follows them, (1, -1, 0).
    auto g = LatticeGeometry::empty({16, 16, 2}, {true, true, true});
    for (std::size_t c = 0; c < g.cellCount(); ++c) {
        const auto p = g.coordinates(c);
        g.solid[c] = (p[0] + p[1]) % 8 < 2;
    }
    for (Drive drive : {Drive::BodyForce, Drive::Pressure}) {
        SolverSettings s = quiet();
        s.flowAxis = 0;
        s.drive = drive;
        s.buffer = drive == Drive::Pressure ? 4 : 0; // continuing the periodic sample
        s.tolerance = 1e-10;
        const LatticeSolution r = solveLatticePermeability(g, s);
        ASSERT_TRUE(r.converged) << driveNames.name(drive);
        const auto& u = r.superficialVelocityVector;
        EXPECT_EQ(u[0], r.superficialVelocity) << driveNames.name(drive);
        EXPECT_GT(u[0], 0);
        // Exactly along the slits with the body force; within the buffers' disturbance with the
        // density planes (measured: -0.9996).
        EXPECT_NEAR(u[1] / u[0], -1, drive == Drive::BodyForce ? 1e-8 : 2e-3) << driveNames.name(drive);
        EXPECT_LT(std::abs(u[2] / u[0]), 1e-10) << driveNames.name(drive);
    }
}
