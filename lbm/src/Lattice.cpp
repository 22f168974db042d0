// Lattice geometry, exact sphere-link cuts for interpolated bounce-back (Bouzidi, Firdaouss &
// Lallemand 2001; Ginzburg & d'Humieres 2003), the pore clusters through D3Q19 links
// (core/PoreClusters) with the isolated ones made solid, and the sparse fluid-node lattice with
// the AA pattern's neighbour slots (Bailey et al. 2009).
#include "packfoam/lbm/Lattice.hpp"

#include "Communicator.hpp"

#include "packfoam/core/Error.hpp"
#include "packfoam/lbm/D3Q19.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace packfoam::lbm {

LatticeGeometry LatticeGeometry::fromVoxels(const VoxelGrid& grid, std::array<bool, 3> periodic)
{
    LatticeGeometry g;
    g.cells = grid.cells;
    g.periodic = periodic;
    g.solid = grid.solid;
    return g;
}

LatticeGeometry LatticeGeometry::empty(std::array<int, 3> cells, std::array<bool, 3> periodic)
{
    LatticeGeometry g;
    g.cells = cells;
    g.periodic = periodic;
    g.solid.assign(g.cellCount(), 0);
    return g;
}

std::size_t LatticeGeometry::fluidCount() const
{
    return static_cast<std::size_t>(std::count(solid.begin(), solid.end(), std::uint8_t{0}));
}

std::optional<std::size_t> LatticeGeometry::neighbour(int i, int j, int k, const std::array<int, 3>& c) const
{
    std::array<int, 3> p{i + c[0], j + c[1], k + c[2]};
    for (int a = 0; a < 3; ++a) {
        if (p[a] >= 0 && p[a] < cells[a]) continue;
        if (!periodic[a]) return std::nullopt;
        p[a] = (p[a] + cells[a]) % cells[a];
    }
    return index(p[0], p[1], p[2]);
}

bool LatticeGeometry::isFluidLink(std::size_t cell, int q) const
{
    const auto p = coordinates(cell);
    const auto m = neighbour(p[0], p[1], p[2], D3Q19::c[q]);
    return m && !solid[*m];
}

BoundaryLink LatticeGeometry::boundaryLink(std::size_t cell, int q) const
{
    BoundaryLink link;
    const auto p = coordinates(cell);
    const auto& c = D3Q19::c[q];
    if (pressurePlanes) {
        const int a = pressurePlanes->axis;
        const int t = p[a] + c[a];
        if (t < 0 || t >= cells[a]) {
            for (int b = 0; b < 3; ++b) {
                const int u = p[b] + c[b];
                if (b != a && (u < 0 || u >= cells[b]) && !periodic[b]) return link; // corner: the side wall wins
            }
            link.kind = BoundaryLink::Kind::Pressure;
            link.rhoDev = t < 0 ? pressurePlanes->inletRhoDev : pressurePlanes->outletRhoDev;
            return link;
        }
    }
    const auto m = neighbour(p[0], p[1], p[2], c);
    if (!m || !solid[*m] || wallCuts.empty()) return link;
    const auto it = std::lower_bound(wallCuts.begin(), wallCuts.end(), std::pair{cell, q}, [](const WallCut& w, const auto& key) {
        return w.cell < key.first || (w.cell == key.first && w.q < key.second);
    });
    if (it == wallCuts.end() || it->cell != cell || it->q != q || it->delta == 0.5) return link;
    link.kind = BoundaryLink::Kind::Bouzidi;
    link.delta = it->delta;
    const auto up = neighbour(p[0], p[1], p[2], D3Q19::c[D3Q19::opposite(q)]);
    link.upstreamFluid = up && !solid[*up];
    if (interpolation == WallInterpolation::Central && link.upstreamFluid) link.kind = BoundaryLink::Kind::Central;
    return link;
}

