// VTK XML writers for ParaView: a packing as PolyData vertices (.vtp, shown as spheres
// with the Glyph filter) and cell fields on a regular grid as ImageData (.vti).
// Format: VTK XML file formats (Kitware, "VTK File Formats"), appended raw binary data.
#pragma once

#include "packfoam/core/Packing.hpp"
#include "packfoam/core/Vec3.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

namespace packfoam {

/// One cell-data array of a .vti file: `components` values per cell, cell-major
/// (all components of cell 0, then cell 1, ...), cells ordered i + nx*(j + ny*k).
struct VtkArray {
    std::string name;
    int components = 1;
    std::variant<std::vector<std::uint8_t>, std::vector<float>, std::vector<double>> data;
};

/// Writes the packing as VTK PolyData: one point and one vertex cell per sphere, point data
/// "radius" and "diameter" (Float64, metres). Written atomically; IoError if it cannot be
/// written, InputError for a sphere with a non-finite centre or a radius that is not > 0.
void writeVtpSpheres(const std::filesystem::path& file, const Packing& packing);

/// Writes VTK ImageData of cells[0] x cells[1] x cells[2] cells of size `spacing` whose
/// lowest corner is `origin`, with the given cell data. Throws InputError when a dimension
/// is < 1, a spacing is not > 0, an array has no name, a duplicate name, components < 1
/// or a size other than cells * components; IoError if the file cannot be written.
void writeVti(const std::filesystem::path& file, std::array<int, 3> cells, Vec3 spacing,
              Vec3 origin, const std::vector<VtkArray>& cellData);

} // namespace packfoam
