// MPI behind ParallelRun (Parallel.hpp), the end of a run after an error (everyRankFailed,
// abortAllRanks) and the collectives of Communicator.hpp: the only file that includes mpi.h.
// Built without MPI (PACKFOAM_HAVE_MPI unset), every operation is that of one rank and
// -parallel is refused.
#include "packfoam/lbm/Parallel.hpp"

#include "Communicator.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#if defined(PACKFOAM_HAVE_MPI)
#include <mpi.h>
#endif

namespace packfoam::lbm {

namespace {

int worldRank_ = 0;
int worldSize_ = 1;
#if defined(PACKFOAM_HAVE_MPI)
/// A copy of the world for everyRankFailed alone, so that its barrier can never match a
/// collective of the run that some rank is still waiting in.
MPI_Comm failureComm_ = MPI_COMM_NULL;
#endif

/// Whether a launcher (mpirun, mpiexec, srun) started this process: OpenMPI, PMIx and MPICH
/// (Hydra, Slurm's PMI) each set one of these in every rank's environment.
bool launchedByMpirun()
{
    for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"})
        if (std::getenv(name)) return true;
    return false;
}

} // namespace

bool parallelBuilt()
{
#if defined(PACKFOAM_HAVE_MPI)
    return true;
#else
    return false;
#endif
}

ParallelRun::ParallelRun(bool parallel)
{
    if (!parallel) {
        const char* ranks = std::getenv("OMPI_COMM_WORLD_SIZE");
        if (ranks && std::atoi(ranks) > 1)
            warning("started by mpirun on " + std::string(ranks) + " ranks without -parallel: each rank runs the whole case "
                    "and writes the same files; add -parallel to share the lattice among them.");
        return;
    }
#if defined(PACKFOAM_HAVE_MPI)
    if (!launchedByMpirun())
        throw InputError("-parallel needs mpirun: start the ranks with 'mpirun -np N lbmPermeability -parallel -case DIR' "
                         "(OpenMP's threads are set per rank with OMP_NUM_THREADS); without -parallel lbmPermeability "
                         "runs on one process.");
    int provided = 0;
    // Only the main thread calls MPI; the kernels' OpenMP threads never do.
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    started_ = true;
    MPI_Comm_rank(MPI_COMM_WORLD, &worldRank_);
    MPI_Comm_size(MPI_COMM_WORLD, &worldSize_);
    MPI_Comm_dup(MPI_COMM_WORLD, &failureComm_);
#else
    throw InputError("-parallel: this lbmPermeability was built without MPI (CMake found no MPI, or PACKFOAM_MPI is OFF); "
                     "install libopenmpi-dev (etc/packages) and rebuild, or run without -parallel.");
#endif
}

ParallelRun::~ParallelRun()
{
#if defined(PACKFOAM_HAVE_MPI)
    if (started_) {
        MPI_Comm_free(&failureComm_);
        MPI_Finalize();
    }
#endif
    worldRank_ = 0;
    worldSize_ = 1;
}

int worldRank() { return worldRank_; }
int worldSize() { return worldSize_; }

bool everyRankFailed()
{
#if defined(PACKFOAM_HAVE_MPI)
    if (worldSize_ == 1) return true;
    MPI_Request request = MPI_REQUEST_NULL;
    MPI_Ibarrier(failureComm_, &request);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(failureAgreementSeconds);
    for (;;) {
        int arrived = 0;
        MPI_Test(&request, &arrived, MPI_STATUS_IGNORE);
        if (arrived) return true;
        // Left pending: the caller aborts.
        if (std::chrono::steady_clock::now() > deadline) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
#else
    return true;
#endif
}

void abortAllRanks(int code)
{
#if defined(PACKFOAM_HAVE_MPI)
    if (worldSize_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
    std::exit(code);
}

namespace comm {

int rank() { return worldRank_; }
int size() { return worldSize_; }

#if defined(PACKFOAM_HAVE_MPI)

void sum(double* v, std::size_t n)
{
    if (worldSize_ > 1) MPI_Allreduce(MPI_IN_PLACE, v, static_cast<int>(n), MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
}

void sum(std::uint64_t* v, std::size_t n)
{
    if (worldSize_ > 1) MPI_Allreduce(MPI_IN_PLACE, v, static_cast<int>(n), MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
}

double max(double v)
{
    if (worldSize_ > 1) MPI_Allreduce(MPI_IN_PLACE, &v, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return v;
}

bool any(bool v)
{
    int flag = v ? 1 : 0;
    if (worldSize_ > 1) MPI_Allreduce(MPI_IN_PLACE, &flag, 1, MPI_INT, MPI_LOR, MPI_COMM_WORLD);
    return flag != 0;
}

void exchange(const std::vector<Transfer>& transfers)
{
    if (worldSize_ == 1 || transfers.empty()) return;
    std::vector<MPI_Request> requests;
    requests.reserve(2 * transfers.size());
    constexpr int tag = 17;
    for (const Transfer& t : transfers) {
        if (!t.recv) continue;
        requests.emplace_back();
        MPI_Irecv(t.recv, static_cast<int>(t.recvBytes), MPI_BYTE, t.rank, tag + t.tag, MPI_COMM_WORLD, &requests.back());
    }
    for (const Transfer& t : transfers) {
        if (!t.send) continue;
        requests.emplace_back();
        MPI_Isend(t.send, static_cast<int>(t.sendBytes), MPI_BYTE, t.rank, tag + t.tag, MPI_COMM_WORLD, &requests.back());
    }
    MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
}

namespace {

template <class T>
std::vector<T> gatherAs(const std::vector<T>& mine, MPI_Datatype type)
{
    if (worldSize_ == 1) return mine;
    const int count = static_cast<int>(mine.size());
    std::vector<int> counts(static_cast<std::size_t>(worldSize_)), offsets(static_cast<std::size_t>(worldSize_), 0);
    MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::vector<T> all;
    if (worldRank_ == 0) {
        for (std::size_t r = 1; r < counts.size(); ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
        all.resize(static_cast<std::size_t>(offsets.back() + counts.back()));
    }
    MPI_Gatherv(mine.data(), count, type, all.data(), counts.data(), offsets.data(), type, 0, MPI_COMM_WORLD);
    return all;
}

} // namespace

std::vector<std::int64_t> allGather(const std::vector<std::int64_t>& mine)
{
    if (worldSize_ == 1) return mine;
    const int count = static_cast<int>(mine.size());
    std::vector<int> counts(static_cast<std::size_t>(worldSize_)), offsets(static_cast<std::size_t>(worldSize_), 0);
    MPI_Allgather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, MPI_COMM_WORLD);
    for (std::size_t r = 1; r < counts.size(); ++r) offsets[r] = offsets[r - 1] + counts[r - 1];
    std::vector<std::int64_t> all(static_cast<std::size_t>(offsets.back() + counts.back()));
    MPI_Allgatherv(mine.data(), count, MPI_INT64_T, all.data(), counts.data(), offsets.data(), MPI_INT64_T, MPI_COMM_WORLD);
    return all;
}

int ranksOnThisMachine()
{
    if (worldSize_ == 1) return 1;
    MPI_Comm machine = MPI_COMM_NULL;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, worldRank_, MPI_INFO_NULL, &machine);
    int ranks = 1;
    MPI_Comm_size(machine, &ranks);
    MPI_Comm_free(&machine);
    return ranks;
}

std::vector<double> gather(const std::vector<double>& mine) { return gatherAs(mine, MPI_DOUBLE); }
std::vector<std::int64_t> gather(const std::vector<std::int64_t>& mine) { return gatherAs(mine, MPI_INT64_T); }

#else

void sum(double*, std::size_t) {}
void sum(std::uint64_t*, std::size_t) {}
double max(double v) { return v; }
bool any(bool v) { return v; }
void exchange(const std::vector<Transfer>&) {}
std::vector<std::int64_t> allGather(const std::vector<std::int64_t>& mine) { return mine; }
int ranksOnThisMachine() { return 1; }
std::vector<double> gather(const std::vector<double>& mine) { return mine; }
std::vector<std::int64_t> gather(const std::vector<std::int64_t>& mine) { return mine; }

#endif

} // namespace comm

} // namespace packfoam::lbm
