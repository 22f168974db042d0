// The fast kernel: fluid nodes only, the AA pattern in place (Bailey et al. 2009) on one
// structure-of-arrays buffer with padded strides, OpenMP, and populations stored as f_i - w_i
// so that float keeps its digits at Stokes-flow forcing (Lehmann et al. 2022, FluidX3D); the
// collision is the policy it is instantiated with (Collision.hpp). Its parts, in lbm/src/aa/:
// the buffer (AlignedBuffer.hpp), the odd half-step's vector moves (MovePlan.hpp, on the
// AVX-512 wrappers of Zmm.hpp), the interpolated links closed inside each node's collision
// (LinkTables.hpp) and the threads' chunks and fused sweep (Schedule.hpp). Here: the
// half-steps and what the Kernel interface reads back.
#include "packfoam/lbm/Kernel.hpp"

#include "aa/AlignedBuffer.hpp"
#include "aa/LinkTables.hpp"
#include "aa/MovePlan.hpp"
#include "aa/Schedule.hpp"
#include "aa/Zmm.hpp"
#include "Communicator.hpp"
#include "packfoam/core/Error.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <array>
#include <cmath>
#include <stdexcept>

namespace packfoam::lbm {

namespace {

/// Below this many fluid nodes a step is too short to pay for waking a second thread.
constexpr std::size_t parallelNodes = 65536;

template <class R, class Collision>
class AaKernel final : public Kernel {
public:
    using Parameters = typename Collision::template Parameters<R>;

    AaKernel(const SparseLattice& lattice, const typename Collision::template Parameters<double>& p, bool fuse)
        : nodes_(lattice.nodeCount()), stride_(aa::paddedStride(nodes_ + lattice.ghostCount(), sizeof(R))),
          p_(Collision::template cast<R>(p)), f_(19 * stride_), fuse_(fuse)
    {
        R* f = f_.data();
        const std::size_t n = nodes_ + lattice.ghostCount(), fs = stride_;
        // First touch by the threads that will step these nodes.
#pragma omp parallel for schedule(static) if (n >= parallelNodes)
        for (std::size_t node = 0; node < n; ++node) {
            #pragma GCC unroll 19
            for (int q = 0; q < 19; ++q) f[q * fs + node] = R(0);
        }
        links_.build(lattice, nodes_, p.force);
        plan_.build(lattice.aaSlots(stride_, nodes_), nodes_);
        for (const HaloNeighbour& h : lattice.halo()) {
            Halo out;
            out.rank = h.rank;
            for (const auto& [node, q] : h.border) out.border.push_back(static_cast<std::size_t>(q) * stride_ + static_cast<std::size_t>(node));
            for (const auto& [node, q] : h.ghost) out.ghost.push_back(static_cast<std::size_t>(q) * stride_ + static_cast<std::size_t>(node));
            out.sendBuffer.resize(std::max(out.border.size(), out.ghost.size()));
            out.recvBuffer.resize(out.sendBuffer.size());
            halo_.push_back(std::move(out));
        }
        // The blocks whose even-step output crosses: stepped first, so that it can be sent while
        // the fused sweep takes the rest.
        evenFirst_.assign((nodes_ + block - 1) / block, 0);
        for (const HaloNeighbour& h : lattice.halo())
            for (const auto& entry : h.border) evenFirst_[static_cast<std::size_t>(entry.first) / block] = 1;
        for (std::size_t k = 0; k < evenFirst_.size(); ++k)
            if (evenFirst_[k]) borderBlocks_.push_back(k);
    }

    std::vector<double> state() const override
    {
        std::vector<double> out(19 * nodes_);
        forEachBlock([&](std::size_t begin, std::size_t width, const R (&d)[19][block]) {
            for (int q = 0; q < 19; ++q)
                for (std::size_t l = 0; l < width; ++l) out[q * nodes_ + begin + l] = d[q][l];
        });
        return out;
    }

