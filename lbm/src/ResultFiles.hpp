// The fields file of a lbmPermeability run (permeabilityJson is public, Permeability.hpp).
#pragma once

#include "packfoam/core/Vec3.hpp"
#include "packfoam/core/Voxeliser.hpp"
#include "packfoam/lbm/Permeability.hpp"

#include <filesystem>

namespace packfoam::lbm {

/// fields.vti: velocity over the Darcy velocity, lattice pressure, the solid flag and the
/// isolated-pore flag (fluid made solid: not joined to inlet and outlet) of every cell of the
/// sample, the lattice starting at `origin` [m].
void writeFields(const std::filesystem::path& file, const VoxelGrid& grid, const PermeabilityResult& r, const Vec3& origin);

} // namespace packfoam::lbm
