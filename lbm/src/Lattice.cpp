// Lattice geometry, percolation check (breadth-first search over D3Q19 links) and the sparse
// fluid-node lattice with the AA pattern's neighbour slots (Bailey et al. 2009).
#include "packfoam/lbm/Lattice.hpp"

#include "packfoam/core/Error.hpp"
#include "packfoam/lbm/D3Q19.hpp"

#include <algorithm>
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

std::optional<std::string> findPercolationFailure(const LatticeGeometry& g, int axis)
{
    const std::size_t n = g.cellCount();
    if (g.fluidCount() == 0) return std::string("every cell is solid");
    // Search from the fluid cells of the first plane without wrapping along `axis`.
    LatticeGeometry open = g;
    open.periodic[axis] = false;
    std::vector<std::uint8_t> seen(n, 0);
    std::vector<std::size_t> queue;
    std::size_t inletCells = 0;
    for (int k = 0; k < g.cells[2]; ++k)
        for (int j = 0; j < g.cells[1]; ++j)
            for (int i = 0; i < g.cells[0]; ++i) {
                const std::array<int, 3> p{i, j, k};
                if (p[axis] != 0) continue;
                const std::size_t c = g.index(i, j, k);
                if (g.solid[c]) continue;
                seen[c] = 1;
                queue.push_back(c);
                ++inletCells;
            }
    if (inletCells == 0) return "the first plane normal to the flow is entirely solid";
    const char axisName = static_cast<char>('x' + axis);
    for (std::size_t head = 0; head < queue.size(); ++head) {
        const std::size_t c = queue[head];
        const int i = static_cast<int>(c % g.cells[0]);
        const int j = static_cast<int>((c / g.cells[0]) % g.cells[1]);
        const int k = static_cast<int>(c / (static_cast<std::size_t>(g.cells[0]) * g.cells[1]));
        const std::array<int, 3> p{i, j, k};
        if (p[axis] == g.cells[axis] - 1) return std::nullopt;
        for (int q = 1; q < D3Q19::q; ++q) {
            const auto m = open.neighbour(i, j, k, D3Q19::c[q]);
            if (!m || g.solid[*m] || seen[*m]) continue;
            seen[*m] = 1;
            queue.push_back(*m);
        }
    }
    return "no fluid path joins the planes " + std::string(1, axisName) + " = 0 and " + std::string(1, axisName) +
           " = " + std::to_string(g.cells[axis] - 1) + " (the " + std::to_string(queue.size()) +
           " fluid cells reached from the inlet plane are closed off)";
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
}

std::vector<std::int32_t> SparseLattice::aaSlots(std::size_t stride, std::size_t slotStride) const
{
    if (19 * stride > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
        throw InputError("lattice of " + std::to_string(nodeCount()) +
                         " fluid nodes needs more than 2^31 populations; lower the resolution.");
    const auto& g = geometry_;
    std::vector<std::int32_t> slots(18 * slotStride, 0);
    const std::size_t nodes = nodeCount();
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

} // namespace packfoam::lbm
