// The fast kernel's interpolated links: every link closed by anything but halfway bounce-back
// (Bouzidi et al. 2001; Ginzburg & d'Humieres 2003; anti-bounce-back density planes), closed
// inside the node's own collision from values the node keeps.
#pragma once

#include "packfoam/core/Error.hpp"
#include "packfoam/lbm/D3Q19.hpp"
#include "packfoam/lbm/Lattice.hpp"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace packfoam::lbm::aa {

/// The links of blocks of `Block` nodes, in node order, one rule for the population f_o(x) that
/// comes back along a link x -> x + c_q: f_o(x) = a f*_q(x) + b f_q(x) + b2 f*_o(x) + c, with f*
/// x's post-collision populations and f_q(x) the one streamed in from x - c_q. x's own part is
/// sent at its collision: the bounced population leaves as a f*_q(x) + b2 f*_o(x) + c (send), and
/// b f_q(x) is added when it has arrived, before the next collision (close). So the closure
/// reads only what belongs to x, fuses into the collision and keeps nothing between steps (no
/// separate pass over scattered memory, and no f*_o(x) kept for the next step).
/// Three tables, each with only what its rule needs, so that the cut links of a pack (nearly all
/// CLI) cost no more than CLI's own coefficient:
/// - CLI links (a = 1, b = -b2 = kappa, c = 0) carry one coefficient s. A block's plain CLI links
///   come first (s = kappa), then its under-relaxed ones (Lattice.hpp, cliRelaxedBelow:
///   s = (1 - cliRelaxation) kappa), which are sent as (1 - cliRelaxation) f*_q(x) - s f*_o(x) +
///   cliRelaxation f_o(x), with f_o(x) as closed before the collision, kept from the close to the
///   send of the same block.
/// - Extrapolated links (BoundaryLink::Kind::Extrapolated) are sent as f*_q(x) + v c_q.j*(x) + c.
/// - General links (Bouzidi, density planes) carry a, b, b2 and c.
template <class R, std::size_t Block>
class LinkTables {
public:
    /// `force`: the body force, for the extrapolated links' rho u = j* - F/2.
    void build(const SparseLattice& lattice, std::size_t nodes, const std::array<double, 3>& force)
    {
        const std::size_t blocks = (nodes + Block - 1) / Block;
        for (Table* t : {&central_, &extrapolated_, &general_}) t->blockStart.assign(blocks + 1, 0);
        // The under-relaxed CLI links of the block being filled, appended after its plain ones.
        std::vector<std::pair<std::size_t, int>> relaxed;
        std::vector<R> relaxedS;
        std::size_t block = 0;
        relaxedFrom_.assign(blocks, 0);
        const auto finishBlock = [&] {
            relaxedFrom_[block] = static_cast<std::uint32_t>(central_.to.size());
            for (std::size_t i = 0; i < relaxed.size(); ++i) {
                central_.add(relaxed[i].first, relaxed[i].second);
                central_.b.push_back(relaxedS[i]);
            }
            relaxed.clear();
            relaxedS.clear();
        };
        for (const auto& l : lattice.specialLinks()) { // node order
            const int q = l.q;
            const double dl = l.link.delta;
            const auto node = static_cast<std::size_t>(l.node);
            for (; block < node / Block; ++block) finishBlock();
            double a = 1, b = 0, b2 = 0, c = 0;
            if (l.link.kind == BoundaryLink::Kind::Central) { // Ginzburg & d'Humieres (2003), CLI
                const double kappa = (1 - 2 * dl) / (1 + 2 * dl);
                if (dl < cliRelaxedBelow) {
                    relaxed.emplace_back(node, q);
                    relaxedS.push_back(static_cast<R>((1 - cliRelaxation) * kappa));
                } else {
                    central_.add(node, q);
                    central_.b.push_back(static_cast<R>(kappa));
                }
                continue;
            }
            if (l.link.kind == BoundaryLink::Kind::Extrapolated) {
                // f*_q + beta 3 w_q c_q.(j* - F/2), beta = 1/delta - 2 (Lattice.hpp)
                const double v = (1 / dl - 2) * 3 * D3Q19::w[q];
                extrapolated_.add(node, q);
                extrapolated_.b.push_back(static_cast<R>(v));
                extrapolated_.c.push_back(static_cast<R>(
                    -0.5 * v * (D3Q19::c[q][0] * force[0] + D3Q19::c[q][1] * force[1] + D3Q19::c[q][2] * force[2])));
                continue;
            }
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
            general_.add(node, q);
            general_.a.push_back(static_cast<R>(a));
            general_.b.push_back(static_cast<R>(b));
            general_.b2.push_back(static_cast<R>(b2));
            general_.c.push_back(static_cast<R>(c));
        }
        for (; block < blocks; ++block) finishBlock();
        for (Table* t : {&central_, &extrapolated_, &general_}) t->finish();
        any_ = !central_.to.empty() || !extrapolated_.to.empty() || !general_.to.empty();
        checkSources();
    }

