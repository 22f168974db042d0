// VTK XML writers for ParaView: a packing as PolyData vertices (.vtp, shown as spheres
// with the Glyph filter), cell fields on a regular grid as ImageData (.vti), and a grid written
// in pieces (one .vti each) with the parallel file that joins them (PImageData, .pvti).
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

/// Writes one piece of an image written in pieces: the cells [offset, offset + cells) of an
/// image whose cell (0, 0, 0) has its lowest corner at `origin`, as a .vti whose extent is that
/// of the piece in the whole image's point indices (offset[d] to offset[d] + cells[d]; adjacent
/// pieces share their boundary plane of points), as VTK's parallel readers expect. With offset
/// (0, 0, 0) the file is writeVti's byte for byte. Throws as writeVti, and InputError for a
/// negative offset.
void writeVtiPiece(const std::filesystem::path& file, std::array<int, 3> cells, std::array<int, 3> offset,
                   Vec3 spacing, Vec3 origin, const std::vector<VtkArray>& cellData);

/// One piece of a .pvti: its cells [offset, offset + cells) of the whole image and the .vti that
/// holds them (writeVtiPiece), a path relative to the folder of the .pvti.
struct VtiPiece {
    std::array<int, 3> offset{0, 0, 0};
    std::array<int, 3> cells{0, 0, 0};
    std::string source;
};

/// Writes the PImageData file (.pvti) that joins `pieces` into an image of wholeCells cells:
/// the whole extent, origin and spacing, the cell arrays every piece holds (`cellData`: their
/// names, components and types; the values are not read) and each piece's extent and file.
/// Throws InputError unless the pieces tile the whole image (each inside it with at least one
/// cell per axis, none overlapping another, their cells adding up to the whole's), for a source
/// that is empty or absolute, and as writeVti for the geometry and the arrays' names;
/// IoError if the file cannot be written.
void writePvti(const std::filesystem::path& file, std::array<int, 3> wholeCells, Vec3 spacing, Vec3 origin,
               const std::vector<VtkArray>& cellData, const std::vector<VtiPiece>& pieces);

} // namespace packfoam
