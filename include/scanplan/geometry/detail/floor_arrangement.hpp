// The exact floor faces of `observe_floor`: the arrangement (CGAL, segments
// and circular arcs) of every candidate's range-limited visibility region.
#pragma once

#include "../point.hpp"

#include <CGAL/Arr_circle_segment_traits_2.h>
#include <CGAL/Arr_curve_data_traits_2.h>
#include <CGAL/Arr_extended_dcel.h>
#include <CGAL/Arrangement_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Cartesian.h>
#include <CGAL/Exact_rational.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

namespace scanplan::geometry::detail::floor_arrangement {

/// Exact rationals without lazy evaluation: the traits filter their own
/// one-root numbers, and this is leaner and faster than Epeck here (measured).
using kernel = CGAL::Cartesian<CGAL::Exact_rational>;
using input_kernel = CGAL::Exact_predicates_exact_constructions_kernel; ///< the visibility polygons' kernel
using base_traits = CGAL::Arr_circle_segment_traits_2<kernel>;

/// The owners of a curve: the ids whose region boundary it is part of. Two
/// overlapping curves keep both lists, so a boundary met twice toggles twice.
using owners = std::vector<int>;
struct merge_owners {
    owners operator()(const owners& a, const owners& b) const {
        owners out(a);
        out.insert(out.end(), b.begin(), b.end());
        return out;
    }
};
using traits = CGAL::Arr_curve_data_traits_2<base_traits, owners, merge_owners>;
using curve = traits::Curve_2;
using x_curve = traits::X_monotone_curve_2;
using arrangement = CGAL::Arrangement_2<traits, CGAL::Arr_face_extended_dcel<traits, int>>;

/// Fixed-width bit set over owner ids.
struct bitset {
    std::vector<std::uint64_t> words;
    explicit bitset(std::size_t n = 0) : words((n + 63) / 64, 0) {}
    void flip(int i) { words[static_cast<std::size_t>(i) >> 6] ^= std::uint64_t{1} << (i & 63); }
    bool test(int i) const { return (words[static_cast<std::size_t>(i) >> 6] >> (i & 63)) & 1u; }
    bool operator==(const bitset& o) const { return words == o.words; }
};

/// Visits every face of `arr` once, depth first from the unbounded face, with
/// the parity of each owner's boundary crossings on the way: bit i of `seen`
/// is set when the face lies inside the closed curves owned by i (even-odd).
/// visit(face, seen, count) may set the face's data to anything >= 0 (-1
/// marks faces not visited yet); count is the number of bits set.
template <class Visit>
void walk_faces(arrangement& arr, std::size_t owner_count, const Visit& visit) {
    using face_h = arrangement::Face_handle;
    using halfedge_h = arrangement::Halfedge_handle;
    using circ = arrangement::Ccb_halfedge_circulator;
    for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) f->set_data(-1);
    bitset seen(owner_count);
    std::size_t count = 0;
    auto toggle = [&](halfedge_h h) {
        for (int o : h->curve().data()) {
            count += seen.test(o) ? std::size_t(-1) : 1;
            seen.flip(o);
        }
    };
    struct frame {
        face_h f;
        halfedge_h entered;            ///< the parent's halfedge crossed into f (none at the root)
        bool root = false, on_outer = false, started = false;
        circ cur, first;
        arrangement::Inner_ccb_iterator hole;
    };
    // The next boundary halfedge of the frame's face (outer cycle, then each
    // hole's), or false when all are done.
    auto start_hole = [](frame& fr, halfedge_h& out) {
        if (fr.hole == fr.f->inner_ccbs_end()) return false;
        fr.cur = fr.first = *fr.hole;
        out = fr.cur;
        return true;
    };
    auto next = [&](frame& fr, halfedge_h& out) {
        if (!fr.started) {
            fr.started = true;
            fr.hole = fr.f->inner_ccbs_begin();
            if (fr.f->is_unbounded()) return start_hole(fr, out);
            fr.on_outer = true;
            fr.cur = fr.first = fr.f->outer_ccb();
            out = fr.cur;
            return true;
        }
        if (++fr.cur != fr.first) {
            out = fr.cur;
            return true;
        }
        if (fr.on_outer) fr.on_outer = false;
        else ++fr.hole;
        return start_hole(fr, out);
    };
    std::vector<frame> stack;
    auto enter = [&](face_h f, halfedge_h via, bool root) {
        if (!root) toggle(via);
        f->set_data(0);
        visit(f, static_cast<const bitset&>(seen), count);
        frame fr;
        fr.f = f, fr.entered = via, fr.root = root;
        stack.push_back(fr);
    };
    enter(arr.unbounded_face(), halfedge_h(), true);
    while (!stack.empty()) {
        halfedge_h h;
        if (next(stack.back(), h)) {
            const face_h g = h->twin()->face();
            if (g->data() < 0) enter(g, h, false);
        } else {
            if (!stack.back().root) toggle(stack.back().entered);
            stack.pop_back();
        }
    }
}