    /// Any link in any table (halfway lattices have none).
    bool any() const { return any_; }

    /// Bytes of the three tables and their block starts.
    double bytes() const
    {
        const auto perBlock = static_cast<double>(4 * central_.blockStart.size() * sizeof(std::uint32_t));
        const auto index = static_cast<double>(2 * sizeof(std::uint16_t));
        return static_cast<double>(central_.to.size()) * (index + sizeof(R)) +
               static_cast<double>(extrapolated_.to.size()) * (index + 2 * sizeof(R)) +
               static_cast<double>(general_.to.size()) * (index + 4 * sizeof(R)) + perBlock;
    }

    /// Closes the pending links of block k on its gathered populations (before collision):
    /// f_o(x) += b f_q(x) (CLI: s f_q(x)), and keeps the CLI links' closed f_o(x) for send()
    /// (every CLI link's, one store each: no slower than a loop of their own for the
    /// under-relaxed ones). The targets within a block are distinct and never a source, so the
    /// loops could be SIMD; they are left scalar: the gathers and scatters within the block cost
    /// more than the scalar loop (docs/benchmarks.md, "The figures behind the kernel's choices").
    /// Extrapolated links have b = 0 and nothing to close.
    [[gnu::always_inline]] void close(std::size_t k, R (&d)[19][Block], bool pending) const
    {
        if (!any_) return;
        R* __restrict dd = &d[0][0];
        R* __restrict kept = kept_;
        const Table& t = central_;
        const std::uint16_t *__restrict to = t.to.data(), *__restrict from = t.from.data();
        const R* __restrict s = t.b.data();
        const std::uint32_t first = t.blockStart[k], end = t.blockStart[k + 1];
        if (!pending) {
            for (std::uint32_t i = relaxedFrom_[k]; i < end; ++i) kept[i - first] = dd[to[i]];
            return;
        }
        for (std::uint32_t i = first; i < end; ++i) {
            const R closed = dd[to[i]] + s[i] * dd[from[i]];
            dd[to[i]] = closed;
            kept[i - first] = closed;
        }
        const Table& g = general_;
        const std::uint16_t *__restrict gto = g.to.data(), *__restrict gfrom = g.from.data();
        const R* __restrict b = g.b.data();
        const std::uint32_t gend = g.blockStart[k + 1];
        for (std::uint32_t i = g.blockStart[k]; i < gend; ++i) dd[gto[i]] += b[i] * dd[gfrom[i]];
    }

    /// After block k collides: each link's bounced population f*_q(x) is sent (the tables'
    /// rules above). The extrapolated links read every post-collision population of their node
    /// and a general link's f*_o row may be another general link's f*_q row (x between two walls
    /// along q), so those are all computed before any is written; a CLI link has a fluid node at
    /// x - c_q, so x has no link along o, and it can write at once, after them.
    [[gnu::always_inline]] void send(std::size_t k, R (&d)[19][Block]) const
    {
        if (!any_) return;
        R* __restrict dd = &d[0][0];
        if (extrapolated_.blockStart[k] != extrapolated_.blockStart[k + 1] ||
            general_.blockStart[k] != general_.blockStart[k + 1])
            sendOthers(k, dd);
        const Table& t = central_;
        const std::uint16_t *__restrict to = t.to.data(), *__restrict from = t.from.data();
        const R* __restrict s = t.b.data();
        const R* __restrict kept = kept_;
        const std::uint32_t first = t.blockStart[k], relaxed = relaxedFrom_[k], end = t.blockStart[k + 1];
        for (std::uint32_t i = first; i < relaxed; ++i) dd[from[i]] -= s[i] * dd[to[i]];
        constexpr R keep = R(1 - cliRelaxation), r = R(cliRelaxation);
        for (std::uint32_t i = relaxed; i < end; ++i)
            dd[from[i]] = keep * dd[from[i]] - s[i] * dd[to[i]] + r * kept[i - first];
    }

private:
    struct Table {
        std::vector<std::uint32_t> blockStart; ///< links of block k: [blockStart[k], blockStart[k+1])
        std::vector<std::uint16_t> to;         ///< o * Block + lane of x: the closed population in the block
        std::vector<std::uint16_t> from;       ///< q * Block + lane of x: f_q, and f*_q after the collision
        /// General: a, b, b2, c. CLI: s in b. Extrapolated: v (the weight of c_q.j*(x)) in b, c.
        std::vector<R> a, b, b2, c;

