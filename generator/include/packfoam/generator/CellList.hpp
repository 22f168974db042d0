// A uniform grid of cells over a Box (Allen & Tildesley, "Computer Simulation of Liquids",
// 1987, Sec. 5.3): each point is binned by its centre, so all points closer than the cell
// size lie in the same or adjacent cells (minimum image on periodic axes).
#pragma once

#include "packfoam/core/Packing.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace packfoam {

class CellList {
public:
    /// A grid over `box` whose cells are at least `minCellSize` [m] wide on every axis
    /// (one cell when an edge is shorter). Throws InputError when minCellSize is not > 0.
    CellList(const Box& box, double minCellSize);

    /// Bins the points; indices refer to this list until the next build.
    void build(const std::vector<Vec3>& points);
    /// Bins the sphere centres.
    void build(const std::vector<Sphere>& spheres);

    /// Calls visit(i, j) once for every unordered pair i != j in the same or adjacent
    /// cells; every pair closer than the cell size is among them. Correct for periodic
    /// axes only one or two cells wide (no pair is visited twice).
    template <class Visit> void forEachPair(Visit&& visit) const;

    /// Calls visit(j) for every point j in the cell of p and its neighbours: every point
    /// closer to p than the cell size is among them (each visited once).
    template <class Visit> void forEachNear(const Vec3& p, Visit&& visit) const;

    /// b - a with the minimum image on periodic axes.
    Vec3 separation(const Vec3& a, const Vec3& b) const
    {
        Vec3 d = b - a;
        for (int k = 0; k < 3; ++k) {
            if (box_.periodic[k] && std::abs(d[k]) > 0.5 * box_.length[k]) {
                const double length = box_.length[k];
                d[k] -= length * std::nearbyint(d[k] / length);
            }
        }
        return d;
    }

    const Box& box() const { return box_; }
    std::array<int, 3> cellsPerAxis() const { return count_; }
    /// Actual cell widths [m] (>= the requested size unless an edge is shorter).
    Vec3 cellSize() const { return width_; }

private:
    /// Cell coordinate of x on axis k: wrapped on periodic axes, clamped on walled ones.
    int cellCoordinate(double x, int k) const
    {
        const int n = count_[k];
        const double fx = std::floor(x / width_[k]);
        if (box_.periodic[k]) {
            if (!std::isfinite(fx))
                return 0;
            long long c = static_cast<long long>(fx) % n;
            return static_cast<int>(c < 0 ? c + n : c);
        }
        if (!(fx > 0))
            return 0;
        return fx >= n ? n - 1 : static_cast<int>(fx);
    }
    int linear(int cx, int cy, int cz) const { return (cz * count_[1] + cy) * count_[0] + cx; }
    /// The distinct neighbour coordinates of cell coordinate c on axis k (1 to 3 of them).
    int neighbours(int c, int k, std::array<int, 3>& out) const
    {
        const int n = count_[k];
        int m = 0;
        if (box_.periodic[k]) {
            if (n >= 3) {
                out = {(c + n - 1) % n, c, (c + 1) % n};
                return 3;
            }
            for (int i = 0; i < n; ++i)
                out[m++] = i;
            return m;
        }
        for (int o = -1; o <= 1; ++o)
            if (c + o >= 0 && c + o < n)
                out[m++] = c + o;
        return m;
    }
    template <class At> void buildWith(std::size_t n, At at);

    Box box_;
    std::array<int, 3> count_{1, 1, 1};
    Vec3 width_;
    std::vector<std::uint32_t> start_; ///< first sorted entry of each cell; size cells + 1
    std::vector<std::uint32_t> index_; ///< point indices sorted by cell
    std::vector<std::uint32_t> cellOf_; ///< cell of each point
};

template <class Visit> void CellList::forEachPair(Visit&& visit) const
{
    std::array<int, 3> nx{}, ny{}, nz{};
    for (int cz = 0; cz < count_[2]; ++cz) {
        const int mz = neighbours(cz, 2, nz);
        for (int cy = 0; cy < count_[1]; ++cy) {
            const int my = neighbours(cy, 1, ny);
            for (int cx = 0; cx < count_[0]; ++cx) {
                const int c = linear(cx, cy, cz);
                const std::uint32_t b0 = start_[c], e0 = start_[c + 1];
                if (b0 == e0)
                    continue;
                const int mx = neighbours(cx, 0, nx);
                for (int a = 0; a < mz; ++a)
                    for (int b = 0; b < my; ++b)
                        for (int d = 0; d < mx; ++d) {
                            const int c2 = linear(nx[d], ny[b], nz[a]);
                            if (c2 < c)
                                continue; // each unordered cell pair once
                            const std::uint32_t b1 = start_[c2], e1 = start_[c2 + 1];
                            for (std::uint32_t p = b0; p < e0; ++p) {
                                const std::uint32_t i = index_[p];
                                for (std::uint32_t q = (c2 == c ? p + 1 : b1); q < e1; ++q)
                                    visit(static_cast<std::size_t>(i),
                                          static_cast<std::size_t>(index_[q]));
                            }
                        }
            }
        }
    }
}

template <class Visit> void CellList::forEachNear(const Vec3& p, Visit&& visit) const
{
    std::array<int, 3> nx{}, ny{}, nz{};
    const int mx = neighbours(cellCoordinate(p.x, 0), 0, nx);
    const int my = neighbours(cellCoordinate(p.y, 1), 1, ny);
    const int mz = neighbours(cellCoordinate(p.z, 2), 2, nz);
    for (int a = 0; a < mz; ++a)
        for (int b = 0; b < my; ++b)
            for (int d = 0; d < mx; ++d) {
                const int c = linear(nx[d], ny[b], nz[a]);
                for (std::uint32_t q = start_[c]; q < start_[c + 1]; ++q)
                    visit(static_cast<std::size_t>(index_[q]));
            }
}

} // namespace packfoam
