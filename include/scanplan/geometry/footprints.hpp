// Building footprints to obstacles: the exact union (CGAL Booleans) of touching
// or overlapping parts, with the parts that make up each merged obstacle.
#pragma once

#include "kernel.hpp"

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <limits>
#include <vector>

namespace scanplan::geometry {

/// One polygon of a footprint as simple rings (the ring reader's repaired
/// loops): its area is the union of the outer loops minus the union of the holes.
struct footprint_polygon {
    std::vector<ring> outers;
    std::vector<ring> holes;
};

/// One footprint (a building or building part): the union of its polygons.
struct footprint_part {
    std::vector<footprint_polygon> polygons;
};

/// A merged obstacle: outer ring counter-clockwise, holes (courtyards) clockwise,
/// and the indices of the parts it is made of (ascending).
struct merged_footprint {
    polygon shape;
    std::vector<std::size_t> parts;
    std::size_t filled_holes = 0; ///< courtyards filled in (fill_holes)
    double filled_area = 0;       ///< their area (including obstacles inside them)
};

namespace detail {

struct box2 {
    double minx = std::numeric_limits<double>::infinity(), miny = minx;
    double maxx = -std::numeric_limits<double>::infinity(), maxy = maxx;
    void add(const ring& r) {
        for (const point& p : r) minx = std::min(minx, p.x), maxx = std::max(maxx, p.x), miny = std::min(miny, p.y), maxy = std::max(maxy, p.y);
    }
    bool meets(const box2& o) const { return minx <= o.maxx && o.minx <= maxx && miny <= o.maxy && o.miny <= maxy; }
};

inline exact_polygon ccw(const ring& r) {
    exact_polygon p = to_exact(r);
    if (p.is_clockwise_oriented()) p.reverse_orientation();
    return p;
}

/// The part's area as polygons with holes (exact).
inline std::vector<exact_polygon_with_holes> part_region(const footprint_part& part) {
    if (part.polygons.size() == 1 && part.polygons[0].outers.size() == 1 && part.polygons[0].holes.empty())
        return {exact_polygon_with_holes(ccw(part.polygons[0].outers[0]))};
    exact_polygon_set all;
    for (const footprint_polygon& fp : part.polygons) {
        std::vector<exact_polygon_with_holes> outers;
        for (const ring& r : fp.outers) outers.emplace_back(ccw(r));
        if (outers.empty()) continue;
        exact_polygon_set s;
        s.join(outers.begin(), outers.end());
        for (const ring& h : fp.holes) s.difference(ccw(h));
        all.join(s);
    }
    std::vector<exact_polygon_with_holes> out;
    all.polygons_with_holes(std::back_inserter(out));
    return out;
}

/// p without the vertices that lie exactly on the straight line between their
/// neighbours (left where parts met along a wall): the same point set.
inline exact_polygon without_collinear(const exact_polygon& p) {
    std::vector<exact_point> v(p.vertices_begin(), p.vertices_end());
    for (bool again = true; again && v.size() > 3;) {
        again = false;
        for (std::size_t i = 0; i < v.size() && v.size() > 3; ++i) {
            const std::size_t n = v.size();
            const exact_point& a = v[(i + n - 1) % n];
            const exact_point& b = v[i];
            const exact_point& c = v[(i + 1) % n];
            if (CGAL::collinear(a, b, c) && CGAL::collinear_are_strictly_ordered_along_line(a, b, c)) {
                v.erase(v.begin() + static_cast<long>(i));
                again = true;
                break;
            }
        }
    }
    return exact_polygon(v.begin(), v.end());
}

} // namespace detail

/// Merges the parts into obstacles: every connected piece of their union (parts
/// that share a wall or overlap become one obstacle). Obstacles come in the order
/// of their first part. Degenerate parts (zero area) belong to no obstacle.
/// Vertices exactly on a straight wall are dropped. `fill_holes`: courtyards are
/// filled in, and obstacles inside them join the obstacle round them.
inline std::vector<merged_footprint> merge_footprints(const std::vector<footprint_part>& parts, bool fill_holes = false) {
    std::vector<std::vector<exact_polygon_with_holes>> regions(parts.size());
    std::vector<exact_polygon_with_holes> all;
    std::vector<detail::box2> part_box(parts.size());
    for (std::size_t k = 0; k < parts.size(); ++k) {
        regions[k] = detail::part_region(parts[k]);
        all.insert(all.end(), regions[k].begin(), regions[k].end());
        for (const footprint_polygon& fp : parts[k].polygons)
            for (const ring& r : fp.outers) part_box[k].add(r);
    }
    std::vector<exact_polygon_with_holes> pieces;
    if (!all.empty()) {
        exact_polygon_set u;
        u.join(all.begin(), all.end());
        u.polygons_with_holes(std::back_inserter(pieces));
    }
    std::vector<merged_footprint> out(pieces.size());
    std::vector<detail::box2> piece_box(pieces.size());
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        std::vector<exact_polygon> holes;
        for (auto h = pieces[i].holes_begin(); h != pieces[i].holes_end(); ++h) holes.push_back(detail::without_collinear(*h));
        pieces[i] = exact_polygon_with_holes(detail::without_collinear(pieces[i].outer_boundary()), holes.begin(), holes.end());
        out[i].shape = to_polygon(pieces[i]);
        piece_box[i].add(out[i].shape.outer);
    }
    // Each part lies in exactly one piece: the one it overlaps with positive area
    // (Booleans are regularised: pieces that only touch the part do not count).
    for (std::size_t k = 0; k < parts.size(); ++k) {
        if (regions[k].empty()) continue;
        std::vector<std::size_t> near;
        for (std::size_t i = 0; i < pieces.size(); ++i)
            if (piece_box[i].meets(part_box[k])) near.push_back(i);
        std::size_t owner = pieces.size();
        if (near.size() == 1) {
            owner = near[0];
        } else {
            exact_polygon_set part;
            part.join(regions[k].begin(), regions[k].end());
            for (std::size_t i : near) {
                exact_polygon_set s(pieces[i]);
                s.intersection(part);
                if (!s.is_empty()) {
                    owner = i;
                    break;
                }
            }
        }
        if (owner < pieces.size()) out[owner].parts.push_back(k);
    }
    if (fill_holes) {
        // A piece inside another's courtyard lies strictly inside its outer ring.
        std::vector<std::size_t> host(pieces.size(), pieces.size());
        for (std::size_t i = 0; i < pieces.size(); ++i) {
            if (pieces[i].number_of_holes() == 0) continue;
            for (std::size_t k = 0; k < pieces.size(); ++k)
                if (k != i && piece_box[i].meets(piece_box[k]) &&
                    pieces[i].outer_boundary().bounded_side(pieces[k].outer_boundary()[0]) == CGAL::ON_BOUNDED_SIDE)
                    host[k] = i;
        }
        for (std::size_t i = 0; i < pieces.size(); ++i) {
            out[i].filled_holes = out[i].shape.holes.size();
            out[i].filled_area = area(polygon{out[i].shape.outer, {}}) - area(out[i].shape);
            out[i].shape.holes.clear();
        }
        for (std::size_t k = 0; k < pieces.size(); ++k) {
            std::size_t top = host[k];
            while (top < pieces.size() && host[top] < pieces.size()) top = host[top];
            if (top < pieces.size()) {
                out[top].parts.insert(out[top].parts.end(), out[k].parts.begin(), out[k].parts.end());
                out[k].parts.clear();
            }
        }
        for (auto& m : out) std::sort(m.parts.begin(), m.parts.end());
    }
    out.erase(std::remove_if(out.begin(), out.end(), [](const merged_footprint& m) { return m.parts.empty(); }), out.end());
    std::sort(out.begin(), out.end(), [](const merged_footprint& a, const merged_footprint& b) { return a.parts[0] < b.parts[0]; });
    return out;
}

} // namespace scanplan::geometry