std::vector<WallCut> computeWallCuts(const Packing& packing, const LatticeGeometry& g, double h)
{
    // Candidates (cell * 19 + q, t) from every sphere image near the grid, then the smallest t per link.
    std::vector<std::pair<std::uint64_t, double>> candidates;
    const Box& box = packing.box;
    for (const Sphere& sphere : packing.spheres) {
        std::array<std::array<int, 3>, 3> shifts{};
        std::array<int, 3> count{};
        for (int a = 0; a < 3; ++a) {
            shifts[a][count[a]++] = 0;
            if (!(box.periodic[a] || g.periodic[a])) continue;
            const double L = box.length[a], reach = sphere.radius + 1.5 * h;
            if (sphere.centre[a] - reach < 0) shifts[a][count[a]++] = 1;
            if (sphere.centre[a] + reach > L) shifts[a][count[a]++] = -1;
        }
        const double r = sphere.radius, r2 = r * r;
        for (int ix = 0; ix < count[0]; ++ix)
            for (int iy = 0; iy < count[1]; ++iy)
                for (int iz = 0; iz < count[2]; ++iz) {
                    const Vec3 centre{sphere.centre.x + shifts[0][ix] * box.length.x,
                                      sphere.centre.y + shifts[1][iy] * box.length.y,
                                      sphere.centre.z + shifts[2][iz] * box.length.z};
                    // Fluid cells whose centre is within one link (sqrt 2 h) of the sphere.
                    std::array<int, 3> lo{}, hi{};
                    for (int a = 0; a < 3; ++a) {
                        lo[a] = std::max(0, static_cast<int>(std::floor((centre[a] - r) / h - 2)));
                        hi[a] = std::min(g.cells[a] - 1, static_cast<int>(std::ceil((centre[a] + r) / h + 1)));
                    }
                    for (int k = lo[2]; k <= hi[2]; ++k)
                        for (int j = lo[1]; j <= hi[1]; ++j)
                            for (int i = lo[0]; i <= hi[0]; ++i) {
                                const std::size_t cell = g.index(i, j, k);
                                if (g.solid[cell]) continue;
                                const Vec3 x0{(i + 0.5) * h - centre.x, (j + 0.5) * h - centre.y, (k + 0.5) * h - centre.z};
                                const double c0 = dot(x0, x0) - r2;
                                if (c0 > 4 * h * (r + h)) continue; // farther than sqrt(2) h from the surface
                                for (int q = 1; q < D3Q19::q; ++q) {
                                    const auto m = g.neighbour(i, j, k, D3Q19::c[q]);
                                    if (!m || !g.solid[*m]) continue;
                                    // |x0 + t d|^2 = r^2 with d = c_q h: the first root in [0, 1].
                                    const Vec3 d{D3Q19::c[q][0] * h, D3Q19::c[q][1] * h, D3Q19::c[q][2] * h};
                                    const double a2 = dot(d, d), b = dot(x0, d);
                                    const double disc = b * b - a2 * c0;
                                    if (disc < 0) continue;
                                    const double t = (-b - std::sqrt(disc)) / a2;
                                    if (t < -1e-12 || t > 1 + 1e-12) continue;
                                    candidates.emplace_back(static_cast<std::uint64_t>(cell) * 19 + static_cast<std::uint64_t>(q),
                                                            std::clamp(t, 1e-3, 1.0));
                                }
                            }
                }
    }
    std::sort(candidates.begin(), candidates.end());
    std::vector<WallCut> cuts;
    for (std::size_t n = 0; n < candidates.size(); ++n) {
        if (n > 0 && candidates[n].first == candidates[n - 1].first) continue; // sorted: the first is the smallest t
        cuts.push_back({static_cast<std::size_t>(candidates[n].first / 19), static_cast<int>(candidates[n].first % 19),
                        candidates[n].second});
    }
    return cuts;
}

PoreClusters findPoreClusters(const LatticeGeometry& g, int axis)
{
    return labelPoreClusters(g.cells, g.solid, g.periodic, axis, PoreConnectivity::FacesAndEdges);
}