inline point approx(const base_traits::Point_2& p) { return {CGAL::to_double(p.x()), CGAL::to_double(p.y())}; }

/// The supporting circle of an arc, in doubles.
struct approx_circle {
    point centre;
    double r2 = 0, r = 0;
};
inline approx_circle circle_of(const x_curve& cv) {
    const auto c = cv.supporting_circle();
    const double r2 = CGAL::to_double(c.squared_radius());
    return {{CGAL::to_double(c.center().x()), CGAL::to_double(c.center().y())}, r2, std::sqrt(r2)};
}

/// Does an x-monotone arc run over the top half of its circle?
inline bool is_upper(const x_curve& cv) { return cv.is_directed_right() == (cv.orientation() == CGAL::CLOCKWISE); }

/// Calls fn(circulator) for each boundary cycle of a face: the outer one
/// (bounded faces), then each hole's.
template <class Face, class Fn>
void for_each_cycle(Face f, const Fn& fn) {
    if (!f->is_unbounded()) fn(f->outer_ccb());
    for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end(); ++hole) fn(*hole);
}

/// The boundary of {x in vis : dmin <= |x - c| <= dmax} (vis read even-odd)
/// as x-monotone curves owned by `id`. vis has exact vertices, so edges along
/// a wall are collinear with it in every candidate's region.
inline void region_boundary(const CGAL::Polygon_2<input_kernel>& vis, point centre, double dmin, double dmax, int id,
                            std::vector<x_curve>& out) {
    enum : int { inside_ring = 0, inside_outer = 1, inside_inner = 2 };
    std::vector<curve> curves;
    auto cv = [](const input_kernel::Point_2& p) { return kernel::Point_2(CGAL::exact(p.x()), CGAL::exact(p.y())); };
    const kernel::Point_2 c(centre.x, centre.y);
    for (auto e = vis.edges_begin(); e != vis.edges_end(); ++e)
        if (!e->is_degenerate()) curves.emplace_back(base_traits::Curve_2(kernel::Segment_2(cv(e->source()), cv(e->target()))), owners{inside_ring});
    if (curves.empty()) return;
    curves.emplace_back(base_traits::Curve_2(c, kernel::FT(dmax), CGAL::COUNTERCLOCKWISE), owners{inside_outer});
    if (dmin > 0) curves.emplace_back(base_traits::Curve_2(c, kernel::FT(dmin), CGAL::COUNTERCLOCKWISE), owners{inside_inner});
    arrangement arr;
    CGAL::insert(arr, curves.begin(), curves.end());
    walk_faces(arr, 3, [](arrangement::Face_handle f, const bitset& b, std::size_t) {
        f->set_data(b.test(inside_ring) && b.test(inside_outer) && !b.test(inside_inner) ? 1 : 0);
    });
    for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e)
        if (e->face()->data() != e->twin()->face()->data()) out.emplace_back(e->curve(), owners{id});
}

/// The x-range and y-range of a set of x-monotone curves (approximate, in doubles).
struct curve_bounds {
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    void add(const x_curve& cv) {
        for (const auto* p : {&cv.left(), &cv.right()}) {
            const point a = approx(*p);
            x0 = std::min(x0, a.x), x1 = std::max(x1, a.x), y0 = std::min(y0, a.y), y1 = std::max(y1, a.y);
        }
        if (cv.is_circular()) { // the arc's top or bottom may lie between its ends
            const approx_circle c = circle_of(cv);
            y0 = std::min(y0, c.centre.y - c.r), y1 = std::max(y1, c.centre.y + c.r);
        }
    }
};

/// A piece of a strip's boundary line inside one candidate's region.
struct line_piece {
    base_traits::Point_2 lo, hi; ///< lower and upper end (on the line)
    int owner = 0;
};

