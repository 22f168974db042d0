// The lattice of a permeability run: which cells are solid and which axes wrap, and its sparse
// form (fluid nodes only, in cell order, with a neighbour look-up) as in the indirect
// addressing of Mattila et al. (2007); solid nodes are never stored or updated.
#pragma once

#include "packfoam/core/Voxeliser.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace packfoam::lbm {

/// Cells and their solid flags; a link leaving the grid on a non-periodic axis hits a wall
/// (halfway bounce-back at the box face).
struct LatticeGeometry {
    std::array<int, 3> cells{0, 0, 0};
    std::array<bool, 3> periodic{true, true, true};
    std::vector<std::uint8_t> solid; ///< 1 solid; index i + nx*(j + ny*k)

    /// From a voxel grid with the given periodic axes.
    static LatticeGeometry fromVoxels(const VoxelGrid& grid, std::array<bool, 3> periodic);
    /// An empty (all fluid) lattice.
    static LatticeGeometry empty(std::array<int, 3> cells, std::array<bool, 3> periodic);

    std::size_t cellCount() const
    {
        return static_cast<std::size_t>(cells[0]) * static_cast<std::size_t>(cells[1]) *
               static_cast<std::size_t>(cells[2]);
    }
    std::size_t index(int i, int j, int k) const
    {
        return static_cast<std::size_t>(i) +
               static_cast<std::size_t>(cells[0]) *
                   (static_cast<std::size_t>(j) + static_cast<std::size_t>(cells[1]) * static_cast<std::size_t>(k));
    }
    std::size_t fluidCount() const;
    double porosity() const { return static_cast<double>(fluidCount()) / static_cast<double>(cellCount()); }
    /// Linear index of the cell reached from (i,j,k) along c, wrapped on periodic axes;
    /// nullopt when the link leaves the grid through a wall.
    std::optional<std::size_t> neighbour(int i, int j, int k, const std::array<int, 3>& c) const;
};

/// Why the pore space does not carry flow along an axis, or nullopt if some fluid path
/// joins the first and the last plane (through D3Q19 links).
std::optional<std::string> findPercolationFailure(const LatticeGeometry& geometry, int axis);

/// Fluid nodes only: node n lives in cell cellOfNode[n]; nodeOfCell is -1 for solid cells.
class SparseLattice {
public:
    explicit SparseLattice(const LatticeGeometry& geometry);

    const LatticeGeometry& geometry() const { return geometry_; }
    std::size_t nodeCount() const { return cellOfNode_.size(); }
    const std::vector<std::int32_t>& cellOfNode() const { return cellOfNode_; }
    const std::vector<std::int32_t>& nodeOfCell() const { return nodeOfCell_; }

    /// The AA pattern's in-place target of population q (1..18) leaving node n:
    /// q*stride + neighbour, or opposite(q)*stride + n when the link hits a solid or a wall
    /// (halfway bounce-back). Entry (q-1)*slotStride + n, values checked to fit in int32.
    std::vector<std::int32_t> aaSlots(std::size_t stride, std::size_t slotStride) const;

private:
    LatticeGeometry geometry_;
    std::vector<std::int32_t> cellOfNode_;
    std::vector<std::int32_t> nodeOfCell_;
};

} // namespace packfoam::lbm