    /// The state holds streamed, already closed populations: no link is pending.
    void setState(const std::vector<double>& state) override
    {
        checkStateSize(state, nodes_);
        for (int q = 0; q < 19; ++q)
            for (std::size_t node = 0; node < nodes_; ++node)
                f_.data()[q * stride_ + node] = static_cast<R>(state[q * nodes_ + node]);
        pending_ = false;
    }

    void setAtRest(const std::vector<double>& deviation) override
    {
        if (deviation.size() != nodes_) throw std::logic_error("setAtRest: one density per fluid node");
        for (int q = 0; q < 19; ++q)
            for (std::size_t node = 0; node < nodes_; ++node)
                f_.data()[q * stride_ + node] = static_cast<R>(D3Q19::w[q] * deviation[node]);
        pending_ = false;
    }

    void advance(long steps) override
    {
        const int team = nodes_ >= parallelNodes ? std::clamp(omp_get_max_threads(), 1, 4096) : 1;
        if (team != schedule_.team()) schedule_.partition(team, plan_, nodes_, stride_, fuse_);
        steps += steps % 2;
        for (long s = 0; s < steps; s += 2) {
            if (links_.any())
                stepPair<false>();
            else
                stepPair<true>();
        }
    }

    int sweepsPerStepPair() const override { return schedule_.lag() > 0 ? 1 : 2; }

    FlowMoments moments() const override
    {
        double mx = 0, my = 0, mz = 0, sumSpeed = 0, maxSpeed = 0;
        int bad = 0;
        const std::size_t n = nodes_;
        const std::size_t blocks = (n + block - 1) / block;
#pragma omp parallel for schedule(static) if (n >= parallelNodes) reduction(+ : mx, my, mz, sumSpeed, bad) reduction(max : maxSpeed)
        for (std::size_t b = 0; b < blocks; ++b) {
            R d[19][block];
            const std::size_t width = closedBlock(b, d);
            for (std::size_t l = 0; l < width; ++l) {
                R rhoDev;
                std::array<R, 3> u;
                momentsOfLane(d, l, rhoDev, u);
                const double rho = 1.0 + double(rhoDev);
                mx += rho * double(u[0]);
                my += rho * double(u[1]);
                mz += rho * double(u[2]);
                const double speed = std::sqrt(double(u[0]) * u[0] + double(u[1]) * u[1] + double(u[2]) * u[2]);
                sumSpeed += speed;
                maxSpeed = std::max(maxSpeed, speed);
                if (!std::isfinite(speed) || !std::isfinite(double(rhoDev))) bad += 1;
            }
        }
        FlowMoments m;
        m.momentum = {mx, my, mz};
        m.sumSpeed = sumSpeed;
        m.maxSpeed = maxSpeed;
        m.finite = bad == 0 && std::isfinite(sumSpeed);
        return m;
    }

    void fields(std::vector<double>& velocity, std::vector<double>& density) const override
    {
        velocity.assign(3 * nodes_, 0.0);
        density.assign(nodes_, 0.0);
        forEachBlock([&](std::size_t begin, std::size_t width, const R (&d)[19][block]) {
            for (std::size_t l = 0; l < width; ++l) {
                R rhoDev;
                std::array<R, 3> u;
                momentsOfLane(d, l, rhoDev, u);
                for (int a = 0; a < 3; ++a) velocity[3 * (begin + l) + a] = u[a];
                density[begin + l] = 1.0 + double(rhoDev);
            }
        });
    }

    std::size_t nodeCount() const override { return nodes_; }
    double exchangeSeconds() const override { return exchangeSeconds_; }
    double bytesPerNode() const override
    {
        return (static_cast<double>(19 * stride_ * sizeof(R) + plan_.bytes()) + links_.bytes()) / static_cast<double>(nodes_);
    }

private:
    using Plan = aa::MovePlan<R>;
    using Move = typename Plan::Move;
    static constexpr std::size_t lanes = Plan::lanes; ///< nodes per vector (one cache line of a stream)
    static constexpr std::size_t block = Plan::block; ///< nodes per SIMD block (two lines of each stream)
    /// fusedSteps() alternates even steps of this many blocks with odd steps of as many: block
    /// by block, the two half-steps' code and streams evicted each other (docs/benchmarks.md,
    /// "The figures behind the kernel's choices").
    static constexpr std::size_t fusedBatch = 128;

