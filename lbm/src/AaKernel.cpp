// The fast kernel: fluid nodes only, the AA pattern in place (Bailey et al. 2009) on one
// structure-of-arrays buffer with padded strides, OpenMP, and populations stored as f_i - w_i
// so that float keeps its digits at Stokes-flow forcing (Lehmann et al. 2022, FluidX3D).
// Interpolated bounce-back (Bouzidi et al. 2001; Ginzburg & d'Humieres 2003) and density planes are a correction of the
// bounced values after each half-step, from the locations the AA pattern left them in.
#include "packfoam/lbm/Kernel.hpp"

#include "packfoam/core/Error.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <utility>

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

template <class R>
class AaKernel final : public Kernel {
public:
    AaKernel(const SparseLattice& lattice, const CollisionParameters<double>& p)
        : nodes_(lattice.nodeCount()), stride_(paddedStride(nodes_, sizeof(R))),
          slotStride_(paddedStride(nodes_, sizeof(std::int32_t))), f_(19 * stride_), slots_(18 * slotStride_)
    {
        p_.omegaPlus = static_cast<R>(p.omegaPlus);
        p_.omegaMinus = static_cast<R>(p.omegaMinus);
        for (int a = 0; a < 3; ++a) p_.force[a] = static_cast<R>(p.force[a]);
        const std::vector<std::int32_t> slots = lattice.aaSlots(stride_, slotStride_);
        R* f = f_.data();
        std::int32_t* s = slots_.data();
        const std::size_t n = nodes_;
        const std::size_t fs = stride_, ss = slotStride_;
        // First touch by the threads that will step these nodes.
#pragma omp parallel for schedule(static) if (n >= parallelNodes)
        for (std::size_t node = 0; node < n; ++node) {
            #pragma GCC unroll 19
            for (int q = 0; q < 19; ++q) f[q * fs + node] = R(0);
            #pragma GCC unroll 19
            for (int q = 0; q < 18; ++q) s[q * ss + node] = slots[q * ss + node];
        }
        buildLinkCorrections(lattice);
    }

    std::vector<double> state() const override
    {
        std::vector<double> out(19 * nodes_);
        for (int q = 0; q < 19; ++q)
            for (std::size_t node = 0; node < nodes_; ++node) out[q * nodes_ + node] = f_.data()[q * stride_ + node];
        return out;
    }

    void setState(const std::vector<double>& state) override
    {
        checkStateSize(state, nodes_);
        for (int q = 0; q < 19; ++q)
            for (std::size_t node = 0; node < nodes_; ++node)
                f_.data()[q * stride_ + node] = static_cast<R>(state[q * nodes_ + node]);
    }

    void advance(long steps) override
    {
        steps += steps % 2;
        for (long s = 0; s < steps; s += 2) {
            evenStep();
            correctLinks(odd_);
            oddStep();
            correctLinks(even_);
        }
    }

    /// Density deviation and velocity of one node, from its stored populations.
    void momentsAt(std::size_t node, R& rhoDev, std::array<R, 3>& u) const
    {
        std::array<R, 19> d;
        const R* f = f_.data();
        #pragma GCC unroll 19
        for (int q = 0; q < 19; ++q) d[q] = f[q * stride_ + node];
        computeMoments(d, p_.force, rhoDev, u);
    }

