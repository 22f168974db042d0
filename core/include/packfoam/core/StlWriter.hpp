// Triangulated sphere surfaces and binary STL output: icospheres (a subdivided
// icosahedron) for each sphere of a packing, with periodic images, for snappyHexMesh.
// Binary STL layout: 80-byte header, UInt32 count, 50 bytes per triangle (3D Systems, 1989).
#pragma once

#include "packfoam/core/Packing.hpp"
#include "packfoam/core/Vec3.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace packfoam {

/// An indexed triangle surface; each triangle lists its vertices counter-clockwise seen from
/// outside, so cross(b - a, c - a) points outward.
struct TriangleMesh {
    std::vector<Vec3> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// How the icosphere's polyhedron is fitted to the sphere.
enum class SphereFit {
    /// Vertices scaled by a common factor s (slightly above 1: 1.0029 at refinement 3) so that
    /// the polyhedron's volume equals 4/3 pi r^3. The default: the solid volume fraction of a
    /// packing, to which permeability is most sensitive, is then kept exactly.
    equalVolume,
    /// Vertices exactly on the sphere; the polyhedron is inscribed and has less volume.
    inscribed,
};

/// Largest refinement sphereMesh accepts (20 * 4^7 = 327 680 triangles per sphere).
inline constexpr int maxSphereRefinement = 7;

/// A closed icosphere of 20 * 4^refinement triangles and 10 * 4^refinement + 2 vertices,
/// outward winding. InputError unless radius > 0 and 0 <= refinement <= maxSphereRefinement.
TriangleMesh sphereMesh(const Vec3& centre, double radius, int refinement,
                        SphereFit fit = SphereFit::equalVolume);

/// Appends `part` to `into` (vertex indices of `part` shifted); InputError if the vertex or
/// triangle count would exceed the 32-bit range.
void appendMesh(TriangleMesh& into, const TriangleMesh& part);

/// Volume enclosed by a closed, outward-wound mesh (divergence theorem; negative if inward).
double signedVolume(const TriangleMesh& mesh);

/// Writes binary STL (84 + 50 * triangles bytes) atomically; normals from the winding.
/// `solidName` goes into the header (printable, no spaces, at most 64 characters). Throws
/// InputError for a bad name, an out-of-range index or a zero-area triangle; IoError on write.
void writeStlBinary(const std::filesystem::path& file, const TriangleMesh& mesh,
                    const std::string& solidName);

/// The surface of every sphere of the packing as separate closed icospheres (equalVolume).
/// On a periodic axis a sphere that crosses a face also appears shifted by +-L (and by the
/// combinations on two or three axes, near edges and corners), so the solid inside the box
/// is complete; the surface then sticks out of the box by up to one radius on those axes and
/// a mesher must clip it to the box (snappyHexMesh does, through its background mesh).
/// Spheres that touch or overlap give surfaces that touch or intersect: they are not merged.
TriangleMesh packingSurface(const Packing& packing, int refinement);

} // namespace packfoam