    /// An even and an odd half-step: in one sweep where the lattice allows (a lag > 0), else two.
    template <bool Plain>
    void stepPair()
    {
        if (!halo_.empty() && schedule_.lag() > 0) {
            // Another rank's nodes: the border blocks' even steps, their output sent, then the
            // fused sweep of the rest (the odd steps that read ghost slots are among its deferred
            // ones: their moves reach outside the window), then what crossed back.
            borderEvenSteps<Plain>();
            exchange(true);
            fusedSteps<Plain>(evenFirst_.data());
            exchange(false);
        } else if (!halo_.empty()) {
            halfStep<false, Plain>();
            exchange(true);
            halfStep<true, Plain>();
            exchange(false);
        } else if (schedule_.lag() > 0) {
            fusedSteps<Plain>();
        } else {
            halfStep<false, Plain>();
            halfStep<true, Plain>();
        }
    }

    /// The closed streamed populations of block k as they stand between steps (the even
    /// layout: f_q of node x at q*stride + x); returns the number of nodes in the block.
    std::size_t closedBlock(std::size_t k, R (&d)[19][block]) const
    {
        const R* f = f_.data();
        const std::size_t begin = k * block, width = std::min(nodes_ - begin, block);
        for (int q = 0; q < 19; ++q)
            for (std::size_t l = 0; l < block; ++l) d[q][l] = l < width ? f[q * stride_ + begin + l] : R(0);
        links_.close(k, d, pending_);
        return width;
    }

    template <class Visit>
    void forEachBlock(Visit&& visit) const
    {
        const std::size_t blocks = (nodes_ + block - 1) / block;
        for (std::size_t k = 0; k < blocks; ++k) {
            R d[19][block];
            const std::size_t width = closedBlock(k, d);
            visit(k * block, width, d);
        }
    }

    void momentsOfLane(const R (&d)[19][block], std::size_t l, R& rhoDev, std::array<R, 3>& u) const
    {
        std::array<R, 19> node;
        for (int q = 0; q < 19; ++q) node[q] = d[q][l];
        computeMoments(node, p_.force, rhoDev, u);
    }

    /// One half-step of block k. Even (Odd = false): read f_q at x, collide, write f*_q into
    /// slot opposite(q) of x (contiguous). Odd: gather f_q from the slot that opposite(q) of x
    /// writes to (the neighbour x - c_q's even-step output, or x's own bounced value), collide,
    /// scatter f*_q to the slot of q, both through the block's moves; each node reads and writes
    /// the same 19 locations, so nodes never race. No software prefetch: with the odd step's
    /// accesses contiguous, the hardware prefetchers do better alone.
    /// Plain (a lattice without links, AVX-512): each vector of the block is read into registers,
    /// collided there and written out. Otherwise a SIMD loop over the block array, the block's
    /// links closed before the collision (if `pending`) and their part sent after it.
    template <bool Odd, bool Plain>
    void stepBlock(R* __restrict f, std::size_t k, const Parameters& p, bool pending)
    {
        const std::size_t begin = k * block, width = std::min(nodes_ - begin, block);
#if defined(__AVX512F__)
        if constexpr (Plain) {
            if (width == block) {
                stepVectors<Odd>(f, k, p);
                return;
            }
        }
#endif
        R d[19][block];
        if (width == block) {
            gather<Odd, block>(f, begin, d, block, k * 2 * 18);
        } else {
            for (int q = 0; q < 19; ++q)
                for (std::size_t l = width; l < block; ++l) d[q][l] = R(0); // idle lanes: rest state
            gather<Odd, 0>(f, begin, d, width);
        }
        links_.close(k, d, pending);
        collideLanes<Collision, R, static_cast<int>(block)>(d, p);
        links_.send(k, d);
        if (width == block)
            scatter<Odd, block>(f, begin, d, block, k * 2 * 18);
        else
            scatter<Odd, 0>(f, begin, d, width);
    }

#if defined(__AVX512F__)
    /// stepBlock of a full block of a lattice without links, one vector at a time in registers.
    template <bool Odd>
    void stepVectors(R* __restrict f, std::size_t k, const Parameters& p) const
    {
        using Z = aa::Zmm<R>;
        const Move* __restrict moves = plan_.moves().data();
        const std::size_t fs = stride_;
        for (std::size_t v = 0; v < 2; ++v) {
            const std::size_t at = k * block + v * lanes, first = (2 * k + v) * 18;
            typename Z::V d[19];
            d[0] = Z::load(f + at);
            #pragma GCC unroll 19
            for (int q = 1; q < 19; ++q) {
                if constexpr (Odd)
                    d[q] = plan_.loadVector(f, moves, first + static_cast<std::size_t>(D3Q19::opposite(q) - 1));
                else
                    d[q] = Z::load(f + q * fs + at);
            }
            Collision::template apply<R>(d, p);
            Z::store(f + at, d[0]);
            #pragma GCC unroll 19
            for (int q = 1; q < 19; ++q) {
                if constexpr (Odd)
                    plan_.storeVector(f, moves, first + static_cast<std::size_t>(q - 1), d[q]);
                else
                    Z::store(f + D3Q19::opposite(q) * fs + at, d[q]);
            }
        }
    }
#endif

