// The regular (weighted Delaunay) triangulation of spheres, weight r^2, through CGAL's
// Regular_triangulation_3 (Aurenhammer 1987: the dual of the power diagram). Only this
// header's implementation includes CGAL; the result is plain index arrays.
#pragma once

#include "packfoam/core/Packing.hpp"

#include <array>
#include <vector>

namespace packfoam::pores {

struct TetraMesh {
    /// The four sphere indices of each finite tetrahedron.
    std::vector<std::array<int, 4>> cells;
    /// neighbours[c][i]: the tetrahedron across the facet opposite vertex i, -1 when that side
    /// is outside the convex hull.
    std::vector<std::array<int, 4>> neighbours;
    /// Every finite edge once, as a pair of sphere indices.
    std::vector<std::array<int, 2>> edges;
};

/// Triangulates the sphere centres weighted by r^2. Spheres that do not overlap are never
/// hidden, so every sphere is a vertex. Throws InputError for fewer than 4 spheres, a
/// non-positive or non-finite radius, or centres that all lie in one plane.
TetraMesh regularTriangulation(const std::vector<Sphere>& spheres);

} // namespace packfoam::pores
