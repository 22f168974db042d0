// The solid volume fraction of a packing in slabs along one axis, computed exactly from
// the volume of a sphere between two parallel planes (a spherical segment:
// V = pi * integral_a^b (r^2 - x^2) dx), with periodic images on a periodic axis.
#pragma once

#include "packfoam/core/Packing.hpp"

#include <vector>

namespace packfoam {

/// Volume of the part of a sphere of radius r centred at 0 that lies between the planes
/// x = a and x = b (a <= b; the planes may lie outside the sphere). InputError if r < 0,
/// a > b or a value is NaN.
double sphereSliceVolume(double r, double a, double b);

/// Solid volume fraction in `slabs` equal slabs of the box along `axis` (0 = x, 1 = y,
/// 2 = z), slab 0 at coordinate 0. On a periodic profile axis the part of a sphere beyond
/// a face is counted at the opposite face; on a walled one it is outside the box and lost.
/// Transverse axes need no images: a sphere's whole cross-section lies inside the box
/// there, directly or through its periodic images. The mean over the slabs is
/// packing.volumeFraction() for a valid packing. InputError unless 0 <= axis <= 2 and
/// slabs >= 1.
std::vector<double> slabSolidFraction(const Packing& packing, int axis, int slabs);

} // namespace packfoam
