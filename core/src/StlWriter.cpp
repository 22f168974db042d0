// Icosphere surfaces of sphere packings and binary STL output. The icosphere is the regular
// icosahedron with each triangle split into four, new vertices projected onto the sphere;
// the enclosed volume follows from the divergence theorem, V = sum a . (b x c) / 6.
#include "packfoam/core/StlWriter.hpp"

#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <utility>

namespace packfoam {

namespace {

/// The unit icosahedron, each face wound so that its normal points away from the origin.
TriangleMesh unitIcosahedron()
{
    const double phi = (1 + std::sqrt(5.0)) / 2;
    TriangleMesh m;
    // The 12 vertices are the cyclic permutations of (0, +-1, +-phi).
    for (double s1 : {-1.0, 1.0})
        for (double s2 : {-phi, phi}) {
            m.vertices.push_back({0, s1, s2});
            m.vertices.push_back({s1, s2, 0});
            m.vertices.push_back({s2, 0, s1});
        }
    for (Vec3& v : m.vertices) v *= 1 / norm(v);
    // Faces are the triples of mutually adjacent vertices (edge length 2 before scaling).
    const double edge2 = 4 / (1 + phi * phi); // squared edge length on the unit sphere
    auto adjacent = [&](std::uint32_t a, std::uint32_t b) {
        const Vec3 d = m.vertices[a] - m.vertices[b];
        return std::abs(dot(d, d) - edge2) < 1e-9;
    };
    for (std::uint32_t a = 0; a < 12; ++a)
        for (std::uint32_t b = a + 1; b < 12; ++b)
            for (std::uint32_t c = b + 1; c < 12; ++c)
                if (adjacent(a, b) && adjacent(b, c) && adjacent(a, c)) {
                    const Vec3& va = m.vertices[a];
                    const Vec3 normal = cross(m.vertices[b] - va, m.vertices[c] - va);
                    if (dot(normal, va) > 0) m.triangles.push_back({a, b, c});
                    else m.triangles.push_back({a, c, b});
                }
    return m;
}

/// Splits every triangle into four; midpoints are shared between neighbours and put on the
/// unit sphere, so the mesh stays closed and keeps its winding.
TriangleMesh subdivide(const TriangleMesh& m)
{
    TriangleMesh out;
    out.vertices = m.vertices;
    out.triangles.reserve(4 * m.triangles.size());
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoint;
    auto mid = [&](std::uint32_t a, std::uint32_t b) {
        const auto key = std::minmax(a, b);
        const auto [it, inserted] =
            midpoint.try_emplace(key, static_cast<std::uint32_t>(out.vertices.size()));
        if (inserted) {
            const Vec3 p = out.vertices[a] + out.vertices[b];
            out.vertices.push_back(p * (1 / norm(p)));
        }
        return it->second;
    };
    for (const auto& [a, b, c] : m.triangles) {
        const std::uint32_t ab = mid(a, b), bc = mid(b, c), ca = mid(c, a);
        out.triangles.push_back({a, ab, ca});
        out.triangles.push_back({ab, b, bc});
        out.triangles.push_back({ca, bc, c});
        out.triangles.push_back({ab, bc, ca});
    }
    return out;
}

void putLittleEndian(std::ostream& os, auto value)
{
    char raw[sizeof(value)];
    std::memcpy(raw, &value, sizeof(value));
    if constexpr (std::endian::native == std::endian::big) std::reverse(raw, raw + sizeof(value));
    os.write(raw, sizeof(value));
}

} // namespace

TriangleMesh sphereMesh(const Vec3& centre, double radius, int refinement, SphereFit fit)
{
    if (!std::isfinite(radius) || !(radius > 0))
        throw InputError("sphereMesh: radius " + formatNumber(radius) +
                         " is not allowed; a finite radius > 0 is required.");
    if (refinement < 0 || refinement > maxSphereRefinement)
        throw InputError("sphereMesh: refinement " + std::to_string(refinement) +
                         " is outside 0.." + std::to_string(maxSphereRefinement) +
                         " (20 * 4^refinement triangles per sphere); choose a value in that range.");
    TriangleMesh m = unitIcosahedron();
    for (int level = 0; level < refinement; ++level) m = subdivide(m);
    double scale = radius;
    if (fit == SphereFit::equalVolume)
        scale *= std::cbrt(4.0 / 3.0 * std::numbers::pi / signedVolume(m));
    for (Vec3& v : m.vertices) v = centre + v * scale;
    return m;
}

void appendMesh(TriangleMesh& into, const TriangleMesh& part)
{
    constexpr std::size_t limit = std::numeric_limits<std::uint32_t>::max();
    if (into.vertices.size() + part.vertices.size() > limit ||
        into.triangles.size() + part.triangles.size() > limit)
        throw InputError("appendMesh: the surface would have more than 2^32 - 1 vertices or "
                         "triangles, more than binary STL holds; lower the refinement.");
    const auto shift = static_cast<std::uint32_t>(into.vertices.size());
    into.vertices.insert(into.vertices.end(), part.vertices.begin(), part.vertices.end());
    for (const auto& [a, b, c] : part.triangles)
        into.triangles.push_back({a + shift, b + shift, c + shift});
}

double signedVolume(const TriangleMesh& mesh)
{
    // Relative to the first vertex, which keeps round-off small for meshes far from 0.
    if (mesh.vertices.empty()) return 0;
    const Vec3 o = mesh.vertices.front();
    double v = 0;
    for (const auto& [a, b, c] : mesh.triangles)
        v += dot(mesh.vertices.at(a) - o, cross(mesh.vertices.at(b) - o, mesh.vertices.at(c) - o));
    return v / 6;
}

void writeStlBinary(const std::filesystem::path& file, const TriangleMesh& mesh,
                    const std::string& solidName)
{
    const auto where = file.string() + ": ";
    const bool printable = std::all_of(solidName.begin(), solidName.end(),
                                       [](char c) { return c > ' ' && c < 127; });
    if (solidName.empty() || solidName.size() > 64 || !printable)
        throw InputError(where + "STL solid name \"" + solidName +
                         "\" is not allowed; use 1 to 64 printable characters without spaces.");
    if (mesh.triangles.size() > std::numeric_limits<std::uint32_t>::max())
        throw InputError(where + "binary STL holds at most 2^32 - 1 triangles; this surface has " +
                         std::to_string(mesh.triangles.size()) + ". Lower the refinement.");
    std::vector<Vec3> normals;
    normals.reserve(mesh.triangles.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        for (std::uint32_t i : tri)
            if (i >= mesh.vertices.size())
                throw InputError(where + "triangle " + std::to_string(t) + " refers to vertex " +
                                 std::to_string(i) + " of " + std::to_string(mesh.vertices.size()) +
                                 "; indices must be below the vertex count.");
        const Vec3& a = mesh.vertices[tri[0]];
        const Vec3 n = cross(mesh.vertices[tri[1]] - a, mesh.vertices[tri[2]] - a);
        const double length = norm(n);
        if (!(length > 0) || !std::isfinite(length))
            throw InputError(where + "triangle " + std::to_string(t) +
                             " has zero area or non-finite vertices; remove degenerate triangles.");
        normals.push_back(n * (1 / length));
    }

    writeFileAtomically(file, [&](std::ostream& os) {
        // The header must not begin with "solid": readers take that as ASCII STL.
        std::string header = "packFoam binary STL, solid " + solidName;
        header.resize(80, ' ');
        os.write(header.data(), 80);
        putLittleEndian(os, static_cast<std::uint32_t>(mesh.triangles.size()));
        for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
            const Vec3& n = normals[t];
            for (int d = 0; d < 3; ++d) putLittleEndian(os, static_cast<float>(n[d]));
            for (std::uint32_t i : mesh.triangles[t])
                for (int d = 0; d < 3; ++d) putLittleEndian(os, static_cast<float>(mesh.vertices[i][d]));
            putLittleEndian(os, std::uint16_t{0}); // attribute byte count: unused
        }
    });
}