    /// One half-step over all blocks, each thread its own chunk in order (see Schedule).
    template <bool Odd, bool Plain>
    void halfStep()
    {
        R* __restrict f = f_.data();
        const Parameters p = p_;
        const std::size_t* chunkStart = schedule_.chunkStart();
        const int team = schedule_.team();
        const bool pending = pending_;
#pragma omp parallel if (team > 1) num_threads(team)
        for (int chunk = omp_get_thread_num(); chunk < team; chunk += omp_get_num_threads())
            for (std::size_t k = chunkStart[chunk]; k < chunkStart[chunk + 1]; ++k) stepBlock<Odd, Plain>(f, k, p, pending);
        pending_ = true;
    }

    /// The even half-step of the blocks whose output crosses to another rank (borderBlocks_).
    template <bool Plain>
    void borderEvenSteps()
    {
        R* __restrict f = f_.data();
        const Parameters p = p_;
        const bool pending = pending_;
        const std::size_t count = borderBlocks_.size();
        const std::size_t* blocks = borderBlocks_.data();
#pragma omp parallel for schedule(static) if (schedule_.team() > 1) num_threads(schedule_.team())
        for (std::size_t i = 0; i < count; ++i) stepBlock<false, Plain>(f, blocks[i], p, pending);
    }

    /// An even and an odd half-step in one sweep over memory (temporal blocking; Wellein et al.
    /// 2009 for stencils): the odd step of block k follows the even step of block k + lag, by
    /// which time every slot k's moves touch (blocks k - lag .. k + lag) has had its even step
    /// and is still in cache, so each population line comes from memory once per two steps
    /// instead of twice. Chunk borders: each chunk first steps its last lag blocks (even), which
    /// the next chunk's first odd steps read; after a barrier each chunk sweeps the rest; after a
    /// second barrier each chunk takes the odd steps it deferred: its last lag blocks (they read
    /// the next chunk's first even steps) and the blocks whose moves reach outside the window
    /// (where the periodic wrap sends links across the lattice). Every half-step of every block runs
    /// exactly as in halfStep(), in an order that respects what each reads: the same result, bit
    /// for bit.
    /// `evenDone`: blocks whose even step was already taken (borderEvenSteps), or nullptr.
    template <bool Plain>
    void fusedSteps(const std::uint8_t* evenDone = nullptr)
    {
        R* __restrict f = f_.data();
        const Parameters p = p_;
        const std::size_t* chunkStart = schedule_.chunkStart();
        const std::size_t lag = schedule_.lag();
        const std::uint8_t* deferred = schedule_.deferred().data();
        const int team = schedule_.team();
        const bool pending = pending_;
#pragma omp parallel if (team > 1) num_threads(team)
        {
            const int first = omp_get_thread_num(), step = omp_get_num_threads();
            for (int c = first; c < team; c += step)
                for (std::size_t k = chunkStart[c + 1] - lag; k < chunkStart[c + 1]; ++k)
                    if (!evenDone || !evenDone[k]) stepBlock<false, Plain>(f, k, p, pending);
#pragma omp barrier
            for (int c = first; c < team; c += step) {
                const std::size_t s = chunkStart[c], evenEnd = chunkStart[c + 1] - lag;
                const std::size_t e = chunkStart[c + 1];
                for (std::size_t q0 = s; q0 < e; q0 += fusedBatch) {
                    const std::size_t q1 = std::min(e, q0 + fusedBatch);
                    for (std::size_t q = q0; q < std::min(q1, evenEnd); ++q)
                        if (!evenDone || !evenDone[q]) stepBlock<false, Plain>(f, q, p, pending);
                    for (std::size_t q = std::max(q0, s + lag); q < q1; ++q)
                        if (!deferred[q - lag]) stepBlock<true, Plain>(f, q - lag, p, true);
                }
            }
#pragma omp barrier
            for (int c = first; c < team; c += step)
                for (std::size_t k = chunkStart[c]; k < chunkStart[c + 1]; ++k)
                    if (deferred[k]) stepBlock<true, Plain>(f, k, p, true);
        }
        pending_ = true;
    }

