// Floor faces for `observe_floor`: the cells of the floor raster grouped by
// the set of candidates that see them, one representative per group.
#pragma once

#include "overlaps.hpp"
#include "scene_geometry.hpp"

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace scanplan::geometry {

/// One face per distinct non-empty visibility set on the floor raster, its
/// area (cells times cell area) and a representative cell centre.
inline std::vector<floor_face> compute_floor_faces(const floor_masks& floor) {
    // Hash of each cell's visibility set: sum of per-candidate random keys.
    std::unordered_map<std::int64_t, std::uint64_t> sig;
    auto key = [](long c, long r) { return (static_cast<std::int64_t>(r) << 32) ^ static_cast<std::uint32_t>(c); };
    auto mix = [](std::uint64_t x) {
        x += 0x9e3779b97f4a7c15ULL;
        x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
        x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
        return x ^ (x >> 31);
    };
    for (std::size_t p = 0; p < floor.masks.size(); ++p) {
        const auto& m = floor.masks[p];
        const std::uint64_t h = mix(p + 1);
        for (long r = 0; r < m.rows; ++r)
            for (long w = 0; w < m.words; ++w) {
                std::uint64_t bits = m.bits[r * m.words + w];
                while (bits) {
                    const int b = std::countr_zero(bits);
                    bits &= bits - 1;
                    sig[key((m.word0 + w) * 64 + b, m.row0 + r)] += h;
                }
            }
    }
    struct group {
        long col, row;
        long cells;
    };
    std::unordered_map<std::uint64_t, group> groups;
    for (const auto& [k, s] : sig) {
        const long row = static_cast<long>(k >> 32), col = static_cast<long>(static_cast<std::int32_t>(k & 0xffffffff));
        auto [it, fresh] = groups.try_emplace(s, group{col, row, 0});
        ++it->second.cells;
        if (!fresh && (row < it->second.row || (row == it->second.row && col < it->second.col))) it->second.col = col, it->second.row = row;
    }
    std::vector<floor_face> out;
    for (const auto& [s, g] : groups) {
        floor_face f;
        f.representative = floor.raster.centre(g.col, g.row);
        f.area = static_cast<double>(g.cells) * floor.cell_area();
        for (std::size_t p = 0; p < floor.masks.size(); ++p)
            if (detail::floor_raster::test(floor.masks[p], g.col, g.row)) f.observers.push_back(static_cast<int>(p));
        out.push_back(std::move(f));
    }
    std::sort(out.begin(), out.end(), [](const floor_face& a, const floor_face& b) {
        return a.representative.y != b.representative.y ? a.representative.y < b.representative.y
                                                         : a.representative.x < b.representative.x;
    });
    return out;
}

} // namespace scanplan::geometry
