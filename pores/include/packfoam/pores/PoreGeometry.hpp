// Hand-computable geometry of the gaps between spheres: the sphere tangent to four spheres
// (a pore body), the circle tangent to three great circles in their plane (a throat), and the
// fluid area and wetted perimeter of a facet triangle (Chareyre et al. 2012, hydraulic radius).
#pragma once

#include "packfoam/core/Packing.hpp"
#include "packfoam/core/Vec3.hpp"

#include <array>
#include <optional>

namespace packfoam::pores {

/// A sphere (or, for a throat, a circle in the plane of three centres) tangent to given spheres.
struct Tangent {
    Vec3 centre;
    double radius = 0;
};

/// The largest empty sphere in the gap of four spheres: the smallest positive solution of
/// |x - c_i| = R + r_i, i = 0..3 (Apollonius' problem). nullopt when none exists (coplanar
/// centres or no positive root).
std::optional<Tangent> tangentSphere(const std::array<Sphere, 4>& s);

/// The largest circle through the gap of three spheres, in the plane of their centres: the
/// smallest positive solution of |x - c_i| = R + r_i there. For three equal touching spheres of
/// radius a it has R = (2/sqrt(3) - 1) a. nullopt when the centres are collinear or no root.
std::optional<Tangent> tangentCircle(const std::array<Sphere, 3>& s);

/// The fluid part of the triangle of three sphere centres: its area minus the three circular
/// sectors cut by the spheres (sector angle = the triangle's angle there), and the wetted
/// perimeter, the arcs of those sectors. The area is clamped at 0.
struct FacetOpening {
    double fluidArea = 0;
    double wettedPerimeter = 0;
    double hydraulicRadius() const { return wettedPerimeter > 0 ? fluidArea / wettedPerimeter : 0; }
};

/// See FacetOpening.
FacetOpening facetOpening(const std::array<Sphere, 3>& s);

} // namespace packfoam::pores
