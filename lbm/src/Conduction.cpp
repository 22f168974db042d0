// The conduction solve of Conduction.hpp. Cell-centred finite volumes on the voxels: the current
// through the face of two fluid cells is phi_a - phi_b (unit conductance, sigma_fluid = 1), a face
// on the solid or a side wall carries none, a face on a Dirichlet plane has conductance 2 (the
// plane half a cell away). Writing phi = -x + psi turns the jump (or the planes' drop) into a
// right-hand side and leaves a symmetric positive semi-definite system for psi (constant null
// space of each connected pore where the flow axis is periodic; the right-hand side sums to zero
// over each, so it lies in the range and conjugate gradients from psi = 0 converge), solved by
// Jacobi-preconditioned conjugate gradients (Hestenes & Stiefel 1952; Saad 2003, Algorithm 9.1)
// on a matrix-free operator, on the nodes of each rank's slab (rankLattice), with the potential
// of the nodes next to another rank's exchanged before each product and every dot product
// summed over the ranks.
#include "packfoam/lbm/Conduction.hpp"

#include "Communicator.hpp"
#include "packfoam/core/Error.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace packfoam::lbm {
namespace {

/// The six face neighbours of every own node, slot 2a + 0 towards -a and 2a + 1 towards +a.
constexpr std::int32_t closedFace = -1; ///< solid or a side wall: no current
constexpr std::int32_t planeFace = -2;  ///< a Dirichlet plane on the flow axis, half a cell away
/// Below this many nodes the loops run on one thread (a team's start costs more).
constexpr std::size_t parallelNodes = 65536;
/// The nodes of one partial sum: a rank's sums are taken over these fixed chunks and the chunks'
/// sums added in order, so that they do not depend on the number of threads.
constexpr std::size_t sumChunk = 4096;

/// The pore space of this rank: its own nodes' face neighbours (own or ghost nodes, closedFace
/// or planeFace) and, per neighbouring rank, the own nodes whose potential it reads (send) and
/// the ghost nodes that hold it here (recv), both in whole-lattice cell order.
struct PoreMesh {
    std::size_t owned = 0;
    std::size_t ghosts = 0;
    std::vector<std::int32_t> neighbours;
    struct Neighbour {
        int rank = 0;
        std::vector<std::int32_t> send, recv;
        std::vector<double> sendValues, recvValues;
    };
    std::vector<Neighbour> halo;

    /// The diagonal's weight of own node n: open fluid faces (not to itself) + 2 per plane face.
    double diagonal(std::size_t n) const
    {
        double d = 0;
        for (int s = 0; s < 6; ++s) {
            const std::int32_t m = neighbours[6 * n + static_cast<std::size_t>(s)];
            if (m == planeFace) d += 2;
            else if (m >= 0 && static_cast<std::size_t>(m) != n) d += 1;
        }
        return d;
    }