        void add(std::size_t node, int q)
        {
            blockStart[node / Block + 1] += 1;
            const std::size_t lane = node % Block;
            to.push_back(static_cast<std::uint16_t>(static_cast<std::size_t>(D3Q19::opposite(q)) * Block + lane));
            from.push_back(static_cast<std::uint16_t>(static_cast<std::size_t>(q) * Block + lane));
        }
        void finish()
        {
            for (std::size_t k = 0; k + 1 < blockStart.size(); ++k) blockStart[k + 1] += blockStart[k];
        }
    };

    /// A link that reads f_q(x) must read what streamed in from x - c_q, not a population that
    /// another link of x closes (b != 0 only where x - c_q is fluid, so this holds by construction),
    /// and no population is closed twice; a block's under-relaxed CLI links lie within its own.
    void checkSources() const
    {
        const std::size_t blocks = central_.blockStart.size() - 1;
        bool inside = true;
        for (std::size_t k = 0; k < blocks; ++k) {
            inside = inside && central_.blockStart[k] <= relaxedFrom_[k] && relaxedFrom_[k] <= central_.blockStart[k + 1];
            std::vector<std::uint16_t> targets, sources;
            for (const Table* t : {&central_, &extrapolated_, &general_})
                for (std::uint32_t i = t->blockStart[k]; i < t->blockStart[k + 1]; ++i) {
                    targets.push_back(t->to[i]);
                    if (t != &extrapolated_ && t->b[i] != R(0)) sources.push_back(t->from[i]);
                }
            std::sort(targets.begin(), targets.end());
            const bool twice = std::adjacent_find(targets.begin(), targets.end()) != targets.end();
            const bool crossed = std::any_of(sources.begin(), sources.end(), [&](std::uint16_t v) {
                return std::binary_search(targets.begin(), targets.end(), v);
            });
            if (twice || crossed || !inside)
                throw NumericalError("lattice: an interpolated link reads or closes a population that another "
                                     "link of the same node closes; the wall cuts are inconsistent.");
        }
    }

    /// c_q.c_s for every pair of directions: the weights of c_q.j* in the populations.
    static constexpr std::array<std::array<R, 19>, 19> dots = [] {
        std::array<std::array<R, 19>, 19> t{};
        for (int q = 0; q < 19; ++q)
            for (int s = 0; s < 19; ++s)
                t[q][s] = R(D3Q19::c[q][0] * D3Q19::c[s][0] + D3Q19::c[q][1] * D3Q19::c[s][1] + D3Q19::c[q][2] * D3Q19::c[s][2]);
        return t;
    }();

    /// send() for block k's extrapolated and general links, all computed before any is written.
    /// Out of line, so that its buffer does not sit in the frame of every CLI step
    /// (docs/benchmarks.md, "The figures behind the kernel's choices").
    [[gnu::noinline]] void sendOthers(std::size_t k, R* __restrict dd) const
    {
        R sent[18 * Block];
        std::size_t n = 0;
        {
            const Table& t = extrapolated_;
            const std::uint16_t* __restrict from = t.from.data();
            const R *__restrict v = t.b.data(), *__restrict c = t.c.data();
            for (std::uint32_t i = t.blockStart[k]; i < t.blockStart[k + 1]; ++i) {
                // c_q.j* of the link's node, from its post-collision populations
                const std::size_t q = from[i] / Block, lane = from[i] % Block;
                const std::array<R, 19>& w = dots[q];
                R cj = 0;
                #pragma GCC unroll 18
                for (int s = 1; s < 19; ++s) cj += w[s] * dd[static_cast<std::size_t>(s) * Block + lane];
                sent[n++] = dd[from[i]] + c[i] + v[i] * cj;
            }
        }
        const Table& t = general_;
        const std::uint16_t *__restrict to = t.to.data(), *__restrict from = t.from.data();
        const R *__restrict a = t.a.data(), *__restrict b2 = t.b2.data(), *__restrict c = t.c.data();
        for (std::uint32_t i = t.blockStart[k]; i < t.blockStart[k + 1]; ++i)
            sent[n++] = a[i] * dd[from[i]] + b2[i] * dd[to[i]] + c[i];
        n = 0;
        for (const Table* w : {&extrapolated_, &general_})
            for (std::uint32_t i = w->blockStart[k]; i < w->blockStart[k + 1]; ++i) dd[w->from[i]] = sent[n++];
    }

    static inline thread_local R kept_[18 * Block]; ///< close()'s closed CLI f_o(x), per thread

    Table central_;      ///< CLI links: per block the plain ones, then the under-relaxed ones
    Table extrapolated_; ///< CLI's fallback where x - c_q is not fluid and delta >= 1/2
    Table general_;      ///< Bouzidi links and density planes
    std::vector<std::uint32_t> relaxedFrom_; ///< block k's under-relaxed CLI links: [relaxedFrom_[k], central_.blockStart[k+1])
    bool any_ = false;
};

} // namespace packfoam::lbm::aa
