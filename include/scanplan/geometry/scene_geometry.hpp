// scene_geometry: the plain-data result of the geometry pipeline that the
// planning layer consumes (candidates, coverage, overlaps, registrability, travel).
#pragma once

#include "point.hpp"
#include "scene_parameters.hpp"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace scanplan::geometry {

/// One edge of the boundary of P. Walls with observe == true form R.
struct wall {
    point a, b;          ///< P lies to the left of a -> b
    double length = 0;
    int ring = 0;        ///< 0 = outer ring of P, k = k-th hole
    int feature = -1;    ///< scene feature it comes from (-1: none)
    bool observe = false;
};

/// A part [t0, t1] (metres from wall.a) of a wall.
struct wall_part {
    int wall = 0;
    double t0 = 0, t1 = 0;
};

/// A piece of wall between consecutive critical points: every point of it is
/// observed by exactly the candidates in `observers` (sorted).
struct wall_segment {
    int wall = 0;
    double t0 = 0, t1 = 0;
    point a, b;
    point representative;  ///< midpoint
    double length = 0;
    std::vector<int> observers;
};

/// Overlaps of two candidates p < q (pairs not listed have zero overlap).
struct pair_overlap {
    int p = 0, q = 0;
    double wall = 0;      ///< L_pq [m]
    double floor = 0;     ///< A_pq [m^2]
    double distance = 0;  ///< Euclidean |pq| [m]
};

struct registrability_edge {
    int p = 0, q = 0;
    double weight = 0;
    double wall_overlap = 0, floor_overlap = 0;
};

/// A face of the arrangement of the range-limited floor visibility regions
/// (exact): all its points are seen by the same candidates.
struct floor_face {
    point representative;
    double area = 0;
    std::vector<int> observers;
};

/// Geodesic travel among candidates: distances and path polylines inside
/// P minus the restricted areas, keeping `clearance` from every wall.
struct geodesic_routes {
    std::vector<point> corners;                 ///< convex corners pushed out by clearance
    std::vector<double> corner_distance;        ///< K x K, row-major (infinity: unreachable)
    std::vector<std::int32_t> corner_next;      ///< K x K: next corner on the path i -> j (-1: direct)
    std::vector<std::vector<std::int32_t>> corners_seen; ///< per candidate: corners in straight sight
    std::vector<double> distance;               ///< n x n, row-major, geodesic (infinity: unreachable)
    std::vector<std::int32_t> last_corner;      ///< n x n: corner before b on the path a -> b (-1: direct)
    std::vector<point> candidates;
    static constexpr double unreachable = std::numeric_limits<double>::infinity();

    std::size_t size() const { return candidates.size(); }
    double operator()(int a, int b) const { return distance[static_cast<std::size_t>(a) * size() + b]; }
    /// The travelled polyline a -> b (empty when unreachable).
    std::vector<point> path(int a, int b) const;
};

struct stage_seconds {
    double polygon = 0, candidates = 0, visibility = 0, segments = 0, overlaps = 0,
           registrability = 0, routing = 0, floor = 0, total = 0;
};

struct scene_geometry {
    scene_parameters parameters;
    polygon region;                        ///< P (the largest piece)
    std::vector<polygon> candidate_region; ///< P_candidate = P minus restricted areas
    std::vector<polygon> restricted;       ///< union of the restricted areas
    std::vector<polygon> dropped;          ///< pieces of P that were cut off and dropped
    std::vector<wall> walls;               ///< edges of P
    std::vector<point> candidates;         ///< grid points, then fixed points not on the grid
    std::vector<int> fixed;                ///< candidate ids that every plan must contain
    std::vector<ring> visibility;          ///< per candidate: visibility polygon in P (unlimited range)
    std::vector<std::vector<wall_part>> observed; ///< per candidate: observed wall parts
    std::vector<wall_segment> segments;    ///< coverable pieces of R, with their coverage rows
    std::vector<wall_segment> uncoverable; ///< pieces of R no candidate observes
    std::vector<std::pair<point, point>> dropped_walls; ///< observed walls of dropped pieces (uncoverable)
    double wall_length = 0, coverable_length = 0, uncoverable_length = 0;
    std::vector<pair_overlap> overlaps;    ///< every pair within 2 * max_range with a non-zero overlap
    std::vector<registrability_edge> registrability;
    std::vector<floor_face> floor_faces;   ///< only with observe_floor: the faces whose rows are not implied
    std::size_t floor_arrangement_faces = 0; ///< only with observe_floor: every seen face (piece) of the strips' arrangements
    std::size_t floor_strips = 0;          ///< only with observe_floor: vertical strips the arrangement was cut into
    geodesic_routes routes;
    stage_seconds seconds;
    std::vector<std::string> warnings;
    bool interrupted = false;              ///< a stop request ended the pipeline early (results partial)
};

inline std::vector<point> geodesic_routes::path(int a, int b) const {
    const std::size_t n = size();
    const double d = (*this)(a, b);
    if (!(d < unreachable)) return {};
    const point pa = candidates[a], pb = candidates[b];
    const std::int32_t last = last_corner[static_cast<std::size_t>(a) * n + b];
    if (a == b) return {pa};
    if (last < 0) return {pa, pb};
    const std::size_t k = corners.size();
    // The entry corner: the corner seen from a on a shortest path to `last`.
    std::int32_t entry = -1;
    double best = unreachable;
    for (std::int32_t c : corners_seen[a]) {
        const double v = scanplan::geometry::distance(pa, corners[c]) + corner_distance[static_cast<std::size_t>(c) * k + last];
        if (v < best) best = v, entry = c;
    }
    std::vector<point> out{pa};
    for (std::int32_t c = entry; c >= 0;) {
        out.push_back(corners[c]);
        if (c == last) break;
        c = corner_next[static_cast<std::size_t>(c) * k + last];
    }
    out.push_back(pb);
    return out;
}

} // namespace scanplan::geometry
