// CGAL's Regular_triangulation_3 of weighted sphere centres (weight r^2) with exact predicates,
// flattened into index arrays; this and SurfaceVoxeliser.cpp are the only files that include CGAL.
#include "packfoam/pores/RegularTriangulation.hpp"

#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_3.h>
#include <CGAL/Regular_triangulation_cell_base_3.h>
#include <CGAL/Regular_triangulation_vertex_base_3.h>
#include <CGAL/Triangulation_cell_base_with_info_3.h>
#include <CGAL/Triangulation_data_structure_3.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <cmath>
#include <string>
#include <utility>

namespace packfoam::pores {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<int, Kernel, CGAL::Regular_triangulation_vertex_base_3<Kernel>>;
using CellBase = CGAL::Triangulation_cell_base_with_info_3<int, Kernel, CGAL::Regular_triangulation_cell_base_3<Kernel>>;
using Tds = CGAL::Triangulation_data_structure_3<VertexBase, CellBase>;
using Regular = CGAL::Regular_triangulation_3<Kernel, Tds>;
using WeightedPoint = Regular::Weighted_point;

} // namespace

TetraMesh regularTriangulation(const std::vector<Sphere>& spheres)
{
    if (spheres.size() < 4)
        throw InputError("regular triangulation: " + std::to_string(spheres.size()) +
                         " spheres given; a pore network needs at least 4 spheres not in one plane.");
    std::vector<std::pair<WeightedPoint, int>> points;
    points.reserve(spheres.size());
    for (std::size_t i = 0; i < spheres.size(); ++i) {
        const Sphere& s = spheres[i];
        if (!(s.radius > 0) || !std::isfinite(s.radius) || !std::isfinite(s.centre.x) || !std::isfinite(s.centre.y) ||
            !std::isfinite(s.centre.z))
            throw InputError("regular triangulation: sphere " + std::to_string(i) + " has radius " +
                             formatNumber(s.radius) + " or a non-finite centre; radii must be positive and finite.");
        points.emplace_back(WeightedPoint(Kernel::Point_3(s.centre.x, s.centre.y, s.centre.z), s.radius * s.radius),
                            static_cast<int>(i));
    }
    Regular rt(points.begin(), points.end());
    if (rt.dimension() < 3)
        throw InputError("regular triangulation: the " + std::to_string(spheres.size()) +
                         " sphere centres lie in one plane (or line); a pore network needs a 3-D packing.");
    if (rt.number_of_vertices() != spheres.size())
        warning("regular triangulation: " + std::to_string(spheres.size() - rt.number_of_vertices()) +
                " spheres are hidden (overlapping or duplicated); they take no part in the pore network.");

    TetraMesh mesh;
    int next = 0;
    for (auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c) c->info() = next++;
    mesh.cells.reserve(static_cast<std::size_t>(next));
    mesh.neighbours.reserve(static_cast<std::size_t>(next));
    for (auto c = rt.finite_cells_begin(); c != rt.finite_cells_end(); ++c) {
        std::array<int, 4> v{}, n{};
        for (int i = 0; i < 4; ++i) {
            v[i] = c->vertex(i)->info();
            const auto nb = c->neighbor(i);
            n[i] = rt.is_infinite(nb) ? -1 : nb->info();
        }
        mesh.cells.push_back(v);
        mesh.neighbours.push_back(n);
    }
    mesh.edges.reserve(rt.number_of_finite_edges());
    for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e)
        mesh.edges.push_back({e->first->vertex(e->second)->info(), e->first->vertex(e->third)->info()});
    return mesh;
}

} // namespace packfoam::pores
