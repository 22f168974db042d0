// Slab profiles of the solid volume fraction, exact from spherical-segment volumes:
// V(a, b) = pi * integral_a^b (r^2 - x^2) dx = pi (b - a) (r^2 - (a^2 + a b + b^2) / 3)
// for -r <= a <= b <= r, with periodic images along a periodic profile axis.
#include "packfoam/generator/SlabProfile.hpp"

#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace packfoam {

double sphereSliceVolume(double r, double a, double b)
{
    if (std::isnan(r) || std::isnan(a) || std::isnan(b) || r < 0 || a > b)
        throw InputError("sphereSliceVolume: radius " + formatNumber(r) + " between planes " +
                         formatNumber(a) + " and " + formatNumber(b) +
                         " is not allowed; r >= 0 and a <= b are required.");
    a = std::clamp(a, -r, r);
    b = std::clamp(b, -r, r);
    // The factored form avoids the cancellation of r^2 x - x^3 / 3 for thin slices.
    return std::numbers::pi * (b - a) * (r * r - (a * a + a * b + b * b) / 3);
}

std::vector<double> slabSolidFraction(const Packing& packing, int axis, int slabs)
{
    if (axis < 0 || axis > 2)
        throw InputError("slabSolidFraction: axis " + std::to_string(axis) +
                         " is not allowed; use 0 (x), 1 (y) or 2 (z).");
    if (slabs < 1)
        throw InputError("slabSolidFraction: " + std::to_string(slabs) +
                         " slabs is not allowed; at least 1 is required.");
    const Box& box = packing.box;
    const double length = box.length[axis];
    const double width = length / slabs;
    std::vector<double> volume(static_cast<std::size_t>(slabs), 0.0);

    // Adds the part of a sphere centred at x (on the axis) that falls in each slab.
    auto addSphere = [&](double x, double r) {
        const double lo = std::max(x - r, 0.0), hi = std::min(x + r, length);
        if (!(lo < hi)) return;
        const int first = std::clamp(static_cast<int>(std::floor(lo / width)), 0, slabs - 1);
        const int last = std::clamp(static_cast<int>(std::floor(hi / width)), 0, slabs - 1);
        for (int s = first; s <= last; ++s) {
            const double a = s * width, b = (s == slabs - 1) ? length : (s + 1) * width;
            volume[static_cast<std::size_t>(s)] += sphereSliceVolume(r, a - x, b - x);
        }
    };

    for (const Sphere& s : packing.spheres) {
        const double x = box.wrap(s.centre)[axis];
        addSphere(x, s.radius);
        if (!box.periodic[axis]) continue;
        const int reach = static_cast<int>(std::ceil(s.radius / length)) + 1;
        for (int k = -reach; k <= reach; ++k)
            if (k != 0) addSphere(x + k * length, s.radius);
    }

    const double slabVolume = box.volume() / slabs;
    for (double& v : volume) v /= slabVolume;
    return volume;
}

} // namespace packfoam
