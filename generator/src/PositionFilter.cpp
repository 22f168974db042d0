// Algorithm 3 of Materials 2022, 15, 4733 (Sec. 2.2) with an exact volume: the retention
// s_i = alpha v^2 f(x_i) / v_g, realised by ranking u_i / f(x_i) and cutting at the target.
#include "packfoam/generator/PositionFilter.hpp"

#include "packfoam/core/Error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <sstream>

namespace packfoam {

FilterResult filterPositions(const std::vector<Sphere>& spheres, const Box& box,
                             const PositionPdf& pdf, double targetFraction, Rng& rng)
{
    const double v = box.volume();
    double solid = 0;
    for (const Sphere& s : spheres)
        solid += sphereVolume(s.radius);
    if (!(targetFraction > 0) || !(targetFraction * v <= solid * (1 + 1e-12))) {
        std::ostringstream msg;
        msg << "position filter: volumeFraction " << targetFraction << " is not allowed; it must be"
            << " in (0, " << solid / v << "], the fraction of the spheres before filtering;"
            << " lower volumeFraction";
        throw InputError(msg.str());
    }

    // Algorithm 3 deletes sphere i when u_i > s_i, u_i ~ U(0,1), s_i = c f(x_i) with
    // c = alpha v^2 / v_g: it keeps exactly the spheres with key u_i / f(x_i) < c. The kept
    // volume is alpha v only on average. Ranking the keys and keeping the smallest ones until
    // the volume reaches alpha v is the same rule with c replaced by the value that makes this
    // sample's volume exact (c' between the last kept and the first rejected key). Given the
    // positions, P(keep) = min(1, c' f(x)): the key ignores the radius, so retention is
    // independent of size; c' differs from c by the sampling noise only.
    const std::size_t n = spheres.size();
    std::vector<double> key(n);
    double fMax = 0;
    bool anyPositive = false;
    for (std::size_t i = 0; i < n; ++i) {
        const double f = pdf(spheres[i].centre);
        if (!(f >= 0) || !std::isfinite(f)) {
            std::ostringstream msg;
            msg << "position filter: the position density is " << f << " at (" << spheres[i].centre.x
                << ' ' << spheres[i].centre.y << ' ' << spheres[i].centre.z
                << ") m; it must be finite and >= 0 (check the position dictionary)";
            throw InputError(msg.str());
        }
        const double u = uniform01(rng);
        key[i] = f > 0 ? u / f : std::numeric_limits<double>::infinity();
        anyPositive = anyPositive || f > 0;
        fMax = std::max(fMax, f);
    }
    if (!anyPositive)
        throw InputError("position filter: the position density is zero at every sphere centre;"
                         " check the position dictionary (mean, stdDev, rate) against the domain");

    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        return key[a] < key[b] || (key[a] == key[b] && a < b);
    });
    const double target = targetFraction * v;
    double kept = 0;
    std::size_t count = 0;
    while (count < n && kept < target) {
        const double next = sphereVolume(spheres[order[count]].radius);
        // Stop before a sphere that would overshoot by more than the volume still missing.
        if (kept + next - target > target - kept)
            break;
        kept += next;
        ++count;
    }
    std::vector<char> keep(n, 0);
    for (std::size_t q = 0; q < count; ++q)
        keep[order[q]] = 1;

    FilterResult result;
    result.spheres.reserve(count);
    for (std::size_t i = 0; i < n; ++i)
        if (keep[i])
            result.spheres.push_back(spheres[i]);
    result.volumeFraction = kept / v;
    const double c = targetFraction * v * v / solid;
    const double cutKey = count == 0 ? 0 : (count < n ? 0.5 * (key[order[count - 1]] + key[order[count]])
                                                      : key[order[count - 1]]);
    result.thresholdScale = std::isfinite(cutKey) ? cutKey / c : 0;
    result.clipped = cutKey * fMax > 1;
    return result;
}

double maxFeasibleFraction(double solidVolume, const Box& box, double maxPdf)
{
    const double v = box.volume();
    if (!(maxPdf > 0))
        return 0;
    return std::min(solidVolume / v, solidVolume / (v * v * maxPdf));
}

void requireFeasibleFraction(double targetFraction, double maxFeasible, const std::string& where,
                             const std::string& method)
{
    if (targetFraction <= maxFeasible)
        return;
    std::ostringstream msg;
    msg.precision(3);
    msg << where << ": volumeFraction " << targetFraction << " is above what " << method
        << " reaches for this size law and position density (" << maxFeasible
        << "); use method densify or lower volumeFraction";
    throw InputError(msg.str());
}

} // namespace packfoam