    /// Copies the owning ranks' values of `v` (own then ghost nodes) into its ghost entries.
    void exchange(std::vector<double>& v)
    {
        if (halo.empty()) return;
        std::vector<comm::Transfer> transfers;
        transfers.reserve(halo.size());
        for (Neighbour& h : halo) {
            for (std::size_t i = 0; i < h.send.size(); ++i) h.sendValues[i] = v[static_cast<std::size_t>(h.send[i])];
            transfers.push_back({h.rank, h.sendValues.data(), h.sendValues.size() * sizeof(double), h.recvValues.data(),
                                 h.recvValues.size() * sizeof(double)});
        }
        comm::exchange(transfers);
        for (const Neighbour& h : halo)
            for (std::size_t i = 0; i < h.recv.size(); ++i) v[static_cast<std::size_t>(h.recv[i])] = h.recvValues[i];
    }
};

/// The distinct nodes of a halo list sorted by (cell, q), in that order.
std::vector<std::int32_t> distinctNodes(const std::vector<std::pair<std::int32_t, int>>& slots)
{
    std::vector<std::int32_t> nodes;
    for (const auto& [node, q] : slots)
        if (nodes.empty() || nodes.back() != node) nodes.push_back(node);
    return nodes;
}

/// This rank's pore mesh on `g`: its nodes those of rankLattice(g) (every fluid cell on one rank).
/// Collective in a parallel run.
PoreMesh poreMesh(const LatticeGeometry& g, int flowAxis)
{
    const SparseLattice lattice = rankLattice(g);
    const std::vector<std::int32_t>& nodeOfCell = lattice.nodeOfCell();
    const std::vector<std::int32_t>& cellOfNode = lattice.cellOfNode();
    PoreMesh mesh;
    mesh.owned = lattice.nodeCount();
    mesh.ghosts = lattice.ghostCount();
    mesh.neighbours.resize(6 * mesh.owned);
    const auto nodes = static_cast<std::ptrdiff_t>(mesh.owned);
    bool missing = false; // a fluid face neighbour that is neither an own node nor a ghost
#pragma omp parallel for schedule(static) if (mesh.owned >= parallelNodes) reduction(|| : missing)
    for (std::ptrdiff_t n = 0; n < nodes; ++n) {
        const auto x = g.coordinates(static_cast<std::size_t>(cellOfNode[static_cast<std::size_t>(n)]));
        for (int a = 0; a < 3; ++a)
            for (int side = 0; side < 2; ++side) {
                std::array<int, 3> c{0, 0, 0};
                c[static_cast<std::size_t>(a)] = side == 0 ? -1 : 1;
                std::int32_t& m = mesh.neighbours[static_cast<std::size_t>(6 * n + 2 * a + side)];
                const auto cell = g.neighbour(x[0], x[1], x[2], c);
                if (!cell) {
                    m = a == flowAxis ? planeFace : closedFace; // a box face that does not wrap
                    continue;
                }
                m = nodeOfCell[*cell]; // closedFace (-1) for a solid cell
                missing = missing || (m < 0 && !g.solid[*cell]);
            }
    }
    if (comm::any(missing)) // every rank throws, or none waits for it
        throw NumericalError("solveConduction: a fluid face neighbour of a rank's node is not among its ghost nodes.");
    for (const HaloNeighbour& h : lattice.halo()) {
        PoreMesh::Neighbour n;
        n.rank = h.rank;
        n.send = distinctNodes(h.border);
        n.recv = distinctNodes(h.ghost);
        n.sendValues.resize(n.send.size());
        n.recvValues.resize(n.recv.size());
        mesh.halo.push_back(std::move(n));
    }
    // Each side's count against the other's: a list out of step would mix up nodes silently.
    std::vector<std::uint64_t> mine(mesh.halo.size()), theirs(mesh.halo.size());
    std::vector<comm::Transfer> counts;
    for (std::size_t i = 0; i < mesh.halo.size(); ++i) {
        mine[i] = mesh.halo[i].send.size();
        counts.push_back({mesh.halo[i].rank, &mine[i], sizeof(std::uint64_t), &theirs[i], sizeof(std::uint64_t)});
    }
    comm::exchange(counts);
    bool mismatch = false;
    for (std::size_t i = 0; i < mesh.halo.size(); ++i) mismatch = mismatch || theirs[i] != mesh.halo[i].recv.size();
    if (comm::any(mismatch))
        throw NumericalError("solveConduction: the ghost nodes of a rank and the border nodes its neighbour sends differ in number.");
    return mesh;
}

/// Sums term(n, s) (which adds its K values into s, and may write node n's entries of vectors)
/// over the nodes [0, count) in chunks of sumChunk, the chunks' sums in order, then over the
/// ranks: the same bits for any thread count, and the same on every rank.
template <std::size_t K, class Term>
std::array<double, K> sumOverNodes(std::size_t count, Term term)
{
    const std::size_t chunks = (count + sumChunk - 1) / sumChunk;
    std::vector<std::array<double, K>> partial(chunks);
    const auto n = static_cast<std::ptrdiff_t>(chunks);
#pragma omp parallel for schedule(static) if (count >= parallelNodes)
    for (std::ptrdiff_t c = 0; c < n; ++c) {
        std::array<double, K> s{};
        const std::size_t first = static_cast<std::size_t>(c) * sumChunk, end = std::min(count, first + sumChunk);
        for (std::size_t i = first; i < end; ++i) term(i, s);
        partial[static_cast<std::size_t>(c)] = s;
    }
    std::array<double, K> total{};
    for (const auto& s : partial)
        for (std::size_t k = 0; k < K; ++k) total[k] += s[k];
    comm::sum(total.data(), K);
    return total;
}

} // namespace

