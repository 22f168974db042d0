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

} // namespace packfoam::lbm
