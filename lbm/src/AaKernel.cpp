// The fast kernel: fluid nodes only, the AA pattern in place (Bailey et al. 2009) on one
// structure-of-arrays buffer with padded strides, OpenMP, and populations stored as f_i - w_i
// so that float keeps its digits at Stokes-flow forcing (Lehmann et al. 2022, FluidX3D).
// Interpolated bounce-back (Bouzidi et al. 2001; Ginzburg & d'Humieres 2003) and density planes close
// a node's bounced populations inside its own collision, from values the node keeps. The odd
// half-step moves each population of a vector of nodes in the few contiguous pieces its targets
// fall into (whole-vector loads, blends and stores) rather than by gather and scatter.
#include "packfoam/lbm/Kernel.hpp"

#include "packfoam/core/Error.hpp"

#include <omp.h>
#include <sys/mman.h>

#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <new>
#include <type_traits>

namespace packfoam::lbm {

namespace {

/// A 2 MiB aligned buffer with transparent huge pages requested, freed on destruction.
template <class T>
class AlignedBuffer {
public:
    explicit AlignedBuffer(std::size_t count)
    {
        constexpr std::size_t align = std::size_t{1} << 21;
        bytes_ = ((count * sizeof(T) + align - 1) / align) * align;
        data_ = static_cast<T*>(std::aligned_alloc(align, bytes_));
        if (!data_) throw std::bad_alloc();
        madvise(data_, bytes_, MADV_HUGEPAGE);
    }
    AlignedBuffer(const AlignedBuffer&) = delete;
    AlignedBuffer& operator=(const AlignedBuffer&) = delete;
    ~AlignedBuffer() { std::free(data_); }
    T* data() { return data_; }
    const T* data() const { return data_; }
    std::size_t bytes() const { return bytes_; }

private:
    T* data_ = nullptr;
    std::size_t bytes_ = 0;
};

/// Each population's stride: rounded up to 4 KiB, plus one cache line, so that the 19 streams
/// do not fall on the same cache sets.
/// Below this many fluid nodes a step is too short to pay for waking a second thread.
constexpr std::size_t parallelNodes = 65536;

std::size_t paddedStride(std::size_t count, std::size_t elementBytes)
{
    const std::size_t perPage = 4096 / elementBytes;
    const std::size_t perLine = 64 / elementBytes;
    return ((count + perPage - 1) / perPage) * perPage + perLine;
}

#if defined(__AVX512F__)
/// One 64-byte vector of R and the AVX-512 operations the odd half-step's moves use.
template <class R>
struct Zmm;
template <>
struct Zmm<double> {
    using V = __m512d;
    static V load(const double* p) { return _mm512_loadu_pd(p); }
    static void store(double* p, V v) { _mm512_storeu_pd(p, v); }
    static V blend(__mmask8 m, V a, V b) { return _mm512_mask_blend_pd(m, a, b); }
    static void storeMasked(double* p, __mmask8 m, V v) { _mm512_mask_storeu_pd(p, m, v); }
    static V gather(V v, __mmask8 m, const std::int32_t* t, const double* f)
    {
        return _mm512_mask_i32gather_pd(v, m, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(t)), f, 8);
    }
    static void scatter(double* f, __mmask8 m, const std::int32_t* t, V v)
    {
        _mm512_mask_i32scatter_pd(f, m, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(t)), v, 8);
    }
};
template <>
struct Zmm<float> {
    using V = __m512;
    static V load(const float* p) { return _mm512_loadu_ps(p); }
    static void store(float* p, V v) { _mm512_storeu_ps(p, v); }
    static V blend(__mmask16 m, V a, V b) { return _mm512_mask_blend_ps(m, a, b); }
    static void storeMasked(float* p, __mmask16 m, V v) { _mm512_mask_storeu_ps(p, m, v); }
    static V gather(V v, __mmask16 m, const std::int32_t* t, const float* f)
    {
        return _mm512_mask_i32gather_ps(v, m, _mm512_loadu_si512(t), f, 4);
    }
    static void scatter(float* f, __mmask16 m, const std::int32_t* t, V v)
    {
        _mm512_mask_i32scatter_ps(f, m, _mm512_loadu_si512(t), v, 4);
    }
};
#endif

