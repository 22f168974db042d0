// The ranks of a parallel lbmPermeability run (mpirun -np N lbmPermeability -parallel): MPI is
// started and ended here, and only lbm/src/Parallel.cpp includes its header, so that nothing
// else depends on it. Without -parallel (or in a build without MPI) there is one rank.
#pragma once

namespace packfoam::lbm {

/// Starts MPI for the lifetime of the object when `parallel` (lbmPermeability -parallel) and
/// ends it on destruction; with `parallel` false nothing is started and the run is serial.
/// Throws InputError for -parallel outside mpirun or in a build without MPI.
class ParallelRun {
public:
    explicit ParallelRun(bool parallel);
    ~ParallelRun();
    ParallelRun(const ParallelRun&) = delete;
    ParallelRun& operator=(const ParallelRun&) = delete;

private:
    bool started_ = false;
};

/// This process's rank, 0 in a serial run.
int worldRank();
/// The number of ranks, 1 in a serial run.
int worldSize();
/// Whether this build can run in parallel (it found MPI).
bool parallelBuilt();

/// How long a rank that failed waits in everyRankFailed for the others [s]. An error every rank
/// raises together (a bad lbmDict key, the voted NaN or Mach stop) is raised by all of them
/// between the same two collectives, so they arrive within the scheduler's jitter (milliseconds,
/// oversubscribed too); five seconds are that many times over, and still end a run that one
/// rank's failure would otherwise leave waiting for ever soon after the message.
inline constexpr double failureAgreementSeconds = 5;

/// Called on a rank an exception escaped: whether every rank has failed too, i.e. all reached
/// this call within failureAgreementSeconds (a non-blocking barrier on a communicator of its
/// own). Then the error is the run's: rank 0 reports it and every rank exits as a serial run
/// would. If not, the others wait in a collective this rank will never join, and the caller
/// ends them with abortAllRanks. True on one rank.
bool everyRankFailed();

/// Ends every rank of the run at once with exit code `code` (MPI_Abort on the world; mpirun then
/// kills the other ranks and exits with `code`). On one rank: std::exit(code).
[[noreturn]] void abortAllRanks(int code);

} // namespace packfoam::lbm