std::string percolationFailure(const PoreClusters& clusters, const LatticeGeometry& g)
{
    if (clusters.count() == 0) return "every cell is solid";
    const std::string axis(1, static_cast<char>('x' + clusters.axis));
    const std::string last = std::to_string(g.cells[clusters.axis] - 1);
    std::size_t largest = 0, inlet = 0;
    for (std::size_t c = 0; c < clusters.count(); ++c) {
        largest = std::max(largest, clusters.size[c]);
        if (clusters.touches[c][0]) inlet += clusters.size[c];
    }
    const std::string found = " (" + std::to_string(clusters.count()) + " fluid clusters, the largest of " +
                              std::to_string(largest) + " cells)";
    if (clusters.throughWrap)
        return "no fluid cluster joins its own image one period along " + axis + " through the periodic faces " +
               axis + " = 0 and " + axis + " = " + last + found;
    if (inlet == 0) return "the first plane normal to the flow is entirely solid";
    return "no fluid path joins the planes " + axis + " = 0 and " + axis + " = " + last + " (the " +
           std::to_string(inlet) + " fluid cells reached from the inlet plane are closed off)";
}

std::size_t removeIsolatedPores(LatticeGeometry& g, const PoreClusters& clusters)
{
    if (clusters.cellCount() != g.cellCount())
        throw InputError("removeIsolatedPores: clusters of " + std::to_string(clusters.cellCount()) +
                         " cells for a lattice of " + std::to_string(g.cellCount()) + ".");
    std::size_t removed = 0;
    for (std::size_t c = 0; c < g.cellCount(); ++c) {
        const std::int32_t label = clusters.label[c];
        if (label == PoreClusters::solidCell || clusters.percolating[static_cast<std::size_t>(label)]) continue;
        g.solid[c] = 1;
        ++removed;
    }
    if (removed > 0)
        std::erase_if(g.wallCuts, [&](const WallCut& cut) { return g.solid[cut.cell] != 0; });
    return removed;
}

SparseLattice::SparseLattice(const LatticeGeometry& geometry) : geometry_(geometry)
{
    const std::size_t n = geometry_.cellCount();
    if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        throw InputError("lattice of " + std::to_string(n) + " cells is larger than 2^31; lower the resolution.");
    nodeOfCell_.assign(n, -1);
    cellOfNode_.reserve(geometry_.fluidCount());
    for (std::size_t c = 0; c < n; ++c)
        if (!geometry_.solid[c]) {
            nodeOfCell_[c] = static_cast<std::int32_t>(cellOfNode_.size());
            cellOfNode_.push_back(static_cast<std::int32_t>(c));
        }
    owned_ = cellOfNode_.size();
}

int SlabDecomposition::owner(int layer) const
{
    return static_cast<int>(std::upper_bound(start.begin(), start.end(), layer) - start.begin()) - 1;
}

SlabDecomposition balancedSlabs(const LatticeGeometry& g, int axis, int ranks, int rank)
{
    const int layers = g.cells[axis];
    if (ranks > layers)
        throw InputError(std::to_string(ranks) + " ranks for a lattice of " + std::to_string(layers) + " layers along " +
                         std::string(1, static_cast<char>('x' + axis)) + ": each rank needs at least one layer; run on at most " +
                         std::to_string(layers) + " ranks.");
    std::vector<double> fluid(static_cast<std::size_t>(layers) + 1, 0.0); // fluid cells below each layer
    for (std::size_t c = 0; c < g.cellCount(); ++c)
        if (!g.solid[c]) fluid[static_cast<std::size_t>(g.coordinates(c)[axis]) + 1] += 1;
    for (int l = 0; l < layers; ++l) fluid[static_cast<std::size_t>(l) + 1] += fluid[static_cast<std::size_t>(l)];
    SlabDecomposition d;
    d.axis = axis;
    d.rank = rank;
    d.start.assign(static_cast<std::size_t>(ranks) + 1, layers);
    d.start[0] = 0;
    for (int r = 1; r < ranks; ++r) {
        // The first layer boundary at or above r/N of the fluid, at least one layer past the last
        // start and leaving one layer for each rank after it.
        const double target = fluid.back() * r / ranks;
        int l = static_cast<int>(std::lower_bound(fluid.begin(), fluid.end(), target) - fluid.begin());
        if (l > 0 && target - fluid[static_cast<std::size_t>(l) - 1] < fluid[static_cast<std::size_t>(l)] - target) --l;
        d.start[static_cast<std::size_t>(r)] = std::clamp(l, d.start[static_cast<std::size_t>(r) - 1] + 1, layers - (ranks - r));
    }
    return d;
}

