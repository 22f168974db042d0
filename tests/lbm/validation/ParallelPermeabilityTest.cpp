// lbmPermeability on MPI ranks (lbm/src/Parallel.cpp, the slabs and halo of lbm/src/Lattice.cpp,
// the exchange of lbm/src/AaKernel.cpp): `mpirun -np N lbmPermeability -parallel` on 2, 3 and 4
// ranks (oversubscribed) takes the serial run's steps and gives its k to 1e-12 relative, with
// every boundary of lbmDict and both drives; only the order of the sums over ranks differs.
// Also: -parallel outside mpirun, and a restart on another rank count, are refused; an error on
// every rank is said once, one on a single rank ends the run; a run stopped by SIGUSR1 to mpirun
// exits 130 and -restart continues it to the uninterrupted run's steps and k.
#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Json.hpp"
#include "packfoam/core/Packing.hpp"
#include "packfoam/core/Executable.hpp"
#include "packfoam/lbm/Parallel.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "TestSupport.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

extern char** environ;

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
    /// With `limitSeconds`, a run still going after that long is ended (timeout(1): exit code 124).
    int run(int ranks, const std::string& extra = "", int limitSeconds = 0)
    {
        const fs::path log = dir_ / "log";
        std::string cmd = app().string() + " -case " + dir_.string() + extra;
        if (ranks > 0) cmd = "mpirun --oversubscribe -np " + std::to_string(ranks) + " " + app().string() + " -parallel -case " + dir_.string() + extra;
        if (limitSeconds > 0) cmd = "timeout -k 5 " + std::to_string(limitSeconds) + " " + cmd;
        const int rc = std::system((cmd + " > " + log.string() + " 2>&1").c_str());
        log_ = readText(log);
        return rc;
    }
    Json result() const { return readJson(dir_ / "postProcessing/lbmPermeability/permeability.json"); }
    fs::path out() const { return dir_ / "postProcessing/lbmPermeability"; }
    std::string log_;
};

/// How many times `text` occurs in `log`.
std::size_t count(const std::string& log, const std::string& text)
{
    std::size_t n = 0;
    for (std::size_t at = log.find(text); at != std::string::npos; at = log.find(text, at + 1)) ++n;
    return n;
}

/// The processes whose parent is `parent` (Linux /proc).
std::vector<pid_t> childrenOf(pid_t parent)
{
    std::vector<pid_t> children;
    std::error_code ec;
    for (const auto& entry : fs::directory_iterator("/proc", ec)) {
        const std::string name = entry.path().filename().string();
        if (name.find_first_not_of("0123456789") != std::string::npos) continue;
        const std::string stat = readText(entry.path() / "stat"); // pid (comm) state ppid ...
        const std::size_t close = stat.rfind(')');
        if (close == std::string::npos) continue;
        std::istringstream fields(stat.substr(close + 1));
        char state = 0;
        pid_t ppid = 0;
        if (fields >> state >> ppid && ppid == parent) children.push_back(static_cast<pid_t>(std::stol(name)));
    }
    return children;
}

/// Whether process `pid` has a handler for `signal` (the SigCgt mask of /proc/<pid>/status).
bool catches(pid_t pid, int signal)
{
    std::istringstream status(readText(fs::path("/proc") / std::to_string(pid) / "status"));
    for (std::string line; std::getline(status, line);)
        if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (signal - 1)) & 1u;
    return false;
}