/// The pieces of a strip's region boundaries that lie on one strip line:
/// cut at every piece's ends into elementary intervals, each one curve owned
/// by every candidate whose piece covers it (so the strip's arrangement sees
/// no overlapping segments there). Appended to out.
inline void merge_line_pieces(double x, std::vector<line_piece>& pieces, std::vector<x_curve>& out) {
    if (pieces.empty()) return;
    using point2 = base_traits::Point_2;
    std::vector<point2> ends;
    for (const auto& p : pieces) ends.push_back(p.lo), ends.push_back(p.hi);
    auto less = [](const point2& a, const point2& b) { return CGAL::compare(a.y(), b.y()) == CGAL::SMALLER; };
    auto same = [](const point2& a, const point2& b) { return CGAL::compare(a.y(), b.y()) == CGAL::EQUAL; };
    std::sort(ends.begin(), ends.end(), less);
    ends.erase(std::unique(ends.begin(), ends.end(), same), ends.end());
    std::vector<owners> cover(ends.size() - 1);
    for (const auto& p : pieces) {
        const std::size_t a = static_cast<std::size_t>(std::lower_bound(ends.begin(), ends.end(), p.lo, less) - ends.begin());
        const std::size_t b = static_cast<std::size_t>(std::lower_bound(ends.begin(), ends.end(), p.hi, less) - ends.begin());
        for (std::size_t k = a; k < b; ++k) cover[k].push_back(p.owner);
    }
    const kernel::Line_2 line(kernel::Point_2(x, 0), kernel::Point_2(x, 1));
    for (std::size_t k = 0; k + 1 < ends.size(); ++k)
        if (!cover[k].empty()) out.emplace_back(base_traits::X_monotone_curve_2(line, ends[k], ends[k + 1]), std::move(cover[k]));
    pieces.clear();
}

/// Cuts a closed region boundary (curves owned by `id`) at the vertical lines
/// x = cuts[i] (sorted): the boundary of region ∩ strip s, where strip s lies
/// between cuts[s - 1] and cuts[s], goes to strips[s] (its pieces off the
/// lines) and to left[s] / right[s] (its pieces on the strip's left and right
/// line). Exact: the lines are inserted into the region's own arrangement, and
/// every piece is placed by exact comparisons of its end points with the cuts.
inline void split_region(const std::vector<x_curve>& region, const std::vector<double>& cuts, int id,
                         std::vector<std::vector<x_curve>>& strips, std::vector<std::vector<line_piece>>& left,
                         std::vector<std::vector<line_piece>>& right) {
    if (region.empty()) return;
    curve_bounds b;
    for (const auto& cv : region) b.add(cv);
    // A margin well above rounding: a line that only nearly touches the region is inserted too.
    const double margin = 1e-6 * (1 + std::abs(b.x0) + std::abs(b.x1));
    b.x0 -= margin, b.x1 += margin;
    using coord = base_traits::Point_2::CoordNT;
    const std::size_t first = static_cast<std::size_t>(std::lower_bound(cuts.begin(), cuts.end(), b.x0) - cuts.begin());
    const std::size_t last = static_cast<std::size_t>(std::upper_bound(cuts.begin(), cuts.end(), b.x1) - cuts.begin());
    if (first == last) { // no line crosses the region: it lies in one strip
        auto& out = strips[first];
        for (const auto& cv : region) out.emplace_back(cv, owners{id});
        return;
    }
    arrangement arr;
    std::vector<x_curve> curves;
    for (const auto& cv : region) curves.emplace_back(cv, owners{0});
    for (std::size_t i = first; i < last; ++i)
        curves.emplace_back(base_traits::X_monotone_curve_2(kernel::Point_2(cuts[i], b.y0 - 1), kernel::Point_2(cuts[i], b.y1 + 1)),
                            owners{});
    CGAL::insert(arr, curves.begin(), curves.end());
    // Strip of an edge that crosses no line: the number of lines left of its right end.
    auto strip_of = [&](const x_curve& cv) {
        std::size_t s = first;
        while (s < last && CGAL::compare(coord(kernel::FT(cuts[s])), cv.right().x()) == CGAL::SMALLER) ++s;
        return s;
    };
    auto on_line = [&](const x_curve& cv, std::size_t& line) {
        if (!cv.is_linear() || !cv.is_vertical()) return false;
        for (line = first; line < last; ++line)
            if (CGAL::compare(coord(kernel::FT(cuts[line])), cv.left().x()) == CGAL::EQUAL) return true;
        return false;
    };
    // Face data: 0 outside the region, else 1 + its strip.
    walk_faces(arr, 1, [](arrangement::Face_handle f, const bitset& in, std::size_t) { f->set_data(in.test(0) ? 1 : 0); });
    for (auto f = arr.faces_begin(); f != arr.faces_end(); ++f) {
        if (f->data() == 0 || f->is_unbounded()) continue;
        auto h = f->outer_ccb(), start = h;
        std::size_t line = 0;
        while (on_line(h->curve(), line) && ++h != start) {}
        f->set_data(1 + static_cast<int>(strip_of(h->curve())));
    }
    for (auto e = arr.edges_begin(); e != arr.edges_end(); ++e) {
        const int a = e->face()->data(), c = e->twin()->face()->data();
        if (a == 0 && c == 0) continue;
        // Does the edge bound region ∩ strip s (exactly one side in both)?
        auto bounds = [&](std::size_t s) { return (a == static_cast<int>(s) + 1) != (c == static_cast<int>(s) + 1); };
        std::size_t line = 0;
        if (on_line(e->curve(), line)) { // strip `line` lies left of it, strip line + 1 right
            const line_piece piece{e->curve().left(), e->curve().right(), id};
            if (bounds(line)) right[line].push_back(piece);
            if (bounds(line + 1)) left[line + 1].push_back(piece);
        } else if (const std::size_t s = strip_of(e->curve()); bounds(s)) {
            strips[s].emplace_back(e->curve(), owners{id});
        }
    }
}

