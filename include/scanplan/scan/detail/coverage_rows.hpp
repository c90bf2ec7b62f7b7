// The coverage rows of a scene (wall segments and floor faces, by observer
// sets) after preprocessing: duplicates merged, implied rows dropped.
#pragma once

#include "../../geometry/coverage_tolerance.hpp"
#include "../../geometry/scene_geometry.hpp"

#include <algorithm>
#include <vector>

namespace scanplan::scan::detail {

/// Rows (sorted observer lists) with identical rows merged and every row
/// that contains another row dropped (covering the smaller one covers it).
/// Observers with dropped[v] set are removed first (dropped may be empty).
inline std::vector<std::vector<int>> reduced_rows(std::vector<std::vector<int>> rows,
                                                  const std::vector<char>& dropped = {}) {
    for (auto& r : rows) {
        if (!dropped.empty()) r.erase(std::remove_if(r.begin(), r.end(), [&](int v) { return dropped[v] != 0; }), r.end());
        std::sort(r.begin(), r.end());
        r.erase(std::unique(r.begin(), r.end()), r.end());
    }
    std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
        return a.size() != b.size() ? a.size() < b.size() : a < b;
    });
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    std::vector<std::vector<int>> kept;
    for (const auto& r : rows) {
        bool implied = false;
        for (const auto& k : kept)
            if (k.size() <= r.size() && std::includes(r.begin(), r.end(), k.begin(), k.end())) {
                implied = true;
                break;
            }
        if (!implied) kept.push_back(r);
    }
    return kept;
}

/// Every coverage row of the scene: the wall rows, then floor faces. The wall rows
/// are the segments' observer sets (coverage_tolerance 0, one row per segment),
/// or the tolerance windows' (geometry::tolerance_rows; fewer rows than segments).
inline std::vector<std::vector<int>> coverage_rows(const geometry::scene_geometry& g) {
    std::vector<std::vector<int>> rows = geometry::tolerance_rows(g.segments, g.parameters.coverage_tolerance);
    for (const auto& f : g.floor_faces) rows.push_back(f.observers);
    return rows;
}

inline std::vector<std::vector<int>> reduced_coverage(const geometry::scene_geometry& g) {
    return reduced_rows(coverage_rows(g));
}

} // namespace scanplan::scan::detail
