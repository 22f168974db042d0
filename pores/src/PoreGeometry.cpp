// Tangent spheres and circles of the gaps between spheres (Apollonius' problem, solved as a
// linear system for the centre in terms of the radius and one quadratic for the radius), and
// the facet opening used by the hydraulic radius of Chareyre et al. (2012).
#include "packfoam/pores/PoreGeometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace packfoam::pores {

namespace {

/// Smallest positive root of a x^2 + b x + c = 0 (a may vanish); nullopt when none.
std::optional<double> smallestPositiveRoot(double a, double b, double c, double scale)
{
    std::optional<double> best;
    auto consider = [&](double x) {
        if (std::isfinite(x) && x > 0 && (!best || x < *best)) best = x;
    };
    if (std::abs(a) < 1e-12) {
        if (std::abs(b) > 1e-300 * scale) consider(-c / b);
        return best;
    }
    const double disc = b * b - 4 * a * c;
    if (disc < 0) return best;
    // The stable pair of roots: q = -(b + sign(b) sqrt(disc)) / 2, x = q / a and c / q.
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    consider(q / a);
    if (q != 0) consider(c / q);
    return best;
}

} // namespace

std::optional<Tangent> tangentSphere(const std::array<Sphere, 4>& s)
{
    // With y = x - c_0 and d_i = c_i - c_0, |y - d_i|^2 = (R + r_i)^2 minus |y|^2 = (R + r_0)^2
    // gives 2 d_i . y + 2 (r_i - r_0) R = |d_i|^2 - r_i^2 + r_0^2 (i = 1..3): y = u - R v.
    const Vec3 c0 = s[0].centre;
    const double r0 = s[0].radius;
    std::array<Vec3, 3> rows;
    std::array<double, 3> b{}, e{};
    double scale = 0;
    for (int i = 0; i < 3; ++i) {
        const Vec3 d = s[i + 1].centre - c0;
        rows[i] = 2.0 * d;
        b[i] = dot(d, d) - s[i + 1].radius * s[i + 1].radius + r0 * r0;
        e[i] = 2.0 * (s[i + 1].radius - r0);
        scale = std::max(scale, norm(d));
    }
    const Vec3 n0 = cross(rows[1], rows[2]), n1 = cross(rows[2], rows[0]), n2 = cross(rows[0], rows[1]);
    const double det = dot(rows[0], n0);
    if (!(scale > 0) || std::abs(det) < 1e-12 * 8 * scale * scale * scale) return std::nullopt;
    const Vec3 u = (b[0] * n0 + b[1] * n1 + b[2] * n2) * (1.0 / det);
    const Vec3 v = (e[0] * n0 + e[1] * n1 + e[2] * n2) * (1.0 / det);
    // |u - R v|^2 = (R + r_0)^2.
    const auto radius = smallestPositiveRoot(dot(v, v) - 1, -2 * (dot(u, v) + r0), dot(u, u) - r0 * r0, scale);
    if (!radius) return std::nullopt;
    return Tangent{c0 + u - *radius * v, *radius};
}

std::optional<Tangent> tangentCircle(const std::array<Sphere, 3>& s)
{
    const Vec3 c0 = s[0].centre;
    const double r0 = s[0].radius;
    const Vec3 d1 = s[1].centre - c0, d2 = s[2].centre - c0;
    const double l1 = norm(d1);
    if (!(l1 > 0)) return std::nullopt;
    const Vec3 e1 = d1 * (1.0 / l1);
    const Vec3 w = d2 - dot(d2, e1) * e1;
    const double lw = norm(w);
    if (lw < 1e-9 * std::max(l1, norm(d2))) return std::nullopt;
    const Vec3 e2 = w * (1.0 / lw);
    // The same linear system in the plane's coordinates (q1 = (l1, 0), q2 = (d2.e1, lw)).
    const double q1x = l1, q2x = dot(d2, e1), q2y = lw;
    const double b1 = q1x * q1x - s[1].radius * s[1].radius + r0 * r0;
    const double b2 = q2x * q2x + q2y * q2y - s[2].radius * s[2].radius + r0 * r0;
    const double f1 = 2 * (s[1].radius - r0), f2 = 2 * (s[2].radius - r0);
    // Rows (2 q1x, 0) and (2 q2x, 2 q2y): solve by substitution.
    const double ux = b1 / (2 * q1x), vx = f1 / (2 * q1x);
    const double uy = (b2 - 2 * q2x * ux) / (2 * q2y), vy = (f2 - 2 * q2x * vx) / (2 * q2y);
    const auto radius = smallestPositiveRoot(vx * vx + vy * vy - 1, -2 * (ux * vx + uy * vy + r0),
                                             ux * ux + uy * uy - r0 * r0, l1);
    if (!radius) return std::nullopt;
    const double px = ux - *radius * vx, py = uy - *radius * vy;
    return Tangent{c0 + px * e1 + py * e2, *radius};
}

FacetOpening facetOpening(const std::array<Sphere, 3>& s)
{
    FacetOpening o;
    double sectors = 0;
    for (int i = 0; i < 3; ++i) {
        const Vec3 a = s[(i + 1) % 3].centre - s[i].centre, b = s[(i + 2) % 3].centre - s[i].centre;
        const double angle = std::atan2(norm(cross(a, b)), dot(a, b));
        sectors += 0.5 * s[i].radius * s[i].radius * angle;
        o.wettedPerimeter += s[i].radius * angle;
    }
    const double triangle = 0.5 * norm(cross(s[1].centre - s[0].centre, s[2].centre - s[0].centre));
    o.fluidArea = std::max(0.0, triangle - sectors);
    return o;
}

} // namespace packfoam::pores
