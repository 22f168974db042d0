// The collective operations a parallel run needs (sums, maxima, the stop vote, the halo's
// point-to-point exchange, gathers to rank 0), as plain functions over the world of ranks; with
// one rank each is the identity. Implemented in Parallel.cpp, the one file that includes MPI.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace packfoam::lbm::comm {

int rank();
int size();
/// More than one rank.
inline bool distributed() { return size() > 1; }

/// Sums `v[0..n)` over the ranks, in place, on every rank.
void sum(double* v, std::size_t n);
void sum(std::uint64_t* v, std::size_t n);
inline double sum(double v)
{
    sum(&v, 1);
    return v;
}
inline std::uint64_t sum(std::uint64_t v)
{
    sum(&v, 1);
    return v;
}
/// The largest value over the ranks, on every rank.
double max(double v);
/// True on every rank when `v` is true on some rank.
bool any(bool v);

/// One neighbour's part of an exchange: `sendBytes` from `send` go to `rank`, `recvBytes` from it
/// arrive in `recv`. Every rank lists its neighbours in the same way, so each message has a
/// matching receive.
struct Transfer {
    int rank = 0;
    const void* send = nullptr;
    std::size_t sendBytes = 0;
    void* recv = nullptr;
    std::size_t recvBytes = 0;
    int tag = 0; ///< tells apart two messages between the same two ranks in one exchange
};
/// All transfers at once (non-blocking sends and receives, then a wait for all); a transfer
/// with a null `send` only receives, one with a null `recv` only sends.
void exchange(const std::vector<Transfer>& transfers);

/// Every rank's `mine`, concatenated in rank order, on every rank.
std::vector<std::int64_t> allGather(const std::vector<std::int64_t>& mine);
/// The ranks of this run on this machine (those that share its memory), this one included.
int ranksOnThisMachine();

/// Every rank's `mine`, concatenated in rank order, on rank 0 (empty elsewhere).
std::vector<double> gather(const std::vector<double>& mine);
std::vector<std::int64_t> gather(const std::vector<std::int64_t>& mine);

} // namespace packfoam::lbm::comm
