// Test support: a hand-built scene geometry on a 4 x 3 grid of candidates
// (1 m apart, id = x + 4 y) with Euclidean routes, for the planner tests.
#pragma once

#include <scanplan/geometry/scene_geometry.hpp>

#include <cmath>
#include <vector>

namespace scanplan::test {

/// A w x h grid of candidates 1 m apart (id = x + w y), registrable between
/// grid neighbours (and diagonals when `diagonals`), one wall segment of
/// length 1 per row of observers, Euclidean routes.
inline geometry::scene_geometry grid_scene_of_size(int w, int h, const std::vector<std::vector<int>>& rows,
                                                   bool diagonals = false) {
    geometry::scene_geometry g;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) g.candidates.push_back({double(x), double(y)});
    const int n = w * h;
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) {
            const double dx = std::abs(g.candidates[a].x - g.candidates[b].x),
                         dy = std::abs(g.candidates[a].y - g.candidates[b].y);
            if (dx + dy == 1 || (diagonals && dx == 1 && dy == 1)) g.registrability.push_back({a, b, 1.0, 25.0, 30.0});
        }
    for (const auto& r : rows) {
        geometry::wall_segment s;
        s.observers = r;
        s.length = 1.0;
        g.segments.push_back(s);
    }
    g.routes.candidates = g.candidates;
    g.routes.distance.assign(static_cast<std::size_t>(n) * n, 0.0);
    g.routes.last_corner.assign(static_cast<std::size_t>(n) * n, -1);
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
            g.routes.distance[static_cast<std::size_t>(a) * n + b] =
                std::hypot(g.candidates[a].x - g.candidates[b].x, g.candidates[a].y - g.candidates[b].y);
    return g;
}

/// The planner tests' grid: 4 x 3 candidates (grid_scene_of_size).
inline geometry::scene_geometry grid_scene(const std::vector<std::vector<int>>& rows, bool diagonals = false) {
    return grid_scene_of_size(4, 3, rows, diagonals);
}

} // namespace scanplan::test
