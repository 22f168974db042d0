// Union-find whose nodes carry an integer offset to their root (how many periods along a
// periodic axis a node's copy lies from its root's), so that a join closing a loop that winds
// around the axis is detected (Newman & Ziff, Phys. Rev. E 64, 016706, 2001): the pore network's
// percolation through a periodic box, and the LBM's pore clusters joined across ranks' slabs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <utility>
#include <vector>

namespace packfoam {

class WindingUnionFind {
public:
    explicit WindingUnionFind(std::size_t n) : parent_(n), offset_(n, 0) { std::iota(parent_.begin(), parent_.end(), std::size_t{0}); }
    /// The root of i and i's offset from it.
    std::pair<std::size_t, std::int64_t> find(std::size_t i)
    {
        std::int64_t off = 0;
        std::size_t r = i;
        while (parent_[r] != r) {
            off += offset_[r];
            r = parent_[r];
        }
        // Path compression: every node on the way points straight at the root, keeping its offset.
        std::int64_t rest = off;
        while (parent_[i] != r) {
            const std::size_t next = parent_[i];
            const std::int64_t own = offset_[i];
            parent_[i] = r;
            offset_[i] = rest;
            rest -= own;
            i = next;
        }
        return {r, off};
    }
    /// Joins a and b where b's copy lies `shift` periods from a's; true when they were already
    /// joined at another offset (a loop winding around the axis).
    bool unite(std::size_t a, std::size_t b, std::int64_t shift)
    {
        const auto [ra, oa] = find(a);
        const auto [rb, ob] = find(b);
        if (ra == rb) return oa + shift != ob;
        parent_[rb] = ra;
        offset_[rb] = oa + shift - ob;
        return false;
    }

private:
    std::vector<std::size_t> parent_;
    std::vector<std::int64_t> offset_;
};

} // namespace packfoam