template <class R>
class AaKernel final : public Kernel {
public:
    AaKernel(const SparseLattice& lattice, const CollisionParameters<double>& p, bool fuse)
        : nodes_(lattice.nodeCount()), stride_(paddedStride(nodes_, sizeof(R))), f_(19 * stride_), fuse_(fuse)
    {
        p_.omegaPlus = static_cast<R>(p.omegaPlus);
        p_.omegaMinus = static_cast<R>(p.omegaMinus);
        for (int a = 0; a < 3; ++a) p_.force[a] = static_cast<R>(p.force[a]);
        R* f = f_.data();
        const std::size_t n = nodes_, fs = stride_;
        // First touch by the threads that will step these nodes.
#pragma omp parallel for schedule(static) if (n >= parallelNodes)
        for (std::size_t node = 0; node < n; ++node) {
            #pragma GCC unroll 19
            for (int q = 0; q < 19; ++q) f[q * fs + node] = R(0);
        }
        buildLinks(lattice);
        buildMoves(lattice.aaSlots(stride_, nodes_));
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

    void advance(long steps) override
    {
        const int team = nodes_ >= parallelNodes ? std::clamp(omp_get_max_threads(), 1, 4096) : 1;
        if (team != team_) partition(team);
        steps += steps % 2;
        for (long s = 0; s < steps; s += 2) {
            if (hasLinks_)
                stepPair<false>();
            else
                stepPair<true>();
        }
    }

    /// An even and an odd half-step: in one sweep where the lattice allows (lag_ > 0), else two.
    template <bool Plain>
    void stepPair()
    {
        if (lag_ > 0) {
            fusedSteps<Plain>();
        } else {
            halfStep<false, Plain>();
            halfStep<true, Plain>();
        }
    }

    int sweepsPerStepPair() const override { return lag_ > 0 ? 1 : 2; }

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
    double bytesPerNode() const override
    {
        const auto central = static_cast<double>(central_.to.size());
        const auto general = static_cast<double>(general_.to.size());
        return (static_cast<double>(19 * stride_ * sizeof(R) + (restSlots_.size() + tailSlots_.size()) * sizeof(std::int32_t) +
                                    restMoves_.size() * sizeof(std::uint64_t) + restStart_.size() * sizeof(std::uint32_t)) +
                central * (2 * sizeof(std::uint16_t) + sizeof(R)) +
                general * (2 * sizeof(std::uint16_t) + 4 * sizeof(R)) +
                static_cast<double>(2 * central_.blockStart.size() * sizeof(std::uint32_t)) +
                static_cast<double>(moves_.size() * sizeof(Move))) /
               static_cast<double>(nodes_);
    }

private:
    static constexpr std::size_t lanes = 64 / sizeof(R);      ///< nodes per vector (one cache line of a stream)
    static constexpr std::size_t block = 2 * lanes;           ///< nodes per SIMD block (two lines of each stream)
    static constexpr int segments = sizeof(R) == 8 ? 3 : 4;   ///< contiguous pieces one Move holds
    /// fusedSteps() alternates even steps of this many blocks with odd steps of as many: block
    /// by block, the two half-steps' code and streams evicted each other (up to 1.25x slower than
    /// two plain sweeps); 64 to 512 blocks were equally fast on the benchmark pack.
    static constexpr std::size_t fusedBatch = 128;

    /// How the odd half-step moves one population of one vector of `lanes` nodes: the lanes
    /// whose AA targets t_l share t_l - l form one contiguous piece, read and written as one
    /// vector at f + base. In a pore space the targets of a vector fall into one to three such
    /// pieces (fluid rows broken by walls and by bounced links to x's own slots); lanes beyond
    /// the first `segments` pieces are gathered (about 1 % of vectors in double, 7 % in float).
    using Mask = std::conditional_t<sizeof(R) == 8, std::uint8_t, std::uint16_t>;
    struct Move {
        std::int32_t base[segments]; ///< t_l - l of the lanes in piece j
        Mask mask[segments];         ///< lanes of piece j (0: unused, then base[j] = base[0])
        std::uint8_t whole;          ///< bit j: piece j may be stored as a whole vector (see partition)
    };
    static constexpr Mask allLanes = static_cast<Mask>((std::uint32_t{1} << lanes) - 1);
    static constexpr std::uint8_t restFlag = 0x80; ///< in Move::whole: the move has lanes no piece holds
    static constexpr unsigned allPieces = (1u << segments) - 1; ///< in Move::whole: every piece whole

    /// Every link closed by anything but halfway bounce-back, in node order, one rule for the
    /// population f_o(x) that comes back along a link x -> x + c_q: f_o(x) = a f*_q(x) + b f_q(x)
    /// + b2 f*_o(x) + c, with f* x's post-collision populations and f_q(x) the one streamed in from
    /// x - c_q. x's own part is sent at its collision: the bounced population leaves as
    /// a f*_q(x) + b2 f*_o(x) + c (sendLinks), and b f_q(x) is added when it has arrived, before
    /// the next collision (closeLinks). So the closure reads only what belongs to x, fuses into
    /// the collision and keeps nothing between steps (no separate pass over scattered memory).
    /// CLI links, most of them, have a = 1, b = -b2 = kappa, c = 0 and carry only kappa (in b);
    /// sending x's part instead of keeping f*_o(x) for the next step was x1.04-1.07 faster.
    struct LinkTable {
        std::vector<std::uint32_t> blockStart; ///< links of block k: [blockStart[k], blockStart[k+1])
        std::vector<std::uint16_t> to;         ///< o * block + lane of x: the closed population in the block
        std::vector<std::uint16_t> from;       ///< q * block + lane of x: f_q, and f*_q after the collision
        std::vector<R> a, b, b2, c;            ///< central table: b = kappa only

        void add(std::size_t node, int q)
        {
            blockStart[node / block + 1] += 1;
            const std::size_t lane = node % block;
            to.push_back(static_cast<std::uint16_t>(static_cast<std::size_t>(D3Q19::opposite(q)) * block + lane));
            from.push_back(static_cast<std::uint16_t>(static_cast<std::size_t>(q) * block + lane));
        }
        void finish()
        {
            for (std::size_t k = 0; k + 1 < blockStart.size(); ++k) blockStart[k + 1] += blockStart[k];
        }
    };

    void buildLinks(const SparseLattice& lattice)
    {
        const std::size_t blocks = (nodes_ + block - 1) / block;
        central_.blockStart.assign(blocks + 1, 0);
        general_.blockStart.assign(blocks + 1, 0);
        for (const auto& l : lattice.specialLinks()) { // node order
            const int q = l.q;
            const double dl = l.link.delta;
            const auto node = static_cast<std::size_t>(l.node);
            double a = 1, b = 0, b2 = 0, c = 0;
            if (l.link.kind == BoundaryLink::Kind::Central) { // Ginzburg & d'Humieres (2003), CLI
                central_.add(node, q);
                central_.b.push_back(static_cast<R>((1 - 2 * dl) / (1 + 2 * dl)));
                continue;
            } else if (l.link.kind == BoundaryLink::Kind::Pressure) {
                a = -1;
                c = 2 * D3Q19::w[q] * l.link.rhoDev; // anti-bounce-back, Stokes limit
            } else if (l.link.kind == BoundaryLink::Kind::Bouzidi && dl < 0.5) {
                if (!l.link.upstreamFluid) continue; // halfway is the fallback
                a = 2 * dl;                          // Bouzidi et al. (2001), Eq. (5), q < 1/2
                b = 1 - 2 * dl;
            } else if (l.link.kind == BoundaryLink::Kind::Bouzidi) {
                a = 1 / (2 * dl);                    // Eq. (5), q >= 1/2
                b2 = (2 * dl - 1) / (2 * dl);
            } else {
                continue;
            }
            general_.add(node, q);
            general_.a.push_back(static_cast<R>(a));
            general_.b.push_back(static_cast<R>(b));
            general_.b2.push_back(static_cast<R>(b2));
            general_.c.push_back(static_cast<R>(c));
        }
        central_.finish();
        general_.finish();
        hasLinks_ = !central_.to.empty() || !general_.to.empty();
        checkLinkSources();
    }

    /// A link that reads f_q(x) must read what streamed in from x - c_q, not a population that
    /// another link of x closes (b != 0 only where x - c_q is fluid, so this holds by construction),
    /// and no population is closed twice.
    void checkLinkSources() const
    {
        const std::size_t blocks = central_.blockStart.size() - 1;
        for (std::size_t k = 0; k < blocks; ++k) {
            std::vector<std::uint16_t> targets, sources;
            for (const LinkTable* t : {&central_, &general_})
                for (std::uint32_t i = t->blockStart[k]; i < t->blockStart[k + 1]; ++i) {
                    targets.push_back(t->to[i]);
                    if (t->b[i] != R(0)) sources.push_back(t->from[i]);
                }
            std::sort(targets.begin(), targets.end());
            const bool twice = std::adjacent_find(targets.begin(), targets.end()) != targets.end();
            const bool crossed = std::any_of(sources.begin(), sources.end(), [&](std::uint16_t v) {
                return std::binary_search(targets.begin(), targets.end(), v);
            });
            if (twice || crossed)
                throw NumericalError("lattice: an interpolated link reads or closes a population that another "
                                     "link of the same node closes; the wall cuts are inconsistent.");
        }
    }

    /// Closes the pending links of block k on its gathered populations (before collision):
    /// f_o(x) += b f_q(x). The targets within a block are distinct and never a source, so the
    /// loops could be SIMD; they are left scalar: the gathers and scatters within the block cost
    /// more on this AMD core (double CLI x1.06-1.12 without them, float the same).
    void closeLinks(std::size_t k, R (&d)[19][block], bool pending) const
    {
        if (!pending || !hasLinks_) return;
        R* __restrict dd = &d[0][0];
        {
            const LinkTable& t = central_;
            const std::uint16_t *__restrict to = t.to.data(), *__restrict from = t.from.data();
            const R* __restrict kappa = t.b.data();
            const std::uint32_t end = t.blockStart[k + 1];
            for (std::uint32_t i = t.blockStart[k]; i < end; ++i) dd[to[i]] += kappa[i] * dd[from[i]];
        }
        const LinkTable& t = general_;
        const std::uint16_t *__restrict to = t.to.data(), *__restrict from = t.from.data();
        const R* __restrict b = t.b.data();
        const std::uint32_t end = t.blockStart[k + 1];
        for (std::uint32_t i = t.blockStart[k]; i < end; ++i) dd[to[i]] += b[i] * dd[from[i]];
    }

    /// After block k collides: each link's bounced population f*_q(x) is sent as
    /// a f*_q(x) + b2 f*_o(x) + c. A general link's f*_o row may be another general link's f*_q
    /// row (x between two walls along q), so they are all computed before any is written; a CLI
    /// link has a fluid node at x - c_q, so x has no link along o and it can write at once.
    void sendLinks(std::size_t k, R (&d)[19][block]) const
    {
        if (!hasLinks_) return;
        R* __restrict dd = &d[0][0];
        if (general_.blockStart[k] != general_.blockStart[k + 1]) sendGeneralLinks(k, dd);
        const LinkTable& t = central_;
        const std::uint16_t *__restrict to = t.to.data(), *__restrict from = t.from.data();
        const R* __restrict kappa = t.b.data();
        const std::uint32_t end = t.blockStart[k + 1];
        for (std::uint32_t i = t.blockStart[k]; i < end; ++i) dd[from[i]] -= kappa[i] * dd[to[i]];
    }

    /// sendLinks for the general links of block k, all computed before any is written. Out of
    /// line: its buffer in the caller's frame made CLI steps 3-7 % slower.
    [[gnu::noinline]] void sendGeneralLinks(std::size_t k, R* __restrict dd) const
    {
        const LinkTable& t = general_;
        const std::uint16_t *__restrict to = t.to.data(), *__restrict from = t.from.data();
        const R *__restrict a = t.a.data(), *__restrict b2 = t.b2.data(), *__restrict c = t.c.data();
        const std::uint32_t first = t.blockStart[k], end = t.blockStart[k + 1];
        R sent[18 * block];
        for (std::uint32_t i = first; i < end; ++i) sent[i - first] = a[i] * dd[from[i]] + b2[i] * dd[to[i]] + c[i];
        for (std::uint32_t i = first; i < end; ++i) dd[from[i]] = sent[i - first];
    }

    /// The closed streamed populations of block k as they stand between steps (the even
    /// layout: f_q of node x at q*stride + x); returns the number of nodes in the block.
    std::size_t closedBlock(std::size_t k, R (&d)[19][block]) const
    {
        const R* f = f_.data();
        const std::size_t begin = k * block, width = std::min(nodes_ - begin, block);
        for (int q = 0; q < 19; ++q)
            for (std::size_t l = 0; l < block; ++l) d[q][l] = l < width ? f[q * stride_ + begin + l] : R(0);
        closeLinks(k, d, pending_);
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
    /// accesses contiguous, the hardware prefetchers do better alone (+5-10 % here).
    /// Plain (a lattice without links, AVX-512): each vector of the block is read into registers,
    /// collided there and written out (x1.01-1.16 against going through the block array).
    /// Otherwise a SIMD loop over the block array, the block's links closed before the
    /// collision (if `pending`) and their part sent after it.
    template <bool Odd, bool Plain>
    void stepBlock(R* __restrict f, std::size_t k, const CollisionParameters<R>& p, bool pending)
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
        closeLinks(k, d, pending);
        collideTrtLanes<R, static_cast<int>(block)>(d, p);
        sendLinks(k, d);
        if (width == block)
            scatter<Odd, block>(f, begin, d, block, k * 2 * 18);
        else
            scatter<Odd, 0>(f, begin, d, width);
    }

#if defined(__AVX512F__)
    /// stepBlock of a full block of a lattice without links, one vector at a time in registers.
    template <bool Odd>
    void stepVectors(R* __restrict f, std::size_t k, const CollisionParameters<R>& p) const
    {
        using Z = Zmm<R>;
        const Move* __restrict moves = moves_.data();
        const std::size_t fs = stride_;
        for (std::size_t v = 0; v < 2; ++v) {
            const std::size_t at = k * block + v * lanes, first = (2 * k + v) * 18;
            typename Z::V d[19];
            d[0] = Z::load(f + at);
            #pragma GCC unroll 19
            for (int q = 1; q < 19; ++q) {
                if constexpr (Odd)
                    d[q] = loadVector(f, moves, first + static_cast<std::size_t>(D3Q19::opposite(q) - 1));
                else
                    d[q] = Z::load(f + q * fs + at);
            }
            collideTrtPairs<R>(d, p);
            Z::store(f + at, d[0]);
            #pragma GCC unroll 19
            for (int q = 1; q < 19; ++q) {
                if constexpr (Odd)
                    storeVector(f, moves, first + static_cast<std::size_t>(q - 1), d[q]);
                else
                    Z::store(f + D3Q19::opposite(q) * fs + at, d[q]);
            }
        }
    }
#endif

    /// One half-step over all blocks, each thread its own chunk in order (see partition).
    template <bool Odd, bool Plain>
    void halfStep()
    {
        R* __restrict f = f_.data();
        const CollisionParameters<R> p = p_;
        const std::size_t* chunkStart = chunkStart_.data();
        const int team = team_;
        const bool pending = pending_;
#pragma omp parallel if (team > 1) num_threads(team)
        for (int chunk = omp_get_thread_num(); chunk < team; chunk += omp_get_num_threads())
            for (std::size_t k = chunkStart[chunk]; k < chunkStart[chunk + 1]; ++k) stepBlock<Odd, Plain>(f, k, p, pending);
        pending_ = true;
    }

    /// An even and an odd half-step in one sweep over memory (temporal blocking; Wellein et al.
    /// 2009 for stencils): the odd step of block k follows the even step of block k + lag_, by
    /// which time every slot k's moves touch (blocks k - lag_ .. k + lag_) has had its even step
    /// and is still in cache, so each population line comes from memory once per two steps
    /// instead of twice. Chunk borders: each chunk first steps its last lag_ blocks (even), which
    /// the next chunk's first odd steps read; after a barrier each chunk sweeps the rest; after a
    /// second barrier each chunk takes the odd steps it deferred: its last lag_ blocks (they read
    /// the next chunk's first even steps) and the blocks whose moves reach outside the window
    /// (where the periodic wrap sends links across the lattice). Every half-step of every block runs
    /// exactly as in halfStep(), in an order that respects what each reads: the same result, bit
    /// for bit.
    template <bool Plain>
    void fusedSteps()
    {
        R* __restrict f = f_.data();
        const CollisionParameters<R> p = p_;
        const std::size_t* chunkStart = chunkStart_.data();
        const std::size_t lag = lag_;
        const int team = team_;
        const bool pending = pending_;
#pragma omp parallel if (team > 1) num_threads(team)
        {
            const int first = omp_get_thread_num(), step = omp_get_num_threads();
            for (int c = first; c < team; c += step)
                for (std::size_t k = chunkStart[c + 1] - lag; k < chunkStart[c + 1]; ++k)
                    stepBlock<false, Plain>(f, k, p, pending);
#pragma omp barrier
            for (int c = first; c < team; c += step) {
                const std::size_t s = chunkStart[c], evenEnd = chunkStart[c + 1] - lag;
                const std::size_t e = chunkStart[c + 1];
                for (std::size_t q0 = s; q0 < e; q0 += fusedBatch) {
                    const std::size_t q1 = std::min(e, q0 + fusedBatch);
                    for (std::size_t q = q0; q < std::min(q1, evenEnd); ++q) stepBlock<false, Plain>(f, q, p, pending);
                    for (std::size_t q = std::max(q0, s + lag); q < q1; ++q)
                        if (!deferred_[q - lag]) stepBlock<true, Plain>(f, q - lag, p, true);
                }
            }
#pragma omp barrier
            for (int c = first; c < team; c += step)
                for (std::size_t k = chunkStart[c]; k < chunkStart[c + 1]; ++k)
                    if (deferred_[k]) stepBlock<true, Plain>(f, k, p, true);
        }
        pending_ = true;
    }

    /// Moves of every full block, [(2 k + vector) * 18 + q - 1]: one stream for the odd half-step;
    /// the targets of lanes no piece holds, and those of a last partial block, kept apart. `slots`:
    /// the AA targets, [(q - 1) * nodes + node]; they are not kept.
    void buildMoves(const std::vector<std::int32_t>& slots)
    {
        fullBlocks_ = nodes_ / block;
        moves_.assign(fullBlocks_ * 2 * 18, Move{});
        restMoves_.assign(fullBlocks_, 0);
        const std::int32_t* s = slots.data();
        tailSlots_.assign(18 * block, 0);
        for (int q = 1; q < 19; ++q)
            for (std::size_t node = fullBlocks_ * block; node < nodes_; ++node)
                tailSlots_[static_cast<std::size_t>(q - 1) * block + node % block] = s[(q - 1) * nodes_ + node];
        for (std::size_t v = 0; v < 2 * fullBlocks_; ++v)
            for (int q = 1; q < 19; ++q) {
                const std::int32_t* t = &s[(q - 1) * nodes_ + v * lanes];
                Move& m = moves_[v * 18 + static_cast<std::size_t>(q - 1)];
                int used = 0;
                for (std::size_t l = 0; l < lanes; ++l) {
                    const std::int32_t base = t[l] - static_cast<std::int32_t>(l);
                    int j = 0;
                    while (j < used && m.base[j] != base) ++j;
                    if (j == used) {
                        if (used == segments) continue; // left to the gather
                        m.base[used++] = base;
                    }
                    m.mask[j] = static_cast<Mask>(m.mask[j] | (Mask{1} << l));
                }
                // Unused pieces: piece 0's place with no lanes, so that every piece is moved without
                // a branch on how many there are (blending nothing in, writing back what is there).
                for (int j = used; j < segments; ++j) m.base[j] = m.base[0];
                if (restLanes(m)) {
                    const std::size_t i = v * 18 + static_cast<std::size_t>(q - 1);
                    restMoves_[i / 36] |= std::uint64_t{1} << (i % 36);
                    restSlots_.insert(restSlots_.end(), t, t + lanes);
                }
            }
        restStart_.assign(fullBlocks_ + 1, 0);
        for (std::size_t k = 0; k < fullBlocks_; ++k)
            restStart_[k + 1] = restStart_[k] + static_cast<std::uint32_t>(__builtin_popcountll(restMoves_[k]));
    }

    /// The targets of the lanes of move i (one with rest lanes): restSlots_ in move order.
    const std::int32_t* restSlots(std::size_t i) const
    {
        const std::uint64_t before = restMoves_[i / 36] & ((std::uint64_t{1} << (i % 36)) - 1);
        return &restSlots_[(restStart_[i / 36] + static_cast<std::size_t>(__builtin_popcountll(before))) * lanes];
    }

    /// Lanes of a Move that no piece holds: gathered and scattered through the slot list.
    static Mask restLanes(const Move& m)
    {
        Mask covered = 0;
        for (int j = 0; j < segments; ++j) covered = static_cast<Mask>(covered | m.mask[j]);
        return static_cast<Mask>(allLanes & ~covered);
    }

#if defined(__AVX512F__)
    /// f[t_l] for the `lanes` nodes of one vector, t from its Move (and slot list): each piece is
    /// one unaligned whole-vector load blended in (GCC makes it a merge-masked load; a plain load
    /// and a register blend time the same, x0.99-1.02); the lanes outside a piece lie in the same
    /// buffer (t - l >= stride, t + lanes <= 19 stride), so reading them is safe.
    typename Zmm<R>::V loadVector(const R* __restrict f, const Move* __restrict moves, std::size_t i) const
    {
        using Z = Zmm<R>;
        const Move& m = moves[i];
        auto v = Z::load(f + m.base[0]);
        for (int j = 1; j < segments; ++j) v = Z::blend(m.mask[j], v, Z::load(f + m.base[j]));
        if (m.whole & restFlag) v = Z::gather(v, restLanes(m), restSlots(i), f);
        return v;
    }

    /// f[t_l] = v[l]: the inverse of loadVector. A piece marked `whole` is written as a whole
    /// vector: read, blended, written back, which rewrites its other lanes with what they hold;
    /// partition() marks only pieces whose other lanes no other thread writes in the same half-step.
    /// A move whose pieces are all whole (99 % of them) takes no branch: every piece, used or not,
    /// is read, blended and written (x1.07-1.18 against branching on the number of pieces, which
    /// the pore space makes unpredictable: 60 % of double moves have one piece, 28 % two, 11 % three).
    void storeVector(R* __restrict f, const Move* __restrict moves, std::size_t i, typename Zmm<R>::V v) const
    {
        using Z = Zmm<R>;
        const Move& m = moves[i];
        if ((m.whole & allPieces) == allPieces) {
            for (int j = 0; j < segments; ++j) {
                R* to = f + m.base[j];
                Z::store(to, Z::blend(m.mask[j], Z::load(to), v));
            }
            if (m.whole & restFlag) Z::scatter(f, restLanes(m), restSlots(i), v);
            return;
        }
        for (int j = 0; j < segments; ++j) {
            R* to = f + m.base[j];
            if (m.whole >> j & 1u)
                Z::store(to, Z::blend(m.mask[j], Z::load(to), v));
            else
                Z::storeMasked(to, m.mask[j], v);
        }
        if (m.whole & restFlag) Z::scatter(f, restLanes(m), restSlots(i), v);
    }
#endif

    /// out[l] = f[t_l]: loadVector into the block array (lane by lane without AVX-512).
    void loadVector(const R* __restrict f, const Move* __restrict moves, std::size_t i, R* __restrict out) const
    {
#if defined(__AVX512F__)
        Zmm<R>::store(out, loadVector(f, moves, i));
#else
        const Move& m = moves[i];
        for (int j = 0; j < segments; ++j)
            for (std::size_t l = 0; l < lanes; ++l)
                if (m.mask[j] >> l & 1u) out[l] = f[static_cast<std::ptrdiff_t>(m.base[j]) + static_cast<std::ptrdiff_t>(l)];
        if (const Mask rest = restLanes(m)) {
            const std::int32_t* slot = restSlots(i);
            for (std::size_t l = 0; l < lanes; ++l)
                if (rest >> l & 1u) out[l] = f[slot[l]];
        }
#endif
    }

    /// f[t_l] = in[l]: storeVector from the block array (lane by lane without AVX-512).
    void storeVector(R* __restrict f, const Move* __restrict moves, std::size_t i, const R* __restrict in) const
    {
#if defined(__AVX512F__)
        storeVector(f, moves, i, Zmm<R>::load(in));
#else
        const Move& m = moves[i];
        for (int j = 0; j < segments; ++j)
            for (std::size_t l = 0; l < lanes; ++l)
                if (m.mask[j] >> l & 1u) f[static_cast<std::ptrdiff_t>(m.base[j]) + static_cast<std::ptrdiff_t>(l)] = in[l];
        if (const Mask rest = restLanes(m)) {
            const std::int32_t* slot = restSlots(i);
            for (std::size_t l = 0; l < lanes; ++l)
                if (rest >> l & 1u) f[slot[l]] = in[l];
        }
#endif
    }

    /// Splits the blocks into `team` contiguous chunks, one per thread, and marks the pieces
    /// that may be stored whole: those whose other lanes are padding or slots that nodes of the
    /// same chunk write (one thread, in order, so a read-blend-write keeps their current value).
    /// Every slot is written by exactly one node in the odd half-step: its owner.
    void partition(int team)
    {
        team_ = team;
        const std::size_t blocks = (nodes_ + block - 1) / block;
        chunkStart_.assign(static_cast<std::size_t>(team) + 1, 0);
        for (int c = 0; c <= team; ++c)
            chunkStart_[static_cast<std::size_t>(c)] = blocks * static_cast<std::size_t>(c) / static_cast<std::size_t>(team);
        constexpr std::uint16_t unowned = 0xffff;
        std::vector<std::uint16_t> owner(19 * stride_, unowned); // chunk of the node that writes each slot
        for (int c = 0; c < team; ++c) {
            const auto mine = static_cast<std::uint16_t>(c);
            const std::size_t first = chunkStart_[static_cast<std::size_t>(c)], end = chunkStart_[static_cast<std::size_t>(c) + 1];
            for (std::size_t node = first * block; node < std::min(nodes_, end * block); ++node)
                owner[node] = mine; // the rest population, in place
            for (std::size_t i = 2 * 18 * first; i < 2 * 18 * std::min(fullBlocks_, end); ++i) {
                const Move& m = moves_[i];
                for (int j = 0; j < segments; ++j)
                    for (std::size_t l = 0; l < lanes; ++l)
                        if (m.mask[j] >> l & 1u) owner[static_cast<std::size_t>(m.base[j]) + l] = mine;
                if (const Mask rest = restLanes(m))
                    for (std::size_t l = 0; l < lanes; ++l)
                        if (rest >> l & 1u) owner[static_cast<std::size_t>(restSlots(i)[l])] = mine;
            }
            if (end * block > nodes_) // the partial block
                for (int q = 1; q < 19; ++q)
                    for (std::size_t l = 0; l < nodes_ - fullBlocks_ * block; ++l)
                        owner[static_cast<std::size_t>(tailSlots_[static_cast<std::size_t>(q - 1) * block + l])] = mine;
        }
        for (int c = 0; c < team; ++c)
            for (std::size_t k = chunkStart_[static_cast<std::size_t>(c)]; k < std::min(fullBlocks_, chunkStart_[static_cast<std::size_t>(c) + 1]); ++k)
                for (std::size_t i = 2 * 18 * k; i < 2 * 18 * (k + 1); ++i) {
                    Move& m = moves_[i];
                    m.whole = restLanes(m) ? restFlag : 0;
                    for (int j = 0; j < segments; ++j) {
                        bool whole = true;
                        for (std::size_t l = 0; l < lanes && whole; ++l) {
                            if (m.mask[j] >> l & 1u) continue;
                            const std::uint16_t o = owner[static_cast<std::size_t>(m.base[j]) + l];
                            whole = o == unowned || o == static_cast<std::uint16_t>(c);
                        }
                        if (whole) m.whole = static_cast<std::uint8_t>(m.whole | 1u << j);
                    }
                }
        planFusedSteps();
    }

    /// The blocks the moves of block k touch: every lane of every whole-vector load and store and
    /// every gathered slot, as the first and last block holding them (a slot q * stride + x
    /// belongs to the block of node x).
    std::pair<std::size_t, std::size_t> reach(std::size_t k) const
    {
        std::size_t lo = k, hi = k;
        const auto touch = [&](std::int64_t slot) {
            const std::size_t b = static_cast<std::size_t>(slot) % stride_ / block;
            lo = std::min(lo, b);
            hi = std::max(hi, b);
        };
        if (k >= fullBlocks_) { // the partial block: lane by lane
            for (int q = 1; q < 19; ++q)
                for (std::size_t l = 0; l < nodes_ - fullBlocks_ * block; ++l)
                    touch(tailSlots_[static_cast<std::size_t>(q - 1) * block + l]);
            return {lo, hi};
        }
        for (std::size_t i = 2 * 18 * k; i < 2 * 18 * (k + 1); ++i) {
            const Move& m = moves_[i];
            for (int j = 0; j < segments; ++j) {
                touch(m.base[j]);
                touch(std::int64_t{m.base[j]} + static_cast<std::int64_t>(lanes) - 1);
            }
            if (const Mask rest = restLanes(m))
                for (std::size_t l = 0; l < lanes; ++l)
                    if (rest >> l & 1u) touch(restSlots(i)[l]);
        }
        return {lo, hi};
    }

    /// Chooses fusedSteps()' lag: the reach (in blocks, either way) that 95 % of the blocks whose
    /// moves do not reach across a quarter of the lattice stay within; in cell order about one
    /// z-plane and one row. The others (mostly rows where
    /// the periodic wrap along y or z sends links across the lattice) take their odd steps after
    /// the sweep. A lag covering them all doubles the window, which then falls out of cache
    /// (1.1-1.2x slower on the benchmark pack). Fuses only if every chunk is at least three lags
    /// long (else lag_ = 0: two half-steps, each a sweep of its own).
    void planFusedSteps()
    {
        lag_ = 0;
        const std::size_t blocks = (nodes_ + block - 1) / block;
        if (!fuse_) return;
        std::vector<std::pair<std::size_t, std::size_t>> r(blocks);
        std::vector<std::size_t> spans;
        for (std::size_t k = 0; k < blocks; ++k) {
            r[k] = reach(k);
            const std::size_t span = std::max(k - r[k].first, r[k].second - k);
            if (4 * span < blocks) spans.push_back(span); // not across the lattice
        }
        if (spans.empty()) return;
        const auto covered = static_cast<std::size_t>(0.95 * static_cast<double>(spans.size() - 1));
        std::nth_element(spans.begin(), spans.begin() + static_cast<std::ptrdiff_t>(covered), spans.end());
        const std::size_t lag = std::max<std::size_t>(1, spans[covered]);
        for (int c = 0; c < team_; ++c)
            if (chunkStart_[static_cast<std::size_t>(c) + 1] - chunkStart_[static_cast<std::size_t>(c)] < 3 * lag) return;
        lag_ = lag;
        deferred_.assign(blocks, 0);
        for (int c = 0; c < team_; ++c) {
            const std::size_t s = chunkStart_[static_cast<std::size_t>(c)], e = chunkStart_[static_cast<std::size_t>(c) + 1];
            for (std::size_t k = s; k < e; ++k) {
                // In the sweep, block k's odd step runs after the even steps of blocks up to k + lag
                // and, before the chunk, of the previous chunk's last lag blocks.
                const bool inWindow = k + lag < e && r[k].first + lag >= s && r[k].second <= k + lag;
                deferred_[k] = inWindow ? 0 : 1;
            }
        }
    }

    /// Reads block `begin`'s populations; W = block for a full block (constant trip count), whose
    /// odd half-step moves come from `moves` (2 x 18 of them); a partial block gathers lane by lane.
    template <bool Odd, std::size_t W>
    void gather(const R* __restrict f, std::size_t begin, R (&d)[19][block], std::size_t width = W,
                std::size_t first = 0) const
    {
        const std::size_t count = W ? W : width, fs = stride_;
        const Move* __restrict moves = moves_.data();
#pragma omp simd
        for (std::size_t l = 0; l < count; ++l) d[0][l] = f[begin + l];
        #pragma GCC unroll 19
        for (int q = 1; q < 19; ++q) {
            if constexpr (Odd) {
                const auto o = static_cast<std::size_t>(D3Q19::opposite(q) - 1);
                if constexpr (W != 0) {
                    loadVector(f, moves, first + o, &d[q][0]);
                    loadVector(f, moves, first + 18 + o, &d[q][lanes]);
                } else {
                    const std::int32_t* from = &tailSlots_[o * block];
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
        const Move* __restrict moves = moves_.data();
#pragma omp simd
        for (std::size_t l = 0; l < count; ++l) f[begin + l] = d[0][l];
        #pragma GCC unroll 19
        for (int q = 1; q < 19; ++q) {
            if constexpr (Odd) {
                const auto o = static_cast<std::size_t>(q - 1);
                if constexpr (W != 0) {
                    storeVector(f, moves, first + o, &d[q][0]);
                    storeVector(f, moves, first + 18 + o, &d[q][lanes]);
                } else {
                    const std::int32_t* to = &tailSlots_[o * block];
                    for (std::size_t l = 0; l < count; ++l) f[to[l]] = d[q][l];
                }
            } else {
#pragma omp simd
                for (std::size_t l = 0; l < count; ++l) f[D3Q19::opposite(q) * fs + begin + l] = d[q][l];
            }
        }
    }

    std::size_t nodes_;
    std::size_t stride_;
    CollisionParameters<R> p_;
    AlignedBuffer<R> f_;                ///< f_q - w_q of node n at [q * stride_ + n]
    std::size_t fullBlocks_ = 0;        ///< blocks of `block` nodes (a last partial one is gathered lane by lane)
    int team_ = 0;                      ///< threads the chunks and `whole` marks are made for (0: none yet)
    std::vector<std::size_t> chunkStart_; ///< chunk c: blocks [chunkStart_[c], chunkStart_[c + 1])
    std::vector<Move> moves_;           ///< odd half-step moves of the full blocks
    std::vector<std::uint64_t> restMoves_; ///< per full block: bit i, its move i has lanes no piece holds
    std::vector<std::uint32_t> restStart_; ///< per full block: its first entry in restSlots_
    std::vector<std::int32_t> restSlots_;  ///< their targets, `lanes` per move
    std::vector<std::int32_t> tailSlots_;  ///< AA targets of the partial block, [(q - 1) * block + lane]
    LinkTable central_;                 ///< CLI links
    LinkTable general_;                 ///< Bouzidi links and density planes
    bool hasLinks_ = false;             ///< any link in either table (halfway lattices have none)
    bool pending_ = false;              ///< links to close at the next gather (none before the first step or after setState)
    bool fuse_ = true;                  ///< take an even and an odd half-step in one sweep where the lattice allows
    std::size_t lag_ = 0;               ///< fusedSteps(): odd step of block k after even step of k + lag_ (0: not fused)
    std::vector<std::uint8_t> deferred_; ///< per block: its odd step waits for the end of the sweep
};

} // namespace

void checkStateSize(const std::vector<double>& state, std::size_t nodes)
{
    if (state.size() != 19 * nodes)
        throw InputError("a lattice state of " + std::to_string(state.size()) + " values does not fit this lattice of " +
                         std::to_string(nodes) + " fluid nodes (19 each); it belongs to another geometry or resolution.");
}

template <class R>
std::unique_ptr<Kernel> makeAaKernel(const SparseLattice& lattice, const CollisionParameters<double>& p, bool fuse)
{
    if (lattice.nodeCount() == 0) throw InputError("lattice has no fluid node: every cell is solid.");
    return std::make_unique<AaKernel<R>>(lattice, p, fuse);
}

template std::unique_ptr<Kernel> makeAaKernel<float>(const SparseLattice&, const CollisionParameters<double>&, bool);
template std::unique_ptr<Kernel> makeAaKernel<double>(const SparseLattice&, const CollisionParameters<double>&, bool);

} // namespace packfoam::lbm
