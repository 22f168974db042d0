// The pore space of a packing on a voxel grid: connected fluid regions (6-connected, wrapping
// on cyclic axes) and a locationInMesh in the largest region that connects inlet to outlet,
// at the sampled point farthest from every sphere and face (snappyHexMesh keeps that region).
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"
#include "packfoam/foam/PoreMesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace packfoam::foam {

double sphereClearance(const Packing& packing, const Vec3& p)
{
    double best = std::numeric_limits<double>::infinity();
    for (const auto& s : packing.spheres)
        best = std::min(best, norm(packing.box.separation(s.centre, p)) - s.radius);
    return best;
}

PoreSpace analysePoreSpace(const Packing& packing, std::array<bool, 3> wrap, int flowAxis, int resolution)
{
    const Box& box = packing.box;
    const double longest = std::max({box.length.x, box.length.y, box.length.z});
    PoreSpace result;
    result.voxelSize = longest / resolution;
    const double h = result.voxelSize;
    std::array<int, 3> n{};
    for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::lround(box.length[a] / h)));
    result.voxels = n;
    const std::size_t total = static_cast<std::size_t>(n[0]) * n[1] * n[2];
    auto index = [&](int i, int j, int k) { return (static_cast<std::size_t>(k) * n[1] + j) * n[0] + i; };
    auto centre = [&](int i, int j, int k) {
        return Vec3{(i + 0.5) * box.length.x / n[0], (j + 0.5) * box.length.y / n[1], (k + 0.5) * box.length.z / n[2]};
    };

    // Solid voxels: centre inside a sphere or a periodic image of it.
    constexpr std::int32_t solid = -2;
    constexpr std::int32_t unlabelled = -1;
    std::vector<std::int32_t> label(total, unlabelled);
    for (const auto& s : packing.spheres) {
        std::array<int, 3> lo{}, hi{};
        for (int a = 0; a < 3; ++a) {
            const double d = box.length[a] / n[a];
            lo[a] = static_cast<int>(std::floor((s.centre[a] - s.radius) / d - 0.5));
            hi[a] = static_cast<int>(std::ceil((s.centre[a] + s.radius) / d - 0.5));
            if (!box.periodic[a]) { lo[a] = std::max(lo[a], 0); hi[a] = std::min(hi[a], n[a] - 1); }
        }
        const double r2 = s.radius * s.radius;
        for (int k = lo[2]; k <= hi[2]; ++k)
            for (int j = lo[1]; j <= hi[1]; ++j)
                for (int i = lo[0]; i <= hi[0]; ++i) {
                    const Vec3 d = centre(i, j, k) - s.centre;
                    if (dot(d, d) >= r2) continue;
                    std::array<int, 3> w{i, j, k};
                    for (int a = 0; a < 3; ++a) w[a] = ((w[a] % n[a]) + n[a]) % n[a];
                    label[index(w[0], w[1], w[2])] = solid;
                }
    }

    // Connected components by breadth-first search.
    std::vector<std::size_t> size;
    std::vector<std::array<bool, 2>> touches; // low and high face along the flow
    std::vector<std::size_t> queue;
    for (std::size_t start = 0; start < total; ++start) {
        if (label[start] != unlabelled) continue;
        const auto id = static_cast<std::int32_t>(size.size());
        size.push_back(0);
        touches.push_back({false, false});
        queue.assign(1, start);
        label[start] = id;
        for (std::size_t q = 0; q < queue.size(); ++q) {
            const std::size_t v = queue[q];
            std::array<int, 3> c{static_cast<int>(v % n[0]), static_cast<int>((v / n[0]) % n[1]),
                                 static_cast<int>(v / (static_cast<std::size_t>(n[0]) * n[1]))};
            ++size[id];
            if (c[flowAxis] == 0) touches[id][0] = true;
            if (c[flowAxis] == n[flowAxis] - 1) touches[id][1] = true;
            for (int a = 0; a < 3; ++a)
                for (int step : {-1, 1}) {
                    std::array<int, 3> m = c;
                    m[a] += step;
                    if (m[a] < 0 || m[a] >= n[a]) {
                        if (!wrap[a] || n[a] == 1) continue;
                        m[a] = (m[a] + n[a]) % n[a];
                    }
                    const std::size_t u = index(m[0], m[1], m[2]);
                    if (label[u] != unlabelled) continue;
                    label[u] = id;
                    queue.push_back(u);
                }
        }
    }
    result.components = static_cast<int>(size.size());
    if (size.empty())
        throw InputError("the packing leaves no pore space that a voxel of " + formatNumber(h) +
                         " resolves: there is nothing to mesh; check the radii in packing.csv.");

    std::size_t fluid = 0;
    int chosen = -1;
    for (std::size_t c = 0; c < size.size(); ++c) {
        fluid += size[c];
        if (touches[c][0] && touches[c][1] && (chosen < 0 || size[c] > size[static_cast<std::size_t>(chosen)]))
            chosen = static_cast<int>(c);
    }
    result.percolates = chosen >= 0;
    if (chosen < 0) {
        throw InputError("the pore space of the packing does not connect the inlet to the outlet along the flow "
                         "direction (" + std::to_string(size.size()) + " separate fluid regions at voxel size " +
                         formatNumber(h) + "): no flow is possible; choose another flowDirection or packing.");
    }
    const std::size_t chosenSize = size[static_cast<std::size_t>(chosen)];
    result.largestFraction = static_cast<double>(chosenSize) / fluid;
    result.pocketFraction = static_cast<double>(fluid - chosenSize) / total;

    // Candidate points: a deterministic sample of the chosen region's voxel centres, each
    // shifted by an odd fraction of a voxel so that it never lies on a background-mesh face.
    const std::size_t work = std::max<std::size_t>(packing.spheres.size(), 1);
    const std::size_t maxCandidates = std::clamp<std::size_t>(50'000'000 / work, 500, 20000);
    const std::size_t stride = std::max<std::size_t>(1, chosenSize / maxCandidates);
    double bestClearance = -std::numeric_limits<double>::infinity();
    std::size_t seen = 0;
    for (std::size_t v = 0; v < total; ++v) {
        if (label[v] != chosen) continue;
        if (seen++ % stride != 0) continue;
        const int i = static_cast<int>(v % n[0]), j = static_cast<int>((v / n[0]) % n[1]),
                  k = static_cast<int>(v / (static_cast<std::size_t>(n[0]) * n[1]));
        const Vec3 p = centre(i, j, k) + Vec3{0.0731 * h, 0.0417 * h, 0.0293 * h};
        double c = sphereClearance(packing, p);
        for (int a = 0; a < 3; ++a)
            if (!wrap[a]) c = std::min({c, p[a], box.length[a] - p[a]});
        if (c > bestClearance) {
            bestClearance = c;
            result.location = p;
        }
    }
    result.clearance = bestClearance;
    if (!(bestClearance > 0))
        throw NumericalError("no point of the largest pore lies outside every sphere (clearance " +
                             formatNumber(bestClearance) + "); the packing's spheres may overlap everywhere.");
    return result;
}

} // namespace packfoam::foam
