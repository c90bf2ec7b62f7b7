// Geodesic routing: corner nodes pushed out by `clearance`, straight-sight edges,
// all-pairs geodesic distances among the candidates, and their paths.
#pragma once

#include "detail/segment_index.hpp"
#include "geometry_tolerances.hpp"
#include "scene_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace scanplan::geometry {

namespace detail {

/// Corner nodes of the routing graph: at every reflex vertex of the
/// routable region (a convex corner of an obstacle or restricted area, or a
/// reflex corner of the boundary), the point at distance `push` from both
/// edges; very sharp corners get two nodes.
inline std::vector<point> corner_nodes(const std::vector<polygon>& region, double push) {
    std::vector<point> out;
    auto scan = [&](const ring& r) {
        const std::size_t n = r.size();
        for (std::size_t i = 0; i < n; ++i) {
            const point u = r[(i + n - 1) % n], v = r[i], w = r[(i + 1) % n];
            const point d1 = (1.0 / distance(u, v)) * (v - u), d2 = (1.0 / distance(v, w)) * (w - v);
            if (!(cross(d1, d2) < 0)) continue; // not a reflex vertex of the region (region to the left)
            const point n1{-d1.y, d1.x}, n2{-d2.y, d2.x};
            const double c = 1 + dot(n1, n2);
            if (c > 0.5) {
                out.push_back(v + (push / c) * (n1 + n2));
            } else {
                const double s = push * std::sqrt(2.0);
                const point a = n1 + d1, b = n2 - d2;
                out.push_back(v + (s / norm(a)) * a);
                out.push_back(v + (s / norm(b)) * b);
            }
        }
    };
    for (const polygon& p : region) {
        scan(p.outer);
        for (const ring& h : p.holes) scan(h);
    }
    return out;
}

} // namespace detail

/// The straight-sight test of the routing graph: does the segment a-b keep
/// `clearance` (less a slack) from every edge of the routable region?
class clearance_test {
public:
    clearance_test(const std::vector<polygon>& candidate_region, double clearance, const geometry_tolerances& tol = {}) {
        clear_ = std::max(clearance, tol.length);
        test_ = clear_ * (1 - tol.clearance_slack);
        std::vector<std::pair<point, point>> edges;
        double minx = 0, maxx = 0, miny = 0, maxy = 0, total = 0;
        bool first = true;
        for (const polygon& p : candidate_region) {
            auto add = [&](const ring& r) {
                for (std::size_t i = 0; i < r.size(); ++i) {
                    const point a = r[i], b = r[(i + 1) % r.size()];
                    edges.emplace_back(a, b);
                    total += distance(a, b);
                    if (first) minx = maxx = a.x, miny = maxy = a.y, first = false;
                    minx = std::min(minx, a.x), maxx = std::max(maxx, a.x), miny = std::min(miny, a.y), maxy = std::max(maxy, a.y);
                }
            };
            add(p.outer);
            for (const ring& h : p.holes) add(h);
        }
        empty_ = edges.empty();
        if (empty_) return;
        const double cell = std::max({total / static_cast<double>(edges.size()), (maxx - minx + maxy - miny) / 256, 4 * clear_});
        idx_ = detail::segment_index(edges, cell, clear_);
    }
    bool empty() const { return empty_; }
    double clearance() const { return clear_; }
    bool keeps_clear(point a, point b) const { return detail::keeps_clear(idx_, a, b, test_); }

private:
    detail::segment_index idx_;
    double clear_ = 0, test_ = 0;
    bool empty_ = true;
};

