// Ctrl-C during a run: the first SIGINT asks the run to stop at its next check (it then writes a
// checkpoint), a second ends the process at once. In a parallel run SIGTERM and SIGUSR1 do the
// same: mpirun (OpenMPI 4) turns a Ctrl-C into SIGTERM to the ranks, followed by SIGKILL
// odls_base_sigkill_timeout (1 s) later, and forwards SIGUSR1 as it is, with no SIGKILL after it
// (docs/lbm.md, "Parallel runs").
#pragma once

namespace packfoam::lbm {

/// Installs the SIGINT handler for the lifetime of a run, clears any earlier stop request, and
/// restores the previous handler.
class InterruptGuard {
public:
    InterruptGuard();
    InterruptGuard(const InterruptGuard&) = delete;
    InterruptGuard& operator=(const InterruptGuard&) = delete;
    ~InterruptGuard();

private:
    void (*previous_)(int);
    void (*previousTerm_)(int) = nullptr;
    void (*previousUsr1_)(int) = nullptr;
};

/// Whether SIGINT or requestStop() asked the run to stop.
bool stopWasRequested();

} // namespace packfoam::lbm