    /// Reads block `begin`'s populations; W = block for a full block (constant trip count), whose
    /// odd half-step moves come from the plan (2 x 18 of them); a partial block gathers lane by lane.
    template <bool Odd, std::size_t W>
    void gather(const R* __restrict f, std::size_t begin, R (&d)[19][block], std::size_t width = W,
                std::size_t first = 0) const
    {
        const std::size_t count = W ? W : width, fs = stride_;
        const Move* __restrict moves = plan_.moves().data();
#pragma omp simd
        for (std::size_t l = 0; l < count; ++l) d[0][l] = f[begin + l];
        #pragma GCC unroll 19
        for (int q = 1; q < 19; ++q) {
            if constexpr (Odd) {
                const auto o = static_cast<std::size_t>(D3Q19::opposite(q) - 1);
                if constexpr (W != 0) {
                    plan_.loadVector(f, moves, first + o, &d[q][0]);
                    plan_.loadVector(f, moves, first + 18 + o, &d[q][lanes]);
                } else {
                    const std::int32_t* from = &plan_.tailSlots()[o * block];
                    for (std::size_t l = 0; l < count; ++l) d[q][l] = f[from[l]];
                }
            } else {
#pragma omp simd
                for (std::size_t l = 0; l < count; ++l) d[q][l] = f[q * fs + begin + l];
            }
        }
    }

    template <bool Odd, std::size_t W>
    void scatter(R* __restrict f, std::size_t begin, const R (&d)[19][block], std::size_t width = W,
                 std::size_t first = 0) const
    {
        const std::size_t count = W ? W : width, fs = stride_;
        const Move* __restrict moves = plan_.moves().data();
#pragma omp simd
        for (std::size_t l = 0; l < count; ++l) f[begin + l] = d[0][l];
        #pragma GCC unroll 19
        for (int q = 1; q < 19; ++q) {
            if constexpr (Odd) {
                const auto o = static_cast<std::size_t>(q - 1);
                if constexpr (W != 0) {
                    plan_.storeVector(f, moves, first + o, &d[q][0]);
                    plan_.storeVector(f, moves, first + 18 + o, &d[q][lanes]);
                } else {
                    const std::int32_t* to = &plan_.tailSlots()[o * block];
                    for (std::size_t l = 0; l < count; ++l) f[to[l]] = d[q][l];
                }
            } else {
#pragma omp simd
                for (std::size_t l = 0; l < count; ++l) f[D3Q19::opposite(q) * fs + begin + l] = d[q][l];
            }
        }
    }

