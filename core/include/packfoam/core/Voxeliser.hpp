// Voxelisation of a sphere packing on a uniform grid of cubic cells: a cell is solid when its
// centre lies inside a sphere or one of its periodic images (the staircase geometry of the
// lattice Boltzmann method, cf. Lin et al. 2022, Section 5), plus a supersampled solid fraction
// (voxel images are read and written by VoxelImage.hpp).
#pragma once

#include "packfoam/core/Packing.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace packfoam {

/// Cubic cells of edge `spacing` covering the box from the origin; cell (i,j,k) has its
/// centre at ((i+½)h, (j+½)h, (k+½)h).
struct VoxelGrid {
    std::array<int, 3> cells{0, 0, 0};
    double spacing = 0;               ///< cell edge [m]
    std::vector<std::uint8_t> solid;  ///< 1 solid, 0 fluid; index i + nx*(j + ny*k)

    /// Linear index of cell (i, j, k).
    std::size_t index(int i, int j, int k) const
    {
        return static_cast<std::size_t>(i) +
               static_cast<std::size_t>(cells[0]) *
                   (static_cast<std::size_t>(j) + static_cast<std::size_t>(cells[1]) * static_cast<std::size_t>(k));
    }
    std::size_t cellCount() const
    {
        return static_cast<std::size_t>(cells[0]) * static_cast<std::size_t>(cells[1]) *
               static_cast<std::size_t>(cells[2]);
    }
    /// Fraction of cells that are fluid.
    double porosity() const;
};

/// Voxelises `packing` with `cellsAlongLongestEdge` cells on the longest box edge:
/// spacing = longest edge / N, cells_i = round(L_i / spacing). Each sphere marks only the
/// cells of its bounding box (and of its periodic images on periodic axes).
/// Throws InputError when N < 1 or the grid would exceed 2^31 cells.
VoxelGrid voxelise(const Packing& packing, int cellsAlongLongestEdge);

/// Layers of the grid voxelise() gives, along `axis`: out layer l is that grid's layer
/// (firstLayer + l) modulo its layers (firstLayer may be negative), `count` of them, each cell
/// exactly as voxelise() labels it; what a parallel rank's part of the box is. Throws as
/// voxelise() does, and InputError when count is not in [1, layers].
VoxelGrid voxeliseLayers(const Packing& packing, int cellsAlongLongestEdge, int axis, int firstLayer, int count);

/// Solid volume fraction of every cell of `grid`, estimated from supersample^3 regularly
/// placed points per cell (union of spheres and their periodic images). supersample in [1, 6];
/// 1 reproduces grid.solid. Throws InputError otherwise.
std::vector<float> solidFraction(const Packing& packing, const VoxelGrid& grid, int supersample);

} // namespace packfoam
