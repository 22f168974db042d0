// The uniform cell grid of CellList.hpp: cell widths from the box and the requested size,
// and binning by a counting sort (Allen & Tildesley 1987, Sec. 5.3).
#include "packfoam/generator/CellList.hpp"

#include "packfoam/core/Error.hpp"

#include <limits>
#include <sstream>

namespace packfoam {

namespace {
// Beyond this many cells the grid costs more memory than it saves time; cells are widened.
constexpr long long maxCells = 1LL << 24;
} // namespace

CellList::CellList(const Box& box, double minCellSize) : box_(box)
{
    if (!(minCellSize > 0) || !std::isfinite(minCellSize)) {
        std::ostringstream msg;
        msg << "CellList: cell size " << minCellSize << " m is not allowed; it must be a finite "
            << "length > 0 (the largest interaction distance, e.g. the largest diameter)";
        throw InputError(msg.str());
    }
    for (int k = 0; k < 3; ++k) {
        const double length = box.length[k];
        if (!(length > 0) || !std::isfinite(length)) {
            std::ostringstream msg;
            msg << "CellList: box edge " << k << " is " << length << " m; it must be > 0";
            throw InputError(msg.str());
        }
    }
    double size = minCellSize;
    for (;;) {
        long long total = 1;
        for (int k = 0; k < 3; ++k) {
            const double n = std::floor(box.length[k] / size);
            count_[k] = n < 1 ? 1 : (n > 1e6 ? 1000000 : static_cast<int>(n));
            total *= count_[k];
        }
        if (total <= maxCells)
            break;
        size *= 2;
    }
    for (int k = 0; k < 3; ++k)
        width_[k] = box.length[k] / count_[k];
}

template <class At> void CellList::buildWith(std::size_t n, At at)
{
    if (n >= std::numeric_limits<std::uint32_t>::max())
        throw InputError("CellList: more than 4e9 points are not supported");
    const std::size_t cells = static_cast<std::size_t>(count_[0]) * count_[1] * count_[2];
    start_.assign(cells + 1, 0);
    cellOf_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& p = at(i);
        const std::uint32_t c = static_cast<std::uint32_t>(
            linear(cellCoordinate(p.x, 0), cellCoordinate(p.y, 1), cellCoordinate(p.z, 2)));
        cellOf_[i] = c;
        ++start_[c + 1];
    }
    for (std::size_t c = 0; c < cells; ++c)
        start_[c + 1] += start_[c];
    index_.resize(n);
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
        index_[fill[cellOf_[i]]++] = static_cast<std::uint32_t>(i);
}

void CellList::build(const std::vector<Vec3>& points)
{
    buildWith(points.size(), [&](std::size_t i) -> const Vec3& { return points[i]; });
}

void CellList::build(const std::vector<Sphere>& spheres)
{
    buildWith(spheres.size(), [&](std::size_t i) -> const Vec3& { return spheres[i].centre; });
}

} // namespace packfoam