/// Builds the routing graph over `candidate_region` (P minus restricted areas)
/// and the geodesic distances among `candidates`.
inline geodesic_routes compute_routes(const std::vector<polygon>& candidate_region, const std::vector<point>& candidates,
                                      double clearance, const geometry_tolerances& tol = {}) {
    geodesic_routes g;
    g.candidates = candidates;
    const clearance_test sight(candidate_region, clearance, tol);
    const std::size_t n = candidates.size();
    g.distance.assign(n * n, geodesic_routes::unreachable);
    g.last_corner.assign(n * n, -1);
    g.corners_seen.assign(n, {});
    if (sight.empty()) return g;

    // Corner nodes that keep the clearance themselves.
    for (const point& c : detail::corner_nodes(candidate_region, sight.clearance() * (1 + tol.corner_push)))
        if (sight.keeps_clear(c, c)) g.corners.push_back(c);
    const std::size_t k = g.corners.size();
    g.corner_distance.assign(k * k, geodesic_routes::unreachable);
    g.corner_next.assign(k * k, -1);
    for (std::size_t i = 0; i < k; ++i) {
        g.corner_distance[i * k + i] = 0;
        g.corner_next[i * k + i] = static_cast<std::int32_t>(i);
        for (std::size_t j = i + 1; j < k; ++j)
            if (sight.keeps_clear(g.corners[i], g.corners[j])) {
                const double d = distance(g.corners[i], g.corners[j]);
                g.corner_distance[i * k + j] = g.corner_distance[j * k + i] = d;
                g.corner_next[i * k + j] = static_cast<std::int32_t>(j);
                g.corner_next[j * k + i] = static_cast<std::int32_t>(i);
            }
    }
    // Floyd-Warshall on the corner graph (next-hop matrix for the paths).
    for (std::size_t m = 0; m < k; ++m)
        for (std::size_t i = 0; i < k; ++i) {
            const double dim = g.corner_distance[i * k + m];
            if (!(dim < geodesic_routes::unreachable)) continue;
            for (std::size_t j = 0; j < k; ++j) {
                const double v = dim + g.corner_distance[m * k + j];
                if (v < g.corner_distance[i * k + j]) {
                    g.corner_distance[i * k + j] = v;
                    g.corner_next[i * k + j] = g.corner_next[i * k + m];
                }
            }
        }
    for (std::size_t a = 0; a < n; ++a)
        for (std::size_t c = 0; c < k; ++c)
            if (sight.keeps_clear(candidates[a], g.corners[c])) g.corners_seen[a].push_back(static_cast<std::int32_t>(c));
    // Direct sight among candidates.
    std::vector<std::uint8_t> direct(n * n, 0);
    for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = a + 1; b < n; ++b)
            if (sight.keeps_clear(candidates[a], candidates[b])) direct[a * n + b] = direct[b * n + a] = 1;
    std::vector<double> via(k);
    for (std::size_t a = 0; a < n; ++a) {
        std::fill(via.begin(), via.end(), geodesic_routes::unreachable);
        for (std::int32_t c0 : g.corners_seen[a]) {
            const double d0 = distance(candidates[a], g.corners[c0]);
            const double* row = g.corner_distance.data() + static_cast<std::size_t>(c0) * k;
            for (std::size_t c = 0; c < k; ++c) via[c] = std::min(via[c], d0 + row[c]);
        }
        g.distance[a * n + a] = 0;
        for (std::size_t b = 0; b < n; ++b) {
            if (b == a) continue;
            if (direct[a * n + b]) {
                g.distance[a * n + b] = distance(candidates[a], candidates[b]);
                continue;
            }
            double best = geodesic_routes::unreachable;
            std::int32_t last = -1;
            for (std::int32_t c : g.corners_seen[b]) {
                const double v = via[c] + distance(g.corners[c], candidates[b]);
                if (v < best) best = v, last = c;
            }
            g.distance[a * n + b] = best;
            g.last_corner[a * n + b] = last;
        }
    }
    // Both directions by the shorter of the two (floating sums may differ).
    for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = a + 1; b < n; ++b) {
            double& x = g.distance[a * n + b];
            double& y = g.distance[b * n + a];
            x = y = std::min(x, y);
        }
    return g;
}

/// Geodesic travel between arbitrary points (standpoints moved off the grid),
/// over the corner graph of computed routes: straight when in sight, else
/// through the corners each end sees. Valid while `routes` lives.
class free_point_router {
public:
    free_point_router(const geodesic_routes& routes, const std::vector<polygon>& candidate_region, double clearance,
                      const geometry_tolerances& tol = {})
        : routes_(&routes), sight_(candidate_region, clearance, tol) {}

    /// The corners in straight sight of p.
    std::vector<std::int32_t> corners_seen(point p) const {
        std::vector<std::int32_t> out;
        for (std::size_t c = 0; c < routes_->corners.size(); ++c)
            if (sight_.keeps_clear(p, routes_->corners[c])) out.push_back(static_cast<std::int32_t>(c));
        return out;
    }
    /// Geodesic distance a -> b given the corners each sees (unreachable: infinity).
    double distance(point a, const std::vector<std::int32_t>& seen_a, point b, const std::vector<std::int32_t>& seen_b) const {
        return best(a, seen_a, b, seen_b).length;
    }
    double distance(point a, point b) const { return distance(a, corners_seen(a), b, corners_seen(b)); }
    /// The travelled polyline a -> b (empty when unreachable).
    std::vector<point> path(point a, point b) const {
        const auto r = best(a, corners_seen(a), b, corners_seen(b));
        if (!(r.length < geodesic_routes::unreachable)) return {};
        std::vector<point> out{a};
        const std::size_t k = routes_->corners.size();
        for (std::int32_t c = r.first; c >= 0;) {
            out.push_back(routes_->corners[c]);
            if (c == r.last) break;
            c = routes_->corner_next[static_cast<std::size_t>(c) * k + r.last];
        }
        out.push_back(b);
        return out;
    }
    bool in_sight(point a, point b) const { return sight_.keeps_clear(a, b); }

private:
    struct leg {
        double length = geodesic_routes::unreachable;
        std::int32_t first = -1, last = -1; ///< corners entered and left (-1: straight)
    };
    leg best(point a, const std::vector<std::int32_t>& seen_a, point b, const std::vector<std::int32_t>& seen_b) const {
        leg r;
        if (a == b) return {0.0, -1, -1};
        if (sight_.keeps_clear(a, b)) return {scanplan::geometry::distance(a, b), -1, -1};
        const std::size_t k = routes_->corners.size();
        for (std::int32_t c0 : seen_a) {
            const double d0 = scanplan::geometry::distance(a, routes_->corners[c0]);
            const double* row = routes_->corner_distance.data() + static_cast<std::size_t>(c0) * k;
            for (std::int32_t c1 : seen_b) {
                const double v = d0 + row[c1] + scanplan::geometry::distance(routes_->corners[c1], b);
                if (v < r.length) r = {v, c0, c1};
            }
        }
        return r;
    }

    const geodesic_routes* routes_;
    clearance_test sight_;
};

} // namespace scanplan::geometry