    /// The slots a rank shares with one neighbour (HaloNeighbour, as slots of this buffer).
    struct Halo {
        int rank = 0;
        std::vector<std::size_t> border, ghost;
        std::vector<R> sendBuffer, recvBuffer;
    };

    /// The populations that cross to the neighbouring ranks, once per half-step. Before the odd
    /// half-step (`beforeOdd`) the border nodes' even-step output goes into the neighbours' ghost
    /// slots, which their odd step reads; after it, what their odd step wrote into the ghost slots
    /// goes back into the border slots, which the next even step reads. Each slot is sent once.
    void exchange(bool beforeOdd)
    {
        const auto start = std::chrono::steady_clock::now();
        R* f = f_.data();
        std::vector<comm::Transfer> transfers;
        transfers.reserve(halo_.size());
        for (Halo& h : halo_) {
            const std::vector<std::size_t>& from = beforeOdd ? h.border : h.ghost;
            const std::vector<std::size_t>& to = beforeOdd ? h.ghost : h.border;
            for (std::size_t i = 0; i < from.size(); ++i) h.sendBuffer[i] = f[from[i]];
            transfers.push_back({h.rank, h.sendBuffer.data(), from.size() * sizeof(R), h.recvBuffer.data(), to.size() * sizeof(R)});
        }
        comm::exchange(transfers);
        for (Halo& h : halo_) {
            const std::vector<std::size_t>& to = beforeOdd ? h.ghost : h.border;
            for (std::size_t i = 0; i < to.size(); ++i) f[to[i]] = h.recvBuffer[i];
        }
        exchangeSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    }

    double exchangeSeconds_ = 0; ///< exchange(), all calls
    std::size_t nodes_;
    std::size_t stride_;
    Parameters p_;
    aa::AlignedBuffer<R> f_;            ///< f_q - w_q of node n at [q * stride_ + n]
    Plan plan_;                         ///< the odd half-step's moves
    aa::LinkTables<R, block> links_;    ///< CLI, extrapolated and Bouzidi links, density planes
    aa::Schedule<R> schedule_;          ///< chunks per thread, fused sweep's lag
    bool pending_ = false;              ///< links to close at the next gather (none before the first step or after setState)
    bool fuse_ = true;                  ///< take an even and an odd half-step in one sweep where the lattice allows
    std::vector<Halo> halo_;            ///< the neighbouring ranks (none on one rank)
    std::vector<std::uint8_t> evenFirst_;   ///< per block: its even-step output crosses to another rank
    std::vector<std::size_t> borderBlocks_; ///< those blocks
};

} // namespace

void checkStateSize(const std::vector<double>& state, std::size_t nodes)
{
    if (state.size() != 19 * nodes)
        throw InputError("a lattice state of " + std::to_string(state.size()) + " values does not fit this lattice of " +
                         std::to_string(nodes) + " fluid nodes (19 each); it belongs to another geometry or resolution.");
}

template <class R>
std::unique_ptr<Kernel> makeAaKernel(const SparseLattice& lattice, CollisionModel collision,
                                     const CollisionSettings& settings, bool fuse)
{
    if (lattice.nodeCount() == 0) throw InputError("lattice has no fluid node: every cell is solid.");
    return withCollision(collision, [&](auto policy) -> std::unique_ptr<Kernel> {
        using Collision = decltype(policy);
        return std::make_unique<AaKernel<R, Collision>>(lattice, collisionParameters<Collision>(settings), fuse);
    });
}

template std::unique_ptr<Kernel> makeAaKernel<float>(const SparseLattice&, CollisionModel, const CollisionSettings&, bool);
template std::unique_ptr<Kernel> makeAaKernel<double>(const SparseLattice&, CollisionModel, const CollisionSettings&, bool);

} // namespace packfoam::lbm
