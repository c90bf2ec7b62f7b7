// The CGAL boundary of the geometry layer: kernel and type aliases, and the
// conversions between CGAL's exact types and the plain `point`/`polygon`.
#pragma once

#include "point.hpp"

#include <CGAL/Arr_segment_traits_2.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Boolean_set_operations_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>

#include <vector>

namespace scanplan::geometry {

/// Exact predicates and exact (lazy) constructions.
using exact_kernel = CGAL::Exact_predicates_exact_constructions_kernel;
using exact_number = exact_kernel::FT;
using exact_point = exact_kernel::Point_2;
using exact_segment = exact_kernel::Segment_2;
using exact_polygon = CGAL::Polygon_2<exact_kernel>;
using exact_polygon_with_holes = CGAL::Polygon_with_holes_2<exact_kernel>;
using exact_polygon_set = CGAL::Polygon_set_2<exact_kernel>;
using segment_traits = CGAL::Arr_segment_traits_2<exact_kernel>;
using segment_arrangement = CGAL::Arrangement_2<segment_traits>;

inline exact_point to_exact(point p) { return exact_point(p.x, p.y); }
inline point to_point(const exact_point& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

inline exact_polygon to_exact(const ring& r) {
    exact_polygon out;
    for (const point& p : r) out.push_back(to_exact(p));
    return out;
}

inline ring to_ring(const exact_polygon& p) {
    ring out;
    out.reserve(p.size());
    for (auto v = p.vertices_begin(); v != p.vertices_end(); ++v) out.push_back(to_point(*v));
    return out;
}

/// Outer ring made counter-clockwise and holes clockwise.
inline exact_polygon_with_holes to_exact(const polygon& p) {
    exact_polygon outer = to_exact(p.outer);
    if (outer.is_clockwise_oriented()) outer.reverse_orientation();
    std::vector<exact_polygon> holes;
    for (const ring& h : p.holes) {
        holes.push_back(to_exact(h));
        if (holes.back().is_counterclockwise_oriented()) holes.back().reverse_orientation();
    }
    return exact_polygon_with_holes(outer, holes.begin(), holes.end());
}

inline polygon to_polygon(const exact_polygon_with_holes& p) {
    polygon out;
    out.outer = to_ring(p.outer_boundary());
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) out.holes.push_back(to_ring(*h));
    return out;
}

} // namespace scanplan::geometry