SparseLattice::SparseLattice(const LatticeGeometry& geometry, const SlabDecomposition& slabs) : geometry_(geometry)
{
    const std::size_t n = geometry_.cellCount();
    if (n > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        throw InputError("lattice of " + std::to_string(n) + " cells is larger than 2^31; lower the resolution.");
    const int axis = slabs.axis, first = slabs.start[static_cast<std::size_t>(slabs.rank)],
              end = slabs.start[static_cast<std::size_t>(slabs.rank) + 1];
    const auto& g = geometry_;
    // Ghosts: fluid cells of the layers just outside the slab (wrapped where the axis is
    // periodic) that a D3Q19 link of an own fluid cell reaches.
    nodeOfCell_.assign(n, -1);
    std::vector<std::uint8_t> ghost(n, 0);
    for (std::size_t c = 0; c < n; ++c) {
        if (g.solid[c]) continue;
        const auto p = g.coordinates(c);
        if (p[axis] < first || p[axis] >= end) continue;
        nodeOfCell_[c] = static_cast<std::int32_t>(cellOfNode_.size());
        cellOfNode_.push_back(static_cast<std::int32_t>(c));
        if (p[axis] != first && p[axis] != end - 1) continue;
        for (int q = 1; q < D3Q19::q; ++q) {
            const auto m = g.neighbour(p[0], p[1], p[2], D3Q19::c[q]);
            if (!m || g.solid[*m]) continue;
            const int layer = g.coordinates(*m)[axis];
            if (layer < first || layer >= end) ghost[*m] = 1;
        }
    }
    owned_ = cellOfNode_.size();
    for (std::size_t c = 0; c < n; ++c)
        if (ghost[c]) {
            nodeOfCell_[c] = static_cast<std::int32_t>(cellOfNode_.size());
            cellOfNode_.push_back(static_cast<std::int32_t>(c));
        }
    // Only the wall cuts of own cells are ever consulted (boundaryLink of own nodes).
    std::erase_if(geometry_.wallCuts, [&](const WallCut& w) {
        const int layer = geometry_.coordinates(w.cell)[axis];
        return layer < first || layer >= end;
    });
    buildHalo(slabs);
}

void SparseLattice::buildHalo(const SlabDecomposition& slabs)
{
    const auto& g = geometry_;
    const int axis = slabs.axis;
    const auto ownerOf = [&](std::size_t cell) { return slabs.owner(g.coordinates(cell)[axis]); };
    // (global cell, q, node) per neighbouring rank; a slot (x, q) crosses to rank r when the node
    // x - c_q, which reads it in the odd half-step and writes it there, is r's and x is not.
    std::vector<std::vector<std::array<std::int64_t, 3>>> border(static_cast<std::size_t>(slabs.ranks())),
        ghosts(static_cast<std::size_t>(slabs.ranks()));
    for (std::size_t node = 0; node < cellOfNode_.size(); ++node) {
        const auto cell = static_cast<std::size_t>(cellOfNode_[node]);
        const auto p = g.coordinates(cell);
        const bool own = node < owned_;
        if (own) {
            const int layer = p[axis];
            const int first = slabs.start[static_cast<std::size_t>(slabs.rank)];
            if (layer != first && layer != slabs.start[static_cast<std::size_t>(slabs.rank) + 1] - 1) continue;
        }
        for (int q = 1; q < D3Q19::q; ++q) {
            const auto m = g.neighbour(p[0], p[1], p[2], D3Q19::c[D3Q19::opposite(q)]); // x - c_q
            if (!m || g.solid[*m]) continue;
            const int r = ownerOf(*m);
            const std::array<std::int64_t, 3> entry{static_cast<std::int64_t>(cell), q, static_cast<std::int64_t>(node)};
            if (own && r != slabs.rank) border[static_cast<std::size_t>(r)].push_back(entry);
            else if (!own && r == slabs.rank) ghosts[static_cast<std::size_t>(ownerOf(cell))].push_back(entry);
        }
    }
    for (int r = 0; r < slabs.ranks(); ++r) {
        auto& b = border[static_cast<std::size_t>(r)];
        auto& h = ghosts[static_cast<std::size_t>(r)];
        if (b.empty() && h.empty()) continue;
        std::sort(b.begin(), b.end());
        std::sort(h.begin(), h.end());
        HaloNeighbour neighbour;
        neighbour.rank = r;
        for (const auto& e : b) neighbour.border.emplace_back(static_cast<std::int32_t>(e[2]), static_cast<int>(e[1]));
        for (const auto& e : h) neighbour.ghost.emplace_back(static_cast<std::int32_t>(e[2]), static_cast<int>(e[1]));
        halo_.push_back(std::move(neighbour));
    }
}

std::vector<std::int32_t> SparseLattice::aaSlots(std::size_t stride, std::size_t slotStride) const
{
    if (19 * stride > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        throw InputError("lattice of " + std::to_string(nodeCount()) +
                         " fluid nodes needs more than 2^31 populations; lower the resolution.");
    const auto& g = geometry_;
    std::vector<std::int32_t> slots(18 * slotStride, 0);
    const std::size_t nodes = nodeCount();
    if (slotStride < nodes) throw InputError("aaSlots: slot stride below the node count.");
#pragma omp parallel for schedule(static)
    for (std::size_t node = 0; node < nodes; ++node) {
        const std::size_t c = static_cast<std::size_t>(cellOfNode_[node]);
        const int i = static_cast<int>(c % g.cells[0]);
        const int j = static_cast<int>((c / g.cells[0]) % g.cells[1]);
        const int k = static_cast<int>(c / (static_cast<std::size_t>(g.cells[0]) * g.cells[1]));
        for (int q = 1; q < D3Q19::q; ++q) {
            const auto m = g.neighbour(i, j, k, D3Q19::c[q]);
            std::size_t target;
            if (m && !g.solid[*m])
                target = static_cast<std::size_t>(q) * stride + static_cast<std::size_t>(nodeOfCell_[*m]);
            else
                target = static_cast<std::size_t>(D3Q19::opposite(q)) * stride + node; // halfway bounce-back
            slots[static_cast<std::size_t>(q - 1) * slotStride + node] = static_cast<std::int32_t>(target);
        }
    }
    return slots;
}

std::vector<SparseLattice::SpecialLink> SparseLattice::specialLinks() const
{
    std::vector<SpecialLink> links;
    const auto& g = geometry_;
    if (g.wallCuts.empty() && !g.pressurePlanes) return links;
    for (std::size_t node = 0; node < nodeCount(); ++node) {
        const auto cell = static_cast<std::size_t>(cellOfNode_[node]);
        for (int q = 1; q < D3Q19::q; ++q) {
            if (g.isFluidLink(cell, q)) continue;
            const BoundaryLink link = g.boundaryLink(cell, q);
            if (link.kind != BoundaryLink::Kind::Halfway) links.push_back({static_cast<std::int32_t>(node), q, link});
        }
    }
    return links;
}


namespace {

/// The axis a parallel run is cut along: the longest (its slabs have the smallest faces), z on
/// a tie (the slowest in cell order, so that each rank's nodes are one range of cells).
int decompositionAxis(const LatticeGeometry& g)
{
    int axis = 2;
    for (int a = 1; a >= 0; --a)
        if (g.cells[a] > g.cells[axis]) axis = a;
    return axis;
}

} // namespace

SparseLattice rankLattice(const LatticeGeometry& geometry)
{
    if (!comm::distributed()) return SparseLattice(geometry);
    SparseLattice lattice(geometry, balancedSlabs(geometry, decompositionAxis(geometry), comm::size(), comm::rank()));
    if (comm::any(lattice.nodeCount() == 0))
        throw InputError("a rank's slab of the lattice holds no fluid node; run on fewer ranks.");
    return lattice;
}

} // namespace packfoam::lbm