/// A stop and restart case: long enough (about 1000 steps) that a stop requested while it sets up
/// lands at its first check, well before it converges.
class ParallelStop : public ParallelCase {
protected:
    void SetUp() override
    {
        ParallelCase::SetUp();
        if (IsSkipped()) return;
        writeTextFile(dir_ / "system/lbmDict",
                      "packing \"constant/packing.csv\"; resolution 24; precision double; tolerance 1e-8; maxSteps 20000;\n"
                      "checkInterval 50; writeFields false; conduction false; sides wall; boundary cli; drive pressure;\n");
    }
    /// Runs the case on `ranks` ranks with `extra` options and stops it as a user would, with
    /// SIGUSR1 to mpirun (which forwards it to every rank), as soon as every rank has installed
    /// its stop handler; mpirun's exit code, the log in log_.
    int runAndStop(int ranks, const std::string& extra = "")
    {
        const fs::path log = dir_ / "log";
        const std::string cmd = "exec mpirun --oversubscribe -np " + std::to_string(ranks) + " " + app().string() +
                                " -parallel -case " + dir_.string() + extra + " > " + log.string() + " 2>&1";
        const char* argv[] = {"/bin/sh", "-c", cmd.c_str(), nullptr};
        pid_t mpirun = 0;
        if (posix_spawn(&mpirun, "/bin/sh", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) return -1;
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        bool signalled = false;
        int status = 0;
        while (waitpid(mpirun, &status, WNOHANG) == 0) {
            if (std::chrono::steady_clock::now() > deadline) {
                ::kill(mpirun, SIGKILL);
                waitpid(mpirun, &status, 0);
                ADD_FAILURE() << "the stopped run did not end within 60 s";
                break;
            }
            if (!signalled) {
                const std::vector<pid_t> children = childrenOf(mpirun);
                const bool ready = children.size() == static_cast<std::size_t>(ranks) &&
                                   std::all_of(children.begin(), children.end(), [](pid_t p) { return catches(p, SIGUSR1); });
                if (ready) signalled = ::kill(mpirun, SIGUSR1) == 0;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(5));
        }
        log_ = readText(log);
        EXPECT_TRUE(signalled) << "the ranks never installed their SIGUSR1 handler:\n" << log_;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    fs::path checkpoint(int rank, int ranks) const
    {
        return out() / ("checkpoint-rank" + std::to_string(rank) + "-of-" + std::to_string(ranks) + ".bin");
    }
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

TEST_F(ParallelCase, AnErrorOnEveryRankIsSaidOnceWithTheSerialExitCode)
{
    // A bad lbmDict value: every rank reads it and fails at the same point; rank 0 alone says so
    // and the run exits as the serial program does, without an MPI_Abort.
    writeTextFile(dir_ / "system/lbmDict", "packing \"constant/packing.csv\"; resolution 8; boundary nearest;\n");
    const int serial = run(0);
    ASSERT_TRUE(WIFEXITED(serial));
    EXPECT_EQ(WEXITSTATUS(serial), 1);
    const int parallel = run(3);
    ASSERT_TRUE(WIFEXITED(parallel));
    EXPECT_EQ(WEXITSTATUS(parallel), WEXITSTATUS(serial)) << log_;
    EXPECT_EQ(count(log_, "Error: "), 1u) << log_;
    EXPECT_THAT(log_, HasSubstr("boundary 'nearest' is not allowed"));
    EXPECT_THAT(log_, ::testing::Not(HasSubstr("MPI_ABORT")));
    EXPECT_THAT(log_, ::testing::Not(HasSubstr(" of 3: ")));
}

TEST_F(ParallelStop, AFailureOnOneRankEndsTheRun)
{
    // A genuine failure of one rank: its checkpoint was cut short (a full disk, a copy broken
    // off), the other rank's is sound, so rank 0 goes on into the run's collectives while rank 1
    // fails reading. Without the abort rank 0 would wait for it for ever.
    ASSERT_EQ(runAndStop(2), 130) << log_;
    const fs::path broken = checkpoint(1, 2);
    ASSERT_TRUE(fs::exists(broken));
    fs::resize_file(broken, fs::file_size(broken) / 2);
    const auto start = std::chrono::steady_clock::now();
    const int rc = run(2, " -restart", 40);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(WIFEXITED(rc)) << log_;
    EXPECT_NE(WEXITSTATUS(rc), 0) << log_;
    EXPECT_NE(WEXITSTATUS(rc), 124) << "the ranks were still waiting after 40 s:\n" << log_;
    EXPECT_LT(seconds, lbm::failureAgreementSeconds + 25) << log_;
    EXPECT_THAT(log_, HasSubstr("rank 1 of 2: Error: " + broken.string() + ": checkpoint cut short")) << log_;
}

TEST_F(ParallelStop, AStoppedRunRestartsOnItsRanksToTheUninterruptedResult)
{
    ASSERT_EQ(run(2), 0) << log_;
    const Json whole = result();
    ASSERT_TRUE(whole["converged"].get<bool>()) << log_;
    const long steps = whole["steps"].get<long>();
    const double k = whole["permeability"].get<double>();
    fs::remove_all(out());

    // Stopped: the exit code of a stopped serial run, each rank's checkpoint, a result marked
    // not converged.
    ASSERT_EQ(runAndStop(2), 130) << log_;
    for (int r = 0; r < 2; ++r) EXPECT_TRUE(fs::exists(checkpoint(r, 2))) << r;
    const Json first = result();
    EXPECT_FALSE(first["converged"].get<bool>());
    EXPECT_TRUE(first["interrupted"].get<bool>());
    const long firstStop = first["steps"].get<long>();
    ASSERT_LT(firstStop, steps);

    // Restarted and stopped again, later; then the ranks' checkpoints of the two stops mixed
    // (what a rank killed while writing leaves) are refused, naming the steps.
    const fs::path earlier = dir_ / "rank1-first-stop.bin";
    fs::copy_file(checkpoint(1, 2), earlier);
    ASSERT_EQ(runAndStop(2, " -restart"), 130) << log_;
    EXPECT_THAT(log_, HasSubstr("at step " + std::to_string(firstStop)));
    const long secondStop = result()["steps"].get<long>();
    ASSERT_GT(secondStop, firstStop);
    ASSERT_LT(secondStop, steps);
    const fs::path later = dir_ / "rank1-second-stop.bin";
    fs::copy_file(checkpoint(1, 2), later);
    fs::copy_file(earlier, checkpoint(1, 2), fs::copy_options::overwrite_existing);
    EXPECT_NE(run(2, " -restart"), 0);
    EXPECT_EQ(count(log_, "Error: "), 1u) << log_;
    EXPECT_THAT(log_, HasSubstr("written at different steps (" + std::to_string(firstStop) + " to " +
                                std::to_string(secondStop) + ")"));
    fs::copy_file(later, checkpoint(1, 2), fs::copy_options::overwrite_existing);

    // Continued to convergence: the uninterrupted run's steps and k, the checkpoints gone.
    ASSERT_EQ(run(2, " -restart"), 0) << log_;
    EXPECT_THAT(log_, HasSubstr("at step " + std::to_string(secondStop)));
    const Json continued = result();
    EXPECT_TRUE(continued["converged"].get<bool>());
    EXPECT_EQ(continued["steps"].get<long>(), steps);
    EXPECT_NEAR(continued["permeability"].get<double>() / k, 1.0, 1e-12);
    for (int r = 0; r < 2; ++r) EXPECT_FALSE(fs::exists(checkpoint(r, 2))) << r;
}
