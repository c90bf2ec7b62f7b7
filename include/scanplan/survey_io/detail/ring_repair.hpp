// Ring validation and unambiguous repair for the scene reader (duplicates,
// spikes, self-touching rings split); rings whose edges cross are rejected.
#pragma once

#include <scanplan/geometry/kernel.hpp>

#include <CGAL/intersections.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace scanplan::io::detail {

using geometry::exact_point;
using geometry::point;
using geometry::ring;

struct ring_repair {
    std::vector<ring> loops;         ///< simple rings (the repaired ring may fall into several)
    std::vector<std::string> notes;  ///< what was repaired (for warnings)
    std::string error;               ///< non-empty: no unambiguous repair
};

inline ring drop_duplicates(const ring& in) {
    ring r;
    for (const point& p : in)
        if (r.empty() || !(r.back() == p)) r.push_back(p);
    while (r.size() > 1 && r.front() == r.back()) r.pop_back();
    return r;
}

/// Removes vertices where the ring turns back on itself (zero-width spikes).
inline bool remove_spikes(ring& r) {
    bool changed = false, again = true;
    while (again && r.size() >= 3) {
        again = false;
        for (std::size_t i = 0; i < r.size() && r.size() >= 3; ++i) {
            const std::size_t n = r.size();
            const point u = r[(i + n - 1) % n], v = r[i], w = r[(i + 1) % n];
            const exact_point eu = geometry::to_exact(u), ev = geometry::to_exact(v), ew = geometry::to_exact(w);
            if (u == w || (CGAL::collinear(eu, ev, ew) && !CGAL::collinear_are_ordered_along_line(eu, ev, ew))) {
                r.erase(r.begin() + static_cast<long>(i));
                r = drop_duplicates(r);
                changed = again = true;
                break;
            }
        }
    }
    return changed;
}

inline bool is_simple(const ring& r) {
    if (r.size() < 3) return false;
    return geometry::to_exact(r).is_simple();
}

/// Splits r at a repeated vertex; false when no vertex repeats.
inline bool split_once(const ring& r, ring& a, ring& b) {
    for (std::size_t i = 0; i < r.size(); ++i)
        for (std::size_t j = i + 1; j < r.size(); ++j)
            if (r[i] == r[j]) {
                a.assign(r.begin() + static_cast<long>(i), r.begin() + static_cast<long>(j));
                b.assign(r.begin(), r.begin() + static_cast<long>(i));
                b.insert(b.end(), r.begin() + static_cast<long>(j), r.end());
                return true;
            }
    return false;
}

/// Inserts every vertex that lies in the interior of a non-incident edge
/// into that edge (turning a T-touch into a repeated vertex).
inline bool insert_touching_vertices(ring& r) {
    bool changed = false;
    for (bool again = true; again;) {
        again = false;
        const std::size_t n = r.size();
        for (std::size_t e = 0; e < n && !again; ++e) {
            const geometry::exact_segment s(geometry::to_exact(r[e]), geometry::to_exact(r[(e + 1) % n]));
            for (std::size_t v = 0; v < n; ++v) {
                if (v == e || v == (e + 1) % n || r[v] == r[e] || r[v] == r[(e + 1) % n]) continue;
                if (s.has_on(geometry::to_exact(r[v]))) {
                    r.insert(r.begin() + static_cast<long>(e + 1), r[v]);
                    changed = again = true;
                    break;
                }
            }
        }
    }
    return changed;
}

/// Where two edges of r cross (for the error message), if they do.
inline std::optional<point> crossing(const ring& r, std::size_t& ei, std::size_t& ej) {
    const std::size_t n = r.size();
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j) {
            if (j == i + 1 || (i == 0 && j == n - 1)) continue;
            const geometry::exact_segment a(geometry::to_exact(r[i]), geometry::to_exact(r[(i + 1) % n]));
            const geometry::exact_segment b(geometry::to_exact(r[j]), geometry::to_exact(r[(j + 1) % n]));
            if (!CGAL::do_intersect(a, b)) continue;
            ei = i, ej = j;
            const auto x = CGAL::intersection(a, b);
            if (const exact_point* p = boost::get<exact_point>(&*x)) return geometry::to_point(*p);
            return r[i];
        }
    return std::nullopt;
}

inline ring_repair repair(const ring& input) {
    ring_repair out;
    ring r = drop_duplicates(input);
    if (r.size() + 1 < input.size()) out.notes.push_back("repeated points removed");
    const std::size_t distinct = r.size();
    if (remove_spikes(r)) out.notes.push_back("zero-width spikes removed");
    if (r.size() < 3) {
        // Three or more distinct vertices that collapse to a line are a zero-area ring.
        out.error = distinct >= 3 ? "zero area (the vertices lie on one line)" : "fewer than 3 distinct vertices";
        return out;
    }
    if (is_simple(r)) {
        if (geometry::signed_area(r) == 0) out.error = "zero area";
        else out.loops.push_back(r);
        return out;
    }
    insert_touching_vertices(r);
    std::vector<ring> todo{r};
    bool split = false;
    while (!todo.empty()) {
        ring cur = drop_duplicates(todo.back());
        todo.pop_back();
        remove_spikes(cur);
        if (cur.size() < 3) continue;
        ring a, b;
        if (split_once(cur, a, b)) {
            split = true;
            todo.push_back(a), todo.push_back(b);
            continue;
        }
        if (!is_simple(cur)) {
            std::size_t i = 0, j = 0;
            const auto x = crossing(cur, i, j);
            out.error = "self-intersecting ring (edges cross";
            if (x) out.error += " near (" + std::to_string(x->x) + ", " + std::to_string(x->y) + ")";
            out.error += "); no unambiguous repair";
            out.loops.clear();
            return out;
        }
        if (geometry::signed_area(cur) != 0) out.loops.push_back(cur);
    }
    if (split) out.notes.push_back("self-touching ring split into " + std::to_string(out.loops.size()) + " simple rings");
    if (out.loops.empty()) out.error = "zero area";
    return out;
}

} // namespace scanplan::io::detail
