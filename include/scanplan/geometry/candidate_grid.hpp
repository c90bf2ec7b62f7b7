// The candidate grid by the spec's rule: (minx + i g, miny + j g) inside P,
// outside every restricted area, at least `clearance` from all of them; plus fixed points.
#pragma once

#include "geometry_tolerances.hpp"
#include "kernel.hpp"
#include "scene_description.hpp"
#include "scene_region.hpp"

#include <scanplan/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace scanplan::geometry {

struct candidate_set {
    std::vector<point> points; ///< grid points (row by row), then fixed points not on the grid
    std::vector<int> fixed;    ///< ids of the fixed standpoints
    std::vector<std::string> warnings;
};

namespace detail {

struct edge_list {
    std::vector<std::pair<point, point>> edges;
    void add(const ring& r) {
        for (std::size_t i = 0; i < r.size(); ++i) edges.emplace_back(r[i], r[(i + 1) % r.size()]);
    }
    void add(const polygon& p) {
        add(p.outer);
        for (const ring& h : p.holes) add(h);
    }
};

/// Is the distance from c to every edge at least `clear`? Exact: a double
/// filter decides the clear cases, exact arithmetic the close ones.
inline bool keeps_clearance(point c, const edge_list& el, double clear, double filter) {
    const double c2 = clear * clear;
    const double slack = filter * std::max(c2, 1.0);
    for (const auto& [a, b] : el.edges) {
        if (std::min(a.x, b.x) - c.x > clear || c.x - std::max(a.x, b.x) > clear ||
            std::min(a.y, b.y) - c.y > clear || c.y - std::max(a.y, b.y) > clear)
            continue;
        const double d2 = squared_distance(c, a, b);
        if (d2 > c2 + slack) continue;
        if (d2 < c2 - slack) return false;
        const exact_number e = CGAL::squared_distance(to_exact(c), exact_segment(to_exact(a), to_exact(b)));
        if (e < exact_number(clear) * exact_number(clear)) return false;
    }
    return true;
}

/// Where c lies with respect to a polygon with holes (exact).
inline CGAL::Bounded_side locate(point c, const exact_polygon_with_holes& p) {
    const exact_point q = to_exact(c);
    const auto s = p.outer_boundary().bounded_side(q);
    if (s != CGAL::ON_BOUNDED_SIDE) return s;
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) {
        const auto t = h->bounded_side(q);
        if (t == CGAL::ON_BOUNDARY) return CGAL::ON_BOUNDARY;
        if (t == CGAL::ON_BOUNDED_SIDE) return CGAL::ON_UNBOUNDED_SIDE;
    }
    return CGAL::ON_BOUNDED_SIDE;
}

} // namespace detail

/// The spec's rule for a standpoint position: inside P, outside every
/// restricted area, and at least `clearance` from every obstacle, restricted
/// area and the boundary (exact). Used for the grid and for moved standpoints.
class standpoint_test {
public:
    standpoint_test(const polygon& region, const std::vector<polygon>& restricted, double clearance,
                    const geometry_tolerances& tol = {})
        : P_(to_exact(region)), clearance_(clearance), filter_(tol.filter) {
        walls_.add(region);
        for (const polygon& p : restricted) {
            walls_.add(p);
            R_.push_back(to_exact(p));
        }
    }

    /// Inside P (not on its boundary) and outside the restricted areas.
    bool inside(point c) const { return detail::locate(c, P_) == CGAL::ON_BOUNDED_SIDE && !restricted(c); }
    /// On or inside a restricted area.
    bool restricted(point c) const {
        for (const auto& e : R_)
            if (detail::locate(c, e) != CGAL::ON_UNBOUNDED_SIDE) return true;
        return false;
    }
    bool keeps_clearance(point c) const { return detail::keeps_clearance(c, walls_, clearance_, filter_); }
    /// Where a standpoint may be: the whole rule.
    bool admissible(point c) const { return keeps_clearance(c) && inside(c); }
    const exact_polygon_with_holes& region() const { return P_; }
    const std::vector<exact_polygon_with_holes>& restricted_areas() const { return R_; }

private:
    detail::edge_list walls_;
    exact_polygon_with_holes P_;
    std::vector<exact_polygon_with_holes> R_;
    double clearance_, filter_;
};

/// Most grid points make_candidates enumerates (the bundled scenes need < 1e6).
inline constexpr double max_grid_points = 1e7;

inline candidate_set make_candidates(const scene_description& s, const scene_region& r,
                                     const scene_parameters& par, const geometry_tolerances& tol = {}) {
    candidate_set out;
    const ring& outer = s.boundary.shape.outer;
    if (outer.empty()) return out;
    double minx = outer[0].x, miny = outer[0].y, maxx = minx, maxy = miny;
    for (const point& p : outer) {
        minx = std::min(minx, p.x), miny = std::min(miny, p.y);
        maxx = std::max(maxx, p.x), maxy = std::max(maxy, p.y);
    }
    const standpoint_test test(r.region, r.restricted, par.clearance, tol);
    const double g = par.grid_size;
    // Refuse grids that cannot be enumerated (and whose counts would not fit a long).
    const double cols = std::floor((maxx - minx) / g) + 1, rows = std::floor((maxy - miny) / g) + 1;
    if (!(cols * rows <= max_grid_points)) {
        char why[160];
        std::snprintf(why, sizeof why, "grid_size %g m gives %.6g x %.6g grid points over the boundary's bounding box (at most %g)",
                      g, cols, rows, max_grid_points);
        throw invalid_argument("geometry.grid_too_large", why);
    }
    const long ni = static_cast<long>(cols) - 1, nj = static_cast<long>(rows) - 1;
    for (long j = 0; j <= nj; ++j)
        for (long i = 0; i <= ni; ++i) {
            const point c{minx + static_cast<double>(i) * g, miny + static_cast<double>(j) * g};
            if (test.admissible(c)) out.points.push_back(c);
        }
    for (std::size_t k = 0; k < s.fixed.size(); ++k) {
        const point f = s.fixed[k];
        const std::string name = "feature " + std::to_string(k < s.fixed_features.size() ? s.fixed_features[k] : -1) + " (fixed)";
        if (detail::locate(f, test.region()) == CGAL::ON_UNBOUNDED_SIDE)
            throw invalid_argument("geometry.fixed_outside", name + ": lies outside P");
        for (const auto& e : test.restricted_areas())
            if (detail::locate(f, e) == CGAL::ON_BOUNDED_SIDE)
                throw invalid_argument("geometry.fixed_restricted", name + ": lies inside a restricted area");
        if (!test.keeps_clearance(f))
            out.warnings.push_back(name + ": closer than the clearance to a wall or restricted area");
        auto it = std::find(out.points.begin(), out.points.end(), f);
        int id = static_cast<int>(it - out.points.begin());
        if (it == out.points.end()) out.points.push_back(f);
        if (std::find(out.fixed.begin(), out.fixed.end(), id) == out.fixed.end()) out.fixed.push_back(id);
    }
    return out;
}

} // namespace scanplan::geometry
