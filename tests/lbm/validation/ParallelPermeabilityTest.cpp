// lbmPermeability on MPI ranks (lbm/src/Parallel.cpp, the slabs and halo of lbm/src/Lattice.cpp,
// the exchange of lbm/src/AaKernel.cpp): `mpirun -np N lbmPermeability -parallel` on 2, 3 and 4
// ranks (oversubscribed) takes the serial run's steps and gives its k to 1e-12 relative, with
// every boundary of lbmDict and both drives; only the order of the sums over ranks differs.
// The conduction solve on the same ranks (lbm/src/Conduction.cpp) gives the serial formation
// factor, periodic along the flow and between Dirichlet planes. Also: -parallel outside mpirun,
// and a restart on another rank count, are refused.
#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Json.hpp"
#include "packfoam/core/Packing.hpp"
#include "packfoam/core/VoxelImage.hpp"
#include "packfoam/core/Voxeliser.hpp"
#include "packfoam/core/Executable.hpp"
#include "packfoam/lbm/Parallel.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "TestSupport.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <tuple>

using namespace packfoam;
namespace fs = std::filesystem;
using ::testing::HasSubstr;

namespace {

std::string readText(const fs::path& file)
{
    std::ifstream in(file);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// Three spheres of different radii, off-centre, in a 1 mm cube: no symmetry that would hide a
/// population sent to the wrong rank or node.
Packing threeSpheres()
{
    Packing p;
    p.box.length = {1e-3, 1e-3, 1e-3};
    p.box.periodic = {true, true, true};
    p.spheres.push_back({{0.3e-3, 0.35e-3, 0.2e-3}, 0.22e-3});
    p.spheres.push_back({{0.72e-3, 0.6e-3, 0.55e-3}, 0.27e-3});
    p.spheres.push_back({{0.25e-3, 0.8e-3, 0.9e-3}, 0.18e-3}); // cut by the periodic faces
    return p;
}

class ParallelCase : public test::CaseFolderTest {
protected:
    void SetUp() override
    {
        test::CaseFolderTest::SetUp();
        if (!lbm::parallelBuilt()) GTEST_SKIP() << "lbmPermeability is built without MPI";
        if (!findExecutable("mpirun")) GTEST_SKIP() << "mpirun is not on PATH (apt-get install openmpi-bin)";
        if (!fs::exists(app())) GTEST_SKIP() << "lbmPermeability is not built; build that target";
        // As root OpenMPI refuses to start without these; oversubscribed ranks should yield.
        ::setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
        ::setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
        ::setenv("OMPI_MCA_mpi_yield_when_idle", "1", 1);
        ::setenv("OMP_NUM_THREADS", "1", 1);
        writePackingCsv(dir_ / "constant/packing.csv", threeSpheres());
    }
    static fs::path app() { return fs::path(PACKFOAM_BIN_DIR) / "lbmPermeability"; }
    /// Runs the app on `ranks` ranks (0: without mpirun and -parallel); its exit code, the log in log_.
    int run(int ranks, const std::string& extra = "")
    {
        const fs::path log = dir_ / "log";
        std::string cmd = app().string() + " -case " + dir_.string() + extra;
        if (ranks > 0) cmd = "mpirun --oversubscribe -np " + std::to_string(ranks) + " " + app().string() + " -parallel -case " + dir_.string() + extra;
        const int rc = std::system((cmd + " > " + log.string() + " 2>&1").c_str());
        log_ = readText(log);
        return rc;
    }
    Json result() const { return readJson(dir_ / "postProcessing/lbmPermeability/permeability.json"); }
    std::string log_;
};

using Setup = std::tuple<std::string, std::string>; // boundary, drive

class ParallelEquality : public ParallelCase, public ::testing::WithParamInterface<Setup> {};

} // namespace

TEST_P(ParallelEquality, RanksGiveTheSerialStepsAndPermeability)
{
    const auto& [boundary, drive] = GetParam();
    // The pressure drive along z with its buffers: the slabs cut the flow, the density planes
    // sit on the first and last rank. The body force along x with walls: the slabs (along z)
    // cut across the flow and the side walls.
    const std::string flow = drive == "pressure" ? "z" : "x";
    writeTextFile(dir_ / "system/lbmDict",
                  "packing \"constant/packing.csv\"; resolution 14; precision double; tolerance 1e-7; maxSteps 6000;\n"
                  "checkInterval 50; writeFields true; conduction false; sides wall; boundary " + boundary +
                      "; drive " + drive + "; flowDirection " + flow + ";\n");
    ASSERT_EQ(run(0), 0) << log_;
    const Json serial = result();
    ASSERT_TRUE(serial["converged"].get<bool>()) << log_;
    const double k = serial["permeability"].get<double>();
    ASSERT_GT(k, 0);
    const auto vti = readText(dir_ / "postProcessing/lbmPermeability/fields.vti");
    for (int ranks : {1, 2, 3, 4}) {
        SCOPED_TRACE(std::to_string(ranks) + " ranks");
        fs::remove(dir_ / "postProcessing/lbmPermeability/permeability.json");
        ASSERT_EQ(run(ranks), 0) << log_;
        const Json parallel = result();
        EXPECT_EQ(parallel["steps"].get<long>(), serial["steps"].get<long>());
        EXPECT_NEAR(parallel["permeability"].get<double>() / k, 1.0, 1e-12);
        EXPECT_NEAR(parallel["tortuosity"].get<double>() / serial["tortuosity"].get<double>(), 1.0, 1e-12);
        EXPECT_EQ(parallel["ranks"].get<int>(), ranks);
        ASSERT_EQ(parallel["memoryPerRank"].size(), static_cast<std::size_t>(ranks));
        std::uint64_t nodes = 0;
        for (const Json& r : parallel["memoryPerRank"]) nodes += r["fluidNodes"].get<std::uint64_t>();
        EXPECT_EQ(nodes, serial["fluidNodes"].get<std::uint64_t>());
        // The fields, gathered on rank 0 in cell order: the serial ones but for the last bits (a
        // field out of order would differ in most of its bytes).
        const auto parallelVti = readText(dir_ / "postProcessing/lbmPermeability/fields.vti");
        ASSERT_EQ(parallelVti.size(), vti.size());
        std::size_t differing = 0;
        for (std::size_t i = 0; i < vti.size(); ++i) differing += parallelVti[i] != vti[i];
        EXPECT_LT(differing, vti.size() / 4);
        // One voice: rank 0 alone prints the result line.
        std::size_t lines = 0;
        for (std::size_t at = log_.find("permeability "); at != std::string::npos; at = log_.find("permeability ", at + 1))
            if (at == 0 || log_[at - 1] == '\n') ++lines;
        EXPECT_EQ(lines, 1u) << log_;
    }
}

INSTANTIATE_TEST_SUITE_P(EveryBoundaryAndDrive, ParallelEquality,
                         ::testing::Combine(::testing::Values("cli", "bouzidi", "halfway"),
                                            ::testing::Values("pressure", "bodyForce")),
                         [](const auto& info) { return std::get<0>(info.param) + "_" + std::get<1>(info.param); });

class ParallelConduction : public ParallelCase, public ::testing::WithParamInterface<std::string> {};

TEST_P(ParallelConduction, RanksGiveTheSerialFormationFactor)
{
    // Along z, the axis the slabs are cut along, so that the current crosses every rank border:
    // the body force's periodic potential with its jump across the wrap (between the last rank and
    // the first), with side walls; the pressure drive without buffers, its Dirichlet planes on the
    // first and the last rank, with periodic sides. The flow's own tolerance is loose: F does not
    // depend on it.
    const std::string drive = GetParam();
    writeTextFile(dir_ / "system/lbmDict",
                  "packing \"constant/packing.csv\"; resolution 20; precision double; tolerance 1e-3; checkInterval 20;\n"
                  "writeFields false; conduction true; flowDirection z; drive " + drive +
                      (drive == "pressure" ? "; buffer 0; sides periodic;\n" : "; sides wall;\n"));
    ASSERT_EQ(run(0), 0) << log_;
    const Json serial = result();
    ASSERT_TRUE(serial["conductionConverged"].get<bool>()) << log_;
    const double f = serial["formationFactor"].get<double>();
    const long iterations = serial["conductionIterations"].get<long>();
    ASSERT_GT(f, 1);
    for (int ranks : {2, 3, 4}) {
        SCOPED_TRACE(std::to_string(ranks) + " ranks");
        fs::remove(dir_ / "postProcessing/lbmPermeability/permeability.json");
        ASSERT_EQ(run(ranks), 0) << log_;
        const Json parallel = result();
        std::cout << drive << ", " << ranks << " ranks: F " << std::setprecision(15) << parallel["formationFactor"].get<double>()
                  << " (serial " << f << "), " << parallel["conductionIterations"].get<long>() << " iterations (serial "
                  << iterations << ")\n";
        EXPECT_TRUE(parallel["conductionConverged"].get<bool>());
        // Only the order of the dot products' sums over the ranks differs, which moves the
        // iterates in their last bits; both runs stop below the same residual (1e-8), where F is
        // settled to about 1e-10 (docs/lbm.md), and may cross it an iteration apart.
        EXPECT_NEAR(parallel["formationFactor"].get<double>() / f, 1.0, 1e-9);
        EXPECT_NEAR(parallel["archieExponent"].get<double>() / serial["archieExponent"].get<double>(), 1.0, 1e-9);
        EXPECT_LE(std::abs(parallel["conductionIterations"].get<long>() - iterations), 2);
        EXPECT_THAT(log_, HasSubstr("formation factor")) << log_;
    }
}

INSTANTIATE_TEST_SUITE_P(PeriodicAndWalledFlow, ParallelConduction, ::testing::Values("bodyForce", "pressure"));

TEST_F(ParallelCase, RefusesParallelOutsideMpirun)
{
    writeTextFile(dir_ / "system/lbmDict", "packing \"constant/packing.csv\"; resolution 8;\n");
    ::unsetenv("OMPI_COMM_WORLD_SIZE");
    EXPECT_NE(run(0, " -parallel"), 0);
    EXPECT_THAT(log_, HasSubstr("-parallel needs mpirun"));
}

TEST_F(ParallelCase, RefusesARestartOnAnotherRankCount)
{
    writeTextFile(dir_ / "system/lbmDict", "packing \"constant/packing.csv\"; resolution 8; writeFields false;\n");
    // What a run stopped on 3 ranks leaves (the contents are not read: the count is refused first).
    for (int r = 0; r < 3; ++r)
        writeTextFile(dir_ / ("postProcessing/lbmPermeability/checkpoint-rank" + std::to_string(r) + "-of-3.bin"), "x");
    EXPECT_NE(run(2, " -restart"), 0);
    EXPECT_THAT(log_, HasSubstr("no checkpoint for 2 ranks; the run was stopped on 3 ranks"));
    EXPECT_NE(run(0, " -restart"), 0);
    EXPECT_THAT(log_, HasSubstr("no checkpoint for 1 rank; the run was stopped on 3 ranks"));
}

TEST_F(ParallelCase, AnUnstableRunStopsEveryRankWithOneError)
{
    // A force far outside the Stokes regime: the Mach guard, voted over the ranks, stops all of
    // them at the same check; rank 0 alone says why, and nothing is written.
    writeTextFile(dir_ / "system/lbmDict", "packing \"constant/packing.csv\"; resolution 12; drive bodyForce; sides periodic;\n"
                                           "latticeForce 0.01; checkInterval 20; conduction false;\n");
    EXPECT_NE(run(3), 0);
    std::size_t errors = 0;
    for (std::size_t at = log_.find("Error: "); at != std::string::npos; at = log_.find("Error: ", at + 1)) ++errors;
    EXPECT_EQ(errors, 1u) << log_;
    EXPECT_THAT(log_, HasSubstr("the flow left the Stokes regime"));
    EXPECT_FALSE(fs::exists(dir_ / "postProcessing/lbmPermeability/permeability.json"));
}

namespace {

/// A 16^3 image (1 solid) whose pore clusters cross the slabs every way they can: a channel
/// loop that percolates along x only through the periodic faces of x and of z (the slabs' own
/// axis), with a dead end; a cavity through several slabs; a ring closed around y. Without
/// `loop` the channel's way back is cut and nothing percolates.
VoxelGrid crossingClusters(bool loop)
{
    VoxelGrid g;
    g.cells = {16, 16, 16};
    g.spacing = 1e-5;
    g.solid.assign(g.cellCount(), 1);
    const auto open = [&](std::array<int, 2> x, std::array<int, 2> y, std::array<int, 2> z) {
        for (int k = z[0]; k <= z[1]; ++k)
            for (int j = y[0]; j <= y[1]; ++j)
                for (int i = x[0]; i <= x[1]; ++i) g.solid[g.index(i, j, k)] = 0;
    };
    open({0, 8}, {2, 3}, {0, 1});    // along x, low
    open({7, 8}, {2, 3}, {0, 13});   // up
    open({7, 15}, {2, 3}, {12, 13}); // along x, high
    if (loop) open({14, 15}, {2, 3}, {12, 15}); // up to z = 15, on through z = 0 and x = 0
    open({14, 15}, {2, 3}, {0, 1});
    open({10, 11}, {4, 6}, {12, 13}); // a dead end of the loop
    open({3, 5}, {7, 10}, {4, 11});   // a cavity
    open({11, 12}, {0, 15}, {6, 7});  // a ring around y
    return g;
}

} // namespace

TEST_F(ParallelCase, PoreClustersJoinedAcrossSlabsAreTheSerialOnes)
{
    // The clusters are labelled per slab and joined over the ranks (with their periods along a
    // periodic flow): the isolated ones are made solid alike, so the steps and k are the
    // serial run's, and the porosities and cluster counts equal them exactly.
    for (const std::string drive : {"bodyForce", "pressure"}) {
        SCOPED_TRACE(drive);
        writeMetaImage(dir_ / "constant/voxels.mhd", crossingClusters(true));
        writeTextFile(dir_ / "system/lbmDict", "image \"constant/voxels.mhd\"; precision double; tolerance 1e-7; "
                                               "maxSteps 20000; sides periodic; boundary halfway; conduction false; "
                                               "writeFields false; flowDirection x; drive " + drive + ";\n");
        ASSERT_EQ(run(0), 0) << log_;
        const Json serial = result();
        ASSERT_TRUE(serial["converged"].get<bool>()) << log_;
        EXPECT_EQ(serial["clusters"].get<int>(), 3);
        EXPECT_EQ(serial["percolatingClusters"].get<int>(), 1);
        EXPECT_GT(serial["isolatedPorosity"].get<double>(), 0);
        for (int ranks : {2, 3, 4}) {
            SCOPED_TRACE(std::to_string(ranks) + " ranks");
            fs::remove(dir_ / "postProcessing/lbmPermeability/permeability.json");
            ASSERT_EQ(run(ranks), 0) << log_;
            const Json parallel = result();
            EXPECT_EQ(parallel["steps"].get<long>(), serial["steps"].get<long>());
            EXPECT_NEAR(parallel["permeability"].get<double>() / serial["permeability"].get<double>(), 1.0, 1e-12);
            for (const char* key : {"porosity", "connectedPorosity", "isolatedPorosity"})
                EXPECT_EQ(parallel[key].get<double>(), serial[key].get<double>()) << key;
            for (const char* key : {"clusters", "percolatingClusters", "fluidNodes"})
                EXPECT_EQ(parallel[key].get<long>(), serial[key].get<long>()) << key;
        }
    }
    // The loop cut: no cluster joins its own image along x (it still joins the planes x = 0 and
    // 15, so the body force's periodic flow is the one to judge), on any number of ranks.
    writeMetaImage(dir_ / "constant/voxels.mhd", crossingClusters(false));
    writeTextFile(dir_ / "system/lbmDict", "image \"constant/voxels.mhd\"; sides periodic; conduction false; "
                                           "writeFields false; flowDirection x; drive bodyForce;\n");
    ASSERT_EQ(run(0), 0) << log_;
    const Json serial = result();
    EXPECT_EQ(serial["permeability"].get<double>(), 0.0);
    for (int ranks : {2, 4}) {
        SCOPED_TRACE(std::to_string(ranks) + " ranks");
        fs::remove(dir_ / "postProcessing/lbmPermeability/permeability.json");
        ASSERT_EQ(run(ranks), 0) << log_;
        const Json parallel = result();
        EXPECT_EQ(parallel["permeability"].get<double>(), 0.0);
        EXPECT_EQ(parallel["note"].get<std::string>(), serial["note"].get<std::string>());
        EXPECT_EQ(parallel["clusters"].get<long>(), serial["clusters"].get<long>());
    }
}