TriangleMesh packingSurface(const Packing& packing, int refinement)
{
    const Box& box = packing.box;
    // One unit mesh, translated and scaled per sphere: equal meshes for equal radii.
    const TriangleMesh unit = sphereMesh({0, 0, 0}, 1.0, refinement);
    TriangleMesh surface;
    for (std::size_t i = 0; i < packing.spheres.size(); ++i) {
        const Sphere& s = packing.spheres[i];
        if (!std::isfinite(s.radius) || !(s.radius > 0))
            throw InputError("packingSurface: sphere " + std::to_string(i) + " has radius " +
                             formatNumber(s.radius) + "; a radius > 0 is required.");
        const Vec3 c = box.wrap(s.centre);
        // Shifts k * L on each axis whose image reaches into the box (only k = 0 if walled).
        std::array<std::vector<double>, 3> shifts;
        for (int d = 0; d < 3; ++d) {
            shifts[d].push_back(0);
            if (!box.periodic[d]) continue;
            const double length = box.length[d];
            const int reach = static_cast<int>(std::ceil(s.radius / length)) + 1;
            for (int k = -reach; k <= reach; ++k) {
                const double x = c[d] + k * length;
                if (k != 0 && x - s.radius < length && x + s.radius > 0)
                    shifts[d].push_back(k * length);
            }
        }
        for (double sx : shifts[0])
            for (double sy : shifts[1])
                for (double sz : shifts[2]) {
                    TriangleMesh image = unit;
                    const Vec3 centre = c + Vec3{sx, sy, sz};
                    for (Vec3& v : image.vertices) v = centre + v * s.radius;
                    appendMesh(surface, image);
                }
    }
    return surface;
}

} // namespace packfoam