    FlowMoments moments() const override
    {
        double mx = 0, my = 0, mz = 0, sumSpeed = 0, maxSpeed = 0;
        int bad = 0;
        const std::size_t n = nodes_;
#pragma omp parallel for schedule(static) if (n >= parallelNodes) reduction(+ : mx, my, mz, sumSpeed, bad) reduction(max : maxSpeed)
        for (std::size_t node = 0; node < n; ++node) {
            R rhoDev;
            std::array<R, 3> u;
            momentsAt(node, rhoDev, u);
            const double rho = 1.0 + double(rhoDev);
            mx += rho * double(u[0]);
            my += rho * double(u[1]);
            mz += rho * double(u[2]);
            const double speed = std::sqrt(double(u[0]) * u[0] + double(u[1]) * u[1] + double(u[2]) * u[2]);
            sumSpeed += speed;
            maxSpeed = std::max(maxSpeed, speed);
            if (!std::isfinite(speed) || !std::isfinite(double(rhoDev))) bad += 1;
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
        for (std::size_t node = 0; node < nodes_; ++node) {
            R rhoDev;
            std::array<R, 3> u;
            momentsAt(node, rhoDev, u);
            for (int a = 0; a < 3; ++a) velocity[3 * node + a] = u[a];
            density[node] = 1.0 + double(rhoDev);
        }
    }

    std::size_t nodeCount() const override { return nodes_; }
    double bytesPerNode() const override
    {
        const double links = static_cast<double>(even_.target.size() + odd_.target.size());
        const double central = static_cast<double>(even_.centralTarget.size() + odd_.centralTarget.size());
        return (static_cast<double>(19 * stride_ * sizeof(R) + 18 * slotStride_ * sizeof(std::int32_t)) +
                links * (3 * sizeof(std::int32_t) + 5 * sizeof(R)) + central * (3 * sizeof(std::int32_t) + sizeof(R))) /
               static_cast<double>(nodes_);
    }

private:
    /// Even half-step: read f_q at x, collide, write f*_q into slot opposite(q) of x (contiguous).
    /// Blocks of nodes: one software prefetch per stream and block, then a SIMD loop over the block.
    void evenStep()
    {
        R* __restrict f = f_.data();
        const std::size_t n = nodes_, fs = stride_;
        const CollisionParameters<R> p = p_;
        const std::size_t blocks = (n + block - 1) / block;
#pragma omp parallel for schedule(static) if (n >= parallelNodes)
        for (std::size_t b = 0; b < blocks; ++b) {
            const std::size_t begin = b * block, end = std::min(n, begin + block);
            if (begin + ahead < n) {
                #pragma GCC unroll 19
                for (int q = 0; q < 19; ++q) __builtin_prefetch(&f[q * fs + begin + ahead], 1);
            }
            if (end - begin == block) { // full block: lanes across nodes (SIMD)
                R d[19][block];
                #pragma GCC unroll 19
                for (int q = 0; q < 19; ++q)
#pragma omp simd
                    for (std::size_t l = 0; l < block; ++l) d[q][l] = f[q * fs + begin + l];
                collideTrtLanes<R, static_cast<int>(block)>(d, p);
                #pragma GCC unroll 19
                for (int q = 0; q < 19; ++q)
#pragma omp simd
                    for (std::size_t l = 0; l < block; ++l) f[D3Q19::opposite(q) * fs + begin + l] = d[q][l];
                continue;
            }
            for (std::size_t node = begin; node < end; ++node) {
                std::array<R, 19> d;
                #pragma GCC unroll 19
                for (int q = 0; q < 19; ++q) d[q] = f[q * fs + node];
                collideTrt(d, p);
                #pragma GCC unroll 19
                for (int q = 0; q < 19; ++q) f[D3Q19::opposite(q) * fs + node] = d[q];
            }
        }
    }

    /// Odd half-step: gather f_q from the slot that opposite(q) of x writes to (the neighbour
    /// x - c_q's even-step output, or x's own bounced value), collide, scatter f*_q to the slot
    /// of q. Each node reads and writes the same 19 locations, so nodes never race.
    void oddStep()
    {
        R* __restrict f = f_.data();
        const std::int32_t* __restrict s = slots_.data();
        const std::size_t n = nodes_, ss = slotStride_;
        const CollisionParameters<R> p = p_;
        const std::size_t blocks = (n + block - 1) / block;
#pragma omp parallel for schedule(static) if (n >= parallelNodes)
        for (std::size_t b = 0; b < blocks; ++b) {
            const std::size_t begin = b * block, end = std::min(n, begin + block);
            // Software prefetch ahead on every stream: the slot lists, and the populations
            // that the nodes `ahead` places further on will gather.
            if (begin + 2 * ahead < n) {
                #pragma GCC unroll 19
                for (int q = 1; q < 19; ++q) {
                    __builtin_prefetch(&s[(q - 1) * ss + begin + 2 * ahead]);
                    __builtin_prefetch(&f[s[(q - 1) * ss + begin + ahead]], 1);
                }
            }
            if (end - begin == block) { // full block: gathers and scatters across nodes (SIMD)
                R d[19][block];
#pragma omp simd
                for (std::size_t l = 0; l < block; ++l) d[0][l] = f[begin + l];
                #pragma GCC unroll 19
                for (int q = 1; q < 19; ++q) {
                    const std::int32_t* from = &s[(D3Q19::opposite(q) - 1) * ss + begin];
#pragma omp simd
                    for (std::size_t l = 0; l < block; ++l) d[q][l] = f[from[l]];
                }
                collideTrtLanes<R, static_cast<int>(block)>(d, p);
#pragma omp simd
                for (std::size_t l = 0; l < block; ++l) f[begin + l] = d[0][l];
                #pragma GCC unroll 19
                for (int q = 1; q < 19; ++q) {
                    const std::int32_t* to = &s[(q - 1) * ss + begin];
#pragma omp simd
                    for (std::size_t l = 0; l < block; ++l) f[to[l]] = d[q][l];
                }
                continue;
            }
            for (std::size_t node = begin; node < end; ++node) {
                std::array<std::int32_t, 19> slot;
                slot[0] = static_cast<std::int32_t>(node);
                #pragma GCC unroll 19
                for (int q = 1; q < 19; ++q) slot[q] = s[(q - 1) * ss + node];
                std::array<R, 19> d;
                #pragma GCC unroll 19
                for (int q = 0; q < 19; ++q) d[q] = f[slot[D3Q19::opposite(q)]];
                collideTrt(d, p);
                #pragma GCC unroll 19
                for (int q = 0; q < 19; ++q) f[slot[q]] = d[q];
            }
        }
    }

    /// Corrected links of one phase. General entries: f[target] = a f[target] + b f[upstream] +
    /// b2 f[landed] + c, where f[target] holds the bounced f*_q(x), f[upstream] f*_q(x - c_q)
    /// streamed into x and f[landed] f*_o(x) where it went. Central (CLI) entries, most of them,
    /// need one coefficient: f[target] += kappa (f[upstream] - f[landed]).
    struct LinkCorrections {
        std::vector<std::int32_t> target, upstream, landed;
        std::vector<R> a, b, b2, c;
        std::vector<R> scratch;
        std::vector<std::int32_t> centralTarget, centralUpstream, centralLanded;
        std::vector<R> kappa;
    };

    /// Tables for the two phases: before an even half-step node x reads f_q at q*stride + x and
    /// its f*_q has landed at slot q of x; before an odd one x reads f_q at slot opposite(q) of x
    /// and its f*_q has landed at opposite(q)*stride + x.
    void buildLinkCorrections(const SparseLattice& lattice)
    {
        const std::int32_t* s = slots_.data();
        const auto fs = static_cast<std::int32_t>(stride_);
        const auto ss = static_cast<std::int64_t>(slotStride_);
        // By direction, then node: each table then walks every population stream in order.
        auto links = lattice.specialLinks();
        std::stable_sort(links.begin(), links.end(), [](const auto& u, const auto& v) { return u.q < v.q; });
        for (const auto& l : links) {
            const int q = l.q, o = D3Q19::opposite(q);
            const std::int32_t x = l.node;
            const auto slot = [&](int p) { return s[(p - 1) * ss + x]; };
            const std::array<std::int32_t, 3> evenAt{o * fs + x, q * fs + x, slot(o)}; // target, upstream, landed
            const std::array<std::int32_t, 3> oddAt{slot(q), slot(o), q * fs + x};
            const double dl = l.link.delta;
            if (l.link.kind == BoundaryLink::Kind::Central) { // Ginzburg & d'Humieres (2003), CLI
                const double kappa = (1 - 2 * dl) / (1 + 2 * dl);
                for (auto [t, at] : {std::pair{&even_, evenAt}, std::pair{&odd_, oddAt}}) {
                    t->centralTarget.push_back(at[0]);
                    t->centralUpstream.push_back(at[1]);
                    t->centralLanded.push_back(at[2]);
                    t->kappa.push_back(static_cast<R>(kappa));
                }
                continue;
            }
            double a = 1, b = 0, b2 = 0, c = 0;
            if (l.link.kind == BoundaryLink::Kind::Pressure) {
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
            for (auto [t, at] : {std::pair{&even_, evenAt}, std::pair{&odd_, oddAt}}) {
                t->target.push_back(at[0]);
                t->upstream.push_back(at[1]);
                t->landed.push_back(at[2]);
                t->a.push_back(static_cast<R>(a));
                t->b.push_back(static_cast<R>(b));
                t->b2.push_back(static_cast<R>(b2));
                t->c.push_back(static_cast<R>(c));
            }
        }
        even_.scratch.resize(even_.target.size());
        odd_.scratch.resize(odd_.target.size());
    }

    /// The general entries are gathered first and written last: a Bouzidi link's landed value
    /// can be another link's target. The sources of central entries come from fluid neighbours
    /// and are never targets, so those are updated in one pass.
    void correctLinks(LinkCorrections& t)
    {
        const std::size_t count = t.target.size(), central = t.centralTarget.size();
        if (count + central == 0) return;
        R* __restrict f = f_.data();
        R* __restrict tmp = t.scratch.data();
        const std::int32_t* __restrict ct = t.centralTarget.data();
        const std::int32_t* __restrict cu = t.centralUpstream.data();
        const std::int32_t* __restrict cl = t.centralLanded.data();
        const R* __restrict kappa = t.kappa.data();
#pragma omp parallel if (count + central >= parallelNodes)
        {
#pragma omp for schedule(static) nowait
            for (std::size_t l = 0; l < count; ++l)
                tmp[l] = t.a[l] * f[t.target[l]] + t.b[l] * f[t.upstream[l]] + t.b2[l] * f[t.landed[l]] + t.c[l];
#pragma omp for schedule(static)
            for (std::size_t l = 0; l < central; ++l) f[ct[l]] += kappa[l] * (f[cu[l]] - f[cl[l]]);
#pragma omp for schedule(static)
            for (std::size_t l = 0; l < count; ++l) f[t.target[l]] = tmp[l];
        }
    }

    static constexpr std::size_t block = 64 / sizeof(R) * 2;  ///< nodes per SIMD/prefetch block (two lines)
    static constexpr std::size_t ahead = 2048 / sizeof(R);    ///< prefetch distance: 2 KiB per stream

    std::size_t nodes_;
    std::size_t stride_;
    std::size_t slotStride_;
    CollisionParameters<R> p_;
    AlignedBuffer<R> f_;                ///< f_q - w_q of node n at [q * stride_ + n]
    AlignedBuffer<std::int32_t> slots_; ///< AA targets, [(q-1) * slotStride_ + n]
    LinkCorrections even_;              ///< applied after the odd half-step
    LinkCorrections odd_;               ///< applied after the even half-step
};

} // namespace

void checkStateSize(const std::vector<double>& state, std::size_t nodes)
{
    if (state.size() != 19 * nodes)
        throw InputError("a lattice state of " + std::to_string(state.size()) + " values does not fit this lattice of " +
                         std::to_string(nodes) + " fluid nodes (19 each); it belongs to another geometry or resolution.");
}

template <class R>
std::unique_ptr<Kernel> makeAaKernel(const SparseLattice& lattice, const CollisionParameters<double>& p)
{
    if (lattice.nodeCount() == 0) throw InputError("lattice has no fluid node: every cell is solid.");
    return std::make_unique<AaKernel<R>>(lattice, p);
}

template std::unique_ptr<Kernel> makeAaKernel<float>(const SparseLattice&, const CollisionParameters<double>&);
template std::unique_ptr<Kernel> makeAaKernel<double>(const SparseLattice&, const CollisionParameters<double>&);

} // namespace packfoam::lbm
