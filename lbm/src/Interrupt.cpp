// SIGINT (and in a parallel run SIGTERM and SIGUSR1) during a run: a flag the run polls at every check.
#include "Interrupt.hpp"

#include "Communicator.hpp"
#include "packfoam/lbm/Permeability.hpp"

#include <atomic>
#include <csignal>

namespace packfoam::lbm {

namespace {

std::atomic<bool> stopFlag{false};

extern "C" void onInterrupt(int)
{
    stopFlag.store(true);
    std::signal(SIGINT, SIG_DFL); // a second Ctrl-C ends the process at once
    std::signal(SIGTERM, SIG_DFL);
    std::signal(SIGUSR1, SIG_DFL);
}

} // namespace

InterruptGuard::InterruptGuard()
{
    stopFlag.store(false);
    previous_ = std::signal(SIGINT, onInterrupt);
    if (comm::distributed()) {
        previousTerm_ = std::signal(SIGTERM, onInterrupt);
        previousUsr1_ = std::signal(SIGUSR1, onInterrupt);
    }
}

InterruptGuard::~InterruptGuard()
{
    std::signal(SIGINT, previous_ == SIG_ERR ? SIG_DFL : previous_);
    if (previousTerm_) std::signal(SIGTERM, previousTerm_ == SIG_ERR ? SIG_DFL : previousTerm_);
    if (previousUsr1_) std::signal(SIGUSR1, previousUsr1_ == SIG_ERR ? SIG_DFL : previousUsr1_);
}

bool stopWasRequested() { return stopFlag.load(); }

void requestStop() { stopFlag.store(true); }

} // namespace packfoam::lbm