/// Signed area enclosed by the halfedges of a boundary cycle (Green's
/// theorem, closed form on arcs), and the y-range it spans.
template <class Circulator>
double cycle_area(Circulator first, double& ylo, double& yhi) {
    double twice = 0;
    auto h = first;
    do {
        const point a = approx(h->source()->point()), b = approx(h->target()->point());
        ylo = std::min({ylo, a.y, b.y}), yhi = std::max({yhi, a.y, b.y});
        const auto& cv = h->curve();
        if (cv.is_linear()) {
            twice += a.x * b.y - b.x * a.y;
        } else {
            const approx_circle c = circle_of(cv);
            const point o = c.centre;
            const double r2 = c.r2;
            // Does the halfedge run the way the curve is oriented?
            const bool along = (h->direction() == CGAL::ARR_LEFT_TO_RIGHT) == cv.is_directed_right();
            const bool ccw = (cv.orientation() == CGAL::COUNTERCLOCKWISE) == along;
            const double cr = (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
            const double dt = (a.x - o.x) * (b.x - o.x) + (a.y - o.y) * (b.y - o.y);
            double phi = std::atan2(cr, dt);
            if (ccw && phi < 0) phi += 2 * std::numbers::pi;
            if (!ccw && phi > 0) phi -= 2 * std::numbers::pi;
            twice += o.x * (b.y - a.y) - o.y * (b.x - a.x) + r2 * phi;
            // An x-monotone arc can bulge past its end points in y, up to its circle's top or bottom.
            if (is_upper(cv)) yhi = std::max(yhi, o.y + c.r);
            else ylo = std::min(ylo, o.y - c.r);
        }
    } while (++h != first);
    return twice / 2;
}

/// Where the halfedges of a cycle cross the line y = yc (appended to xs).
template <class Circulator>
void cycle_crossings(Circulator first, double yc, std::vector<double>& xs) {
    auto h = first;
    do {
        const point a = approx(h->source()->point()), b = approx(h->target()->point());
        const auto& cv = h->curve();
        if (cv.is_linear()) {
            if ((a.y <= yc) != (b.y <= yc)) xs.push_back(a.x + (yc - a.y) * (b.x - a.x) / (b.y - a.y));
        } else {
            const approx_circle c = circle_of(cv);
            const double dy = yc - c.centre.y;
            if (dy * dy >= c.r2 || (dy > 0) != is_upper(cv)) continue;
            const double hw = std::sqrt(c.r2 - dy * dy), lo = std::min(a.x, b.x), hi = std::max(a.x, b.x);
            for (double x : {c.centre.x - hw, c.centre.x + hw})
                if (x > lo && x < hi) xs.push_back(x);
        }
    } while (++h != first);
}

/// One face of the arrangement of the regions: the owners that see all of
/// it, its area, and a point inside it.
struct face {
    bitset seen;
    double area = 0;
    point inside;
};

/// The y of every vertex of a cycle and of its circles' tops and bottoms.
template <class Circulator>
void cycle_critical_y(Circulator first, std::vector<double>& ys) {
    auto h = first;
    do {
        ys.push_back(CGAL::to_double(h->source()->point().y()));
        if (h->curve().is_circular()) {
            const approx_circle c = circle_of(h->curve());
            ys.push_back(c.centre.y - c.r), ys.push_back(c.centre.y + c.r);
        }
    } while (++h != first);
}

/// A point inside face f: the middle of the widest chord on the horizontal
/// lines half-way between consecutive critical heights (no vertex and no
/// circle's top on them). In doubles: off for faces thinner than rounding.
inline point interior_point(arrangement::Face_const_handle f, double ylo, double yhi) {
    std::vector<double> ys, xs;
    for_each_cycle(f, [&](auto cycle) { cycle_critical_y(cycle, ys); });
    ys.push_back(ylo), ys.push_back(yhi);
    std::sort(ys.begin(), ys.end());
    ys.erase(std::remove_if(ys.begin(), ys.end(), [&](double y) { return y < ylo || y > yhi; }), ys.end());
    ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
    // The widest gaps first: at most 8 lines.
    std::vector<std::pair<double, double>> gaps;
    for (std::size_t k = 0; k + 1 < ys.size(); ++k) gaps.emplace_back(ys[k + 1] - ys[k], 0.5 * (ys[k] + ys[k + 1]));
    std::sort(gaps.begin(), gaps.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    if (gaps.size() > 8) gaps.resize(8);
    point best{0.5 * (ylo + yhi), 0.5 * (ylo + yhi)};
    double width = -1;
    for (const auto& [gap, yc] : gaps) {
        xs.clear();
        for_each_cycle(f, [&](auto cycle) { cycle_crossings(cycle, yc, xs); });
        std::sort(xs.begin(), xs.end());
        for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
            // Score by the smaller of chord width and gap height: a point far from every boundary.
            const double score = std::min(xs[k + 1] - xs[k], gap);
            if (score > width) width = score, best = {(xs[k] + xs[k + 1]) / 2, yc};
        }
    }
    return best;
}

/// Every bounded face of the arrangement of the region boundaries `curves`
/// (owners 0 .. owner_count-1) that at least one owner sees and whose
/// observer set is not a strict superset of a neighbouring face's (covering
/// the neighbour covers it; a chain of such steps ends at a kept face).
/// Crossing a halfedge toggles its owners, so a neighbour's set is a strict
/// subset exactly when the halfedge's odd owners are all seen and fewer than
/// all. `face_count` is the number of faces seen by some owner.
inline std::vector<face> needed_faces(std::vector<x_curve>& curves, std::size_t owner_count, std::size_t& face_count,
                                      const std::atomic<bool>* stop = nullptr) {
    arrangement arr;
    CGAL::insert(arr, curves.begin(), curves.end());
    curves.clear();
    curves.shrink_to_fit();
    std::vector<face> out;
    face_count = 0;
    if (stop && stop->load(std::memory_order_relaxed)) return out;
    std::vector<int> odd;
    auto implied_by = [&](arrangement::Halfedge_const_handle h, const bitset& seen, std::size_t count) {
        odd = h->curve().data();
        std::sort(odd.begin(), odd.end());
        std::size_t n = 0; // owners met an odd number of times
        for (std::size_t k = 0; k < odd.size();) {
            std::size_t j = k;
            while (j < odd.size() && odd[j] == odd[k]) ++j;
            if ((j - k) % 2 == 1) {
                if (!seen.test(odd[k])) return false;
                ++n;
            }
            k = j;
        }
        return n > 0 && n < count;
    };
    walk_faces(arr, owner_count, [&](arrangement::Face_handle f, const bitset& seen, std::size_t count) {
        if (f->is_unbounded() || count == 0) return;
        ++face_count;
        bool implied = false;
        for_each_cycle(f, [&](auto cycle) {
            auto h = cycle;
            do implied = implied || implied_by(h, seen, count);
            while (!implied && ++h != cycle);
        });
        if (implied) return;
        double ylo = std::numeric_limits<double>::infinity(), yhi = -ylo;
        double area = cycle_area(f->outer_ccb(), ylo, yhi); // its y-range is the face's (holes lie inside)
        for (auto hole = f->inner_ccbs_begin(); hole != f->inner_ccbs_end(); ++hole) {
            double lo = ylo, hi = yhi;
            area += cycle_area(*hole, lo, hi);
        }
        out.push_back({seen, area, interior_point(f, ylo, yhi)});
    });
    return out;
}

} // namespace scanplan::geometry::detail::floor_arrangement
