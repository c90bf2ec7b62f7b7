// Independent checks for tests: wall visibility by direct ray tests in
// doubles (the definition, not the algorithm), point-in-polygon, and the
// edge connectivity of a pruned network by counting edge-disjoint paths.
#pragma once

#include <scanplan/geometry/scene_geometry.hpp>

#include <algorithm>
#include <climits>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

namespace scanplan::test_support {

/// Does a scanner at p observe the point at t metres along wall `wall_id`:
/// facing side, range annulus, incidence, and no other wall crossing the sight line.
inline bool ray_sees(const geometry::scene_geometry& geo, geometry::point p, int wall_id, double t) {
    namespace g = scanplan::geometry;
    const auto& w = geo.walls[wall_id];
    const auto& par = geo.parameters;
    const g::point u = (1.0 / w.length) * (w.b - w.a);
    const g::point r = w.a + t * u;
    const double d = g::cross(u, p - w.a);
    if (!(d > 0)) return false;
    const double dist = g::distance(p, r);
    if (dist < par.min_range || dist > par.max_range) return false;
    if (std::abs(g::dot(r - p, u)) > d * std::tan(par.max_incidence_deg * std::numbers::pi / 180)) return false;
    auto sign = [](double v) { return (v > 0) - (v < 0); };
    for (std::size_t k = 0; k < geo.walls.size(); ++k) {
        if (static_cast<int>(k) == wall_id) continue;
        const auto& e = geo.walls[k];
        const int o1 = sign(g::cross(r - p, e.a - p)), o2 = sign(g::cross(r - p, e.b - p));
        const int o3 = sign(g::cross(e.b - e.a, p - e.a)), o4 = sign(g::cross(e.b - e.a, r - e.a));
        if (o1 * o2 < 0 && o3 * o4 < 0) return false; // the open segment p-r crosses wall k
    }
    return true;
}

/// Even-odd point-in-ring test.
inline bool in_ring(const geometry::ring& r, geometry::point q) {
    bool in = false;
    for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
        const auto& a = r[i];
        const auto& b = r[j];
        if ((a.y > q.y) != (b.y > q.y) && q.x < (b.x - a.x) * (q.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
    return in;
}

inline bool in_polygon(const geometry::polygon& p, geometry::point q) {
    if (!in_ring(p.outer, q)) return false;
    for (const auto& h : p.holes)
        if (in_ring(h, q)) return false;
    return true;
}

/// Does a scanner at p see the floor point x: in the range annulus, inside P,
/// and no wall of P crossing or touching the sight line (a direct test, not
/// the visibility polygons).
inline bool floor_sees(const geometry::scene_geometry& geo, geometry::point p, geometry::point x) {
    namespace g = scanplan::geometry;
    const double d = g::distance(p, x);
    if (d < geo.parameters.min_range || d > geo.parameters.max_range || !in_polygon(geo.region, x)) return false;
    auto side = [](g::point a, g::point b, g::point c) {
        const double v = g::cross(b - a, c - a);
        return (v > 0) - (v < 0);
    };
    for (const auto& w : geo.walls) {
        const int o1 = side(p, x, w.a), o2 = side(p, x, w.b), o3 = side(w.a, w.b, p), o4 = side(w.a, w.b, x);
        if (o1 * o2 <= 0 && o3 * o4 < 0) return false; // the wall meets the sight line strictly between p and x
    }
    return true;
}

/// Does the polyline stay in P, outside the restricted areas, crossing no
/// wall (each piece's midpoint inside, no proper crossing with a wall)?
inline bool in_free_space(const geometry::scene_geometry& geo, const std::vector<geometry::point>& path) {
    namespace g = scanplan::geometry;
    auto sign = [](double v) { return (v > 1e-9) - (v < -1e-9); };
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
        const g::point mid = 0.5 * (path[i] + path[i + 1]);
        if (!in_polygon(geo.region, mid)) return false;
        for (const auto& r : geo.restricted)
            if (in_polygon(r, mid)) return false;
        for (const auto& w : geo.walls) {
            const int o1 = sign(g::cross(path[i + 1] - path[i], w.a - path[i])),
                      o2 = sign(g::cross(path[i + 1] - path[i], w.b - path[i]));
            const int o3 = sign(g::cross(w.b - w.a, path[i] - w.a)), o4 = sign(g::cross(w.b - w.a, path[i + 1] - w.a));
            if (o1 * o2 < 0 && o3 * o4 < 0) return false;
        }
    }
    return true;
}

inline double polyline_length(const std::vector<geometry::point>& path) {
    double length = 0;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) length += geometry::distance(path[i], path[i + 1]);
    return length;
}

/// Definition 1 of the paper, measured: the edge connectivity of the
/// subgraph that the nodes of degree >= 2 induce in the network `links` on
/// nodes 0..n-1, by Menger: the fewest edge-disjoint paths from the first
/// such node to any other, each count found by augmenting paths of unit
/// capacity (breadth-first; not scanplan's cut code). INT_MAX when at most
/// one node is left after pruning.
inline int pruned_edge_connectivity(int n, const std::vector<std::pair<int, int>>& links) {
    std::vector<int> degree(n, 0);
    for (auto [a, b] : links) ++degree[a], ++degree[b];
    std::vector<std::pair<int, int>> core_links;
    for (auto [a, b] : links)
        if (degree[a] >= 2 && degree[b] >= 2) core_links.emplace_back(a, b);
    std::vector<int> core;
    for (int v = 0; v < n; ++v)
        if (degree[v] >= 2) core.push_back(v);
    if (core.size() <= 1) return INT_MAX;
    const int m = static_cast<int>(core_links.size());
    std::vector<std::vector<int>> arcs_at(n); // arc 2e: a -> b, 2e + 1: b -> a
    for (int e = 0; e < m; ++e) arcs_at[core_links[e].first].push_back(2 * e), arcs_at[core_links[e].second].push_back(2 * e + 1);
    auto head = [&](int arc) { return arc % 2 == 0 ? core_links[arc / 2].second : core_links[arc / 2].first; };
    int best = INT_MAX;
    for (std::size_t i = 1; i < core.size(); ++i) {
        const int s = core[0], t = core[i];
        std::vector<int> flow(static_cast<std::size_t>(2 * m), 0); // flow on each arc, 0 or 1
        int paths = 0;
        while (true) {
            std::vector<int> via(n, -1);
            std::vector<char> seen(n, 0);
            std::vector<int> queue{s};
            seen[s] = 1;
            for (std::size_t h = 0; h < queue.size() && !seen[t]; ++h)
                for (int arc : arcs_at[queue[h]]) {
                    const int w = head(arc), back = arc ^ 1;
                    // residual: unused forward capacity, or flow on the reverse arc to cancel
                    if (seen[w] || (flow[arc] == 1 && flow[back] == 0)) continue;
                    seen[w] = 1, via[w] = arc, queue.push_back(w);
                }
            if (!seen[t]) break;
            for (int v = t; v != s;) {
                const int arc = via[v];
                if (flow[arc ^ 1] == 1) flow[arc ^ 1] = 0; else flow[arc] = 1;
                v = head(arc ^ 1);
            }
            ++paths;
        }
        best = std::min(best, paths);
    }
    return best;
}

} // namespace scanplan::test_support