ConductionResult solveConduction(const LatticeGeometry& geometry, const ConductionSettings& settings)
{
    const auto start = std::chrono::steady_clock::now();
    const int flow = settings.flowAxis;
    if (flow < 0 || flow > 2) throw InputError("solveConduction: flow axis " + std::to_string(flow) + " is not 0, 1 or 2.");
    const std::array<int, 3> whole = geometry.wholeCells();
    const bool periodicFlow = geometry.periodic[static_cast<std::size_t>(flow)];
    PoreMesh mesh = poreMesh(geometry, flow);
    const std::size_t nodes = mesh.owned;
    const std::uint64_t fluid = comm::sum(static_cast<std::uint64_t>(nodes));
    if (fluid == 0) throw InputError("solveConduction: the lattice has no fluid cell, so no current can flow.");
    const auto& nb = mesh.neighbours;
    const auto open = [](std::int32_t m) { return m >= 0 || m == planeFace; };

    // psi and the search direction p hold the ghost nodes after the own ones (the operator reads
    // them); the residual r, A p and the inverse diagonal only the own nodes.
    std::vector<double> psi(nodes + mesh.ghosts, 0.0), p(nodes + mesh.ghosts, 0.0), r(nodes), ap(nodes), inverse(nodes);
    // b (= r at psi = 0): moving phi = -x out of each open flow face's current (+1 through the
    // face towards -flow, -1 through the face towards +flow), planes included (conductance 2 over
    // half a cell); Jacobi's inverse diagonal (1 on the identity rows of cells without an open face).
    const std::size_t down = static_cast<std::size_t>(2 * flow), up = down + 1;
    const double bb = sumOverNodes<1>(nodes, [&](std::size_t n, std::array<double, 1>& s) {
        r[n] = (open(nb[6 * n + down]) ? 1.0 : 0.0) - (open(nb[6 * n + up]) ? 1.0 : 0.0);
        const double d = mesh.diagonal(n);
        inverse[n] = d > 0 ? 1 / d : 1;
        s[0] += r[n] * r[n];
    })[0];

    ConductionResult result;
    const long longest = *std::max_element(whole.begin(), whole.end());
    const long maxIterations = settings.maxIterations.value_or(20 * longest + 1000);
    // Stop when |r|^2 < tol^2 |b|^2 (every rank the same sums, so the same decision); b = 0 (no
    // open flow face) is solved by psi = 0.
    const double threshold = std::max(settings.tolerance * settings.tolerance * bb, std::numeric_limits<double>::min());
    double rr = bb;
    if (bb > 0) {
        double rz = sumOverNodes<1>(nodes, [&](std::size_t n, std::array<double, 1>& s) {
            p[n] = inverse[n] * r[n]; // p = z = M^-1 r
            s[0] += r[n] * p[n];
        })[0];
        while (rr >= threshold && result.iterations < maxIterations) {
            mesh.exchange(p);
            // ap = A p, (A psi)_c = sum over open faces g_f (psi_c - psi_n), psi_n = 0 on a plane.
            const double pap = sumOverNodes<1>(nodes, [&](std::size_t n, std::array<double, 1>& s) {
                const double d = mesh.diagonal(n);
                double v = (d == 0 ? 1 : d) * p[n];
                for (std::size_t f = 0; f < 6; ++f) {
                    const std::int32_t m = nb[6 * n + f];
                    if (m >= 0 && static_cast<std::size_t>(m) != n) v -= p[static_cast<std::size_t>(m)];
                }
                ap[n] = v;
                s[0] += p[n] * v;
            })[0];
            ++result.iterations;
            // p.Ap > 0 for any p off the null space; none left means the residual is rounding
            // (a tolerance below what doubles reach): stop there, unconverged.
            if (!(pap > 0)) break;
            const double alpha = rz / pap;
            const std::array<double, 2> sums = sumOverNodes<2>(nodes, [&](std::size_t n, std::array<double, 2>& s) {
                psi[n] += alpha * p[n];
                r[n] -= alpha * ap[n];
                s[0] += r[n] * r[n];
                s[1] += r[n] * r[n] * inverse[n]; // r . z, z = M^-1 r
            });
            rr = sums[0];
            if (rr < threshold) break;
            const double beta = sums[1] / rz;
            rz = sums[1];
#pragma omp parallel for schedule(static) if (nodes >= parallelNodes)
            for (std::size_t n = 0; n < nodes; ++n) p[n] = inverse[n] * r[n] + beta * p[n];
        }
    }
    result.relativeResidual = bb > 0 ? std::sqrt(rr / bb) : 0;
    result.converged = rr < threshold;
    mesh.exchange(psi);

    // The current along the flow through every cross-section: periodic, the L faces above each
    // layer; walled, those and the inlet plane's (L + 1 sections). All carry the same current.
    const double current = sumOverNodes<1>(nodes, [&](std::size_t n, std::array<double, 1>& s) {
        const std::int32_t below = nb[6 * n + down], above = nb[6 * n + up];
        if (above >= 0) s[0] += 1 + psi[n] - psi[static_cast<std::size_t>(above)];
        else if (above == planeFace) s[0] += 1 + 2 * psi[n];
        if (below == planeFace) s[0] += 1 - 2 * psi[n];
    })[0];
    const double length = whole[static_cast<std::size_t>(flow)];
    const double cells = static_cast<double>(whole[0]) * whole[1] * whole[2];
    const double cross = cells / length;
    const double sections = periodicFlow ? length : length + 1;

    result.effectiveConductivity = current / (sections * cross);
    result.porosity = static_cast<double>(fluid) / cells;
    if (!std::isfinite(result.effectiveConductivity))
        throw NumericalError("solveConduction: the effective conductivity is not finite after " +
                             std::to_string(result.iterations) + " conjugate-gradient iterations.");
    // Below this the pore space is joined along the flow only through cell edges or corners
    // (which carry no current between face neighbours): what is left is the solve's residual.
    constexpr double conducting = 1e-8;
    if (result.effectiveConductivity > conducting) {
        result.formationFactor = 1 / result.effectiveConductivity;
        result.electricalTortuosity = std::sqrt(result.formationFactor * result.porosity);
        if (result.porosity < 1) result.archieExponent = -std::log(result.formationFactor) / std::log(result.porosity);
    } else {
        result.formationFactor = std::numeric_limits<double>::infinity();
        result.electricalTortuosity = result.formationFactor;
    }
    // The slowest rank's time, so that every rank returns the same result.
    result.wallTime = comm::max(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    return result;
}

} // namespace packfoam::lbm
