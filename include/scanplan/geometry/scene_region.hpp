// The scene polygon P (boundary minus the union of the obstacles, largest
// piece), P_candidate (P minus the restricted areas) and the walls of P.
#pragma once

#include "kernel.hpp"
#include "scene_description.hpp"
#include "scene_geometry.hpp"

#include <scanplan/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace scanplan::geometry {

struct scene_region {
    polygon region;                        ///< P, rounded to doubles (the canonical P downstream)
    std::vector<polygon> candidate_region; ///< P minus the restricted areas
    std::vector<polygon> restricted;       ///< union of the restricted areas
    std::vector<polygon> dropped;          ///< pieces of P that were cut off
    std::vector<wall> walls;               ///< edges of P, P to their left
    std::vector<std::pair<point, point>> dropped_walls; ///< observed walls of the dropped pieces
    std::vector<std::string> warnings;
};

namespace detail {

inline std::string feature_name(const scene_polygon_input& in, const char* role) {
    return "feature " + std::to_string(in.feature) + " (" + role + ")";
}

/// The obstacles including the boundary's own holes.
inline std::vector<scene_polygon_input> all_obstacles(const scene_description& s) {
    std::vector<scene_polygon_input> out;
    for (const ring& h : s.boundary.shape.holes) out.push_back({polygon{h, {}}, s.boundary.observe, s.boundary.feature});
    out.insert(out.end(), s.obstacles.begin(), s.obstacles.end());
    return out;
}

/// The feature whose rings pass closest to m (for labelling the walls of P).
inline const scene_polygon_input* nearest_feature(point m, const scene_polygon_input& boundary,
                                                  const std::vector<scene_polygon_input>& obstacles) {
    const scene_polygon_input* best = &boundary;
    double best_d = std::numeric_limits<double>::infinity();
    auto scan = [&](const scene_polygon_input& f) {
        auto ring_d = [&](const ring& r) {
            for (std::size_t i = 0; i < r.size(); ++i) {
                const double d = squared_distance(m, r[i], r[(i + 1) % r.size()]);
                if (d < best_d) best_d = d, best = &f;
            }
        };
        ring_d(f.shape.outer);
        for (const ring& h : f.shape.holes) ring_d(h);
    };
    for (const auto& o : obstacles) scan(o); // obstacles first: a shared edge belongs to the obstacle
    scan(boundary);
    return best;
}

} // namespace detail

/// Checks that every obstacle meets the boundary and every restricted area
/// meets P; throws scanplan::invalid_argument naming the feature otherwise.
inline void check_scene_layout(const scene_description& s) {
    const exact_polygon_with_holes outer(to_exact(polygon{s.boundary.shape.outer, {}}));
    exact_polygon_set free_space(outer);
    for (const auto& o : detail::all_obstacles(s)) {
        const exact_polygon_with_holes e = to_exact(o.shape);
        if (!CGAL::do_intersect(outer, e))
            throw invalid_argument("geometry.obstacle_outside",
                                   detail::feature_name(o, "obstacle") + ": lies wholly outside the boundary");
        free_space.difference(e);
    }
    for (const auto& r : s.restricted)
        if (!free_space.do_intersect(to_exact(r.shape)))
            throw invalid_argument("geometry.restricted_outside",
                                   detail::feature_name(r, "restricted") + ": lies wholly outside P");
}

/// Builds P and P_candidate. Throws scanplan::invalid_argument for a scene
/// whose layout is wrong (obstacle outside the boundary, empty P, ...).
inline scene_region build_scene_region(const scene_description& s) {
    scene_region out;
    check_scene_layout(s);
    const auto obstacles = detail::all_obstacles(s);
    const exact_polygon_with_holes outer(to_exact(polygon{s.boundary.shape.outer, {}}));
    exact_polygon_set blocked;
    {
        std::vector<exact_polygon_with_holes> obs;
        for (const auto& o : obstacles) obs.push_back(to_exact(o.shape));
        if (!obs.empty()) blocked.join(obs.begin(), obs.end());
    }
    exact_polygon_set free_space(outer);
    free_space.difference(blocked);
    std::vector<exact_polygon_with_holes> pieces;
    free_space.polygons_with_holes(std::back_inserter(pieces));
    if (pieces.empty()) throw invalid_argument("geometry.empty_region", "the obstacles cover the whole boundary: P is empty");
    std::vector<polygon> plain;
    for (const auto& p : pieces) plain.push_back(to_polygon(p));
    std::size_t largest = 0;
    for (std::size_t k = 1; k < plain.size(); ++k)
        if (area(plain[k]) > area(plain[largest])) largest = k;
    out.region = plain[largest];
    for (std::size_t k = 0; k < plain.size(); ++k) {
        if (k == largest) continue;
        out.warnings.push_back("P falls apart: dropped a piece of " + std::to_string(area(plain[k])) +
                               " m^2 (its walls count as uncoverable)");
        out.dropped.push_back(plain[k]);
    }

    // Restricted areas and P_candidate.
    exact_polygon_set restricted;
    {
        std::vector<exact_polygon_with_holes> rs;
        for (const auto& r : s.restricted) rs.push_back(to_exact(r.shape));
        if (!rs.empty()) restricted.join(rs.begin(), rs.end());
    }
    {
        std::vector<exact_polygon_with_holes> rp;
        restricted.polygons_with_holes(std::back_inserter(rp));
        for (const auto& p : rp) out.restricted.push_back(to_polygon(p));
        exact_polygon_set cand(pieces[largest]);
        cand.difference(restricted);
        std::vector<exact_polygon_with_holes> cp;
        cand.polygons_with_holes(std::back_inserter(cp));
        for (const auto& p : cp) out.candidate_region.push_back(to_polygon(p));
    }

    // Walls: the edges of P, labelled with the feature they come from.
    auto add_ring_walls = [&](const ring& r, int ring_index, bool keep) {
        for (std::size_t i = 0; i < r.size(); ++i) {
            const point a = r[i], b = r[(i + 1) % r.size()];
            if (a == b) continue;
            const scene_polygon_input* f = detail::nearest_feature(0.5 * (a + b), s.boundary, obstacles);
            if (keep)
                out.walls.push_back({a, b, distance(a, b), ring_index, f->feature, f->observe});
            else if (f->observe)
                out.dropped_walls.emplace_back(a, b);
        }
    };
    add_ring_walls(out.region.outer, 0, true);
    for (std::size_t h = 0; h < out.region.holes.size(); ++h) add_ring_walls(out.region.holes[h], static_cast<int>(h) + 1, true);
    for (const polygon& d : out.dropped) {
        add_ring_walls(d.outer, 0, false);
        for (const ring& h : d.holes) add_ring_walls(h, 0, false);
    }
    return out;
}

} // namespace scanplan::geometry
