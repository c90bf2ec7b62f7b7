// Visibility of each candidate inside P (CGAL triangular expansion, exact) and
// the wall parts it observes under range, incidence and facing side.
#pragma once

#include "detail/progress.hpp"
#include "detail/run_on_threads.hpp"

#include <atomic>
#include "detail/segment_index.hpp"
#include "geometry_tolerances.hpp"
#include "kernel.hpp"
#include "scene_geometry.hpp"

#include <scanplan/core/error.hpp>

#include <CGAL/Arr_landmarks_point_location.h>
#include <CGAL/Triangular_expansion_visibility_2.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>
#include <thread>
#include <vector>

namespace scanplan::geometry {

/// The part of wall w (parameters [ta, tb] in metres, already unoccluded)
/// that q observes under the range annulus and the incidence limit; appends
/// up to two parts. `d` is q's distance from the wall's line, > 0 on P's side.
inline void clip_to_scanner(const wall& w, int wall_id, point q, double ta, double tb, const scene_parameters& par,
                            std::vector<wall_part>& out) {
    const point u = (1.0 / w.length) * (w.b - w.a);
    const double t0 = dot(q - w.a, u);
    const double d = cross(u, q - w.a);
    if (!(d > 0) || d > par.max_range) return;
    const double tan_a = std::tan(par.max_incidence_deg * std::numbers::pi / 180);
    const double half = std::min(d * tan_a, std::sqrt(par.max_range * par.max_range - d * d));
    double lo = std::max(ta, t0 - half), hi = std::min(tb, t0 + half);
    if (!(lo < hi)) return;
    if (d < par.min_range) {
        const double hole = std::sqrt(par.min_range * par.min_range - d * d);
        const double h0 = t0 - hole, h1 = t0 + hole; // the open part nearer than d_min
        if (lo < h0) out.push_back({wall_id, lo, std::min(hi, h0)});
        if (hi > h1) out.push_back({wall_id, std::max(lo, h1), hi});
        return;
    }
    out.push_back({wall_id, lo, hi});
}

/// Visibility queries in one P; not thread-safe (use one engine per thread).
class visibility_engine {
public:
    using tev = CGAL::Triangular_expansion_visibility_2<segment_arrangement, CGAL::Tag_true>;
    using locator = CGAL::Arr_landmarks_point_location<segment_arrangement>;

    visibility_engine(const std::vector<wall>& walls, double cell, const geometry_tolerances& tol = {}) : walls_(walls) {
        std::vector<exact_segment> segs;
        std::vector<std::pair<point, point>> plain;
        for (const wall& w : walls) {
            segs.emplace_back(to_exact(w.a), to_exact(w.b));
            plain.emplace_back(w.a, w.b);
            directed_[{{w.a.x, w.a.y}, {w.b.x, w.b.y}}] = static_cast<int>(plain.size()) - 1;
        }
        exact_.assign(segs.begin(), segs.end());
        CGAL::insert(arr_, segs.begin(), segs.end());
        index_ = detail::segment_index(plain, cell, tol.length);
        loc_ = std::make_unique<locator>(arr_);
        tev_ = std::make_unique<tev>(arr_);
    }

    /// Computes V(q) (unlimited range) and the wall parts q observes.
    void compute(point q, const scene_parameters& par, ring& poly, std::vector<wall_part>& parts) const {
        poly.clear();
        parts.clear();
        const exact_point eq = to_exact(q);
        segment_arrangement out;
        const segment_arrangement::Face_handle f = visibility_face(eq, out);
        if (f == segment_arrangement::Face_handle()) return;
        auto first = f->outer_ccb(), c = first;
        do {
            const exact_point& a = c->source()->point();
            const exact_point& b = c->target()->point();
            poly.push_back(to_point(a));
            if (CGAL::orientation(eq, a, b) == CGAL::COLLINEAR) continue; // a window, or a wall seen edge-on
            const exact_point m = CGAL::midpoint(a, b);
            for (int k : index_.near(to_point(m))) {
                if (!exact_[k].has_on(m)) continue;
                if (!walls_[k].observe) break;
                if (CGAL::orientation(exact_[k].source(), exact_[k].target(), eq) != CGAL::LEFT_TURN) break;
                const wall& w = walls_[k];
                const point u = (1.0 / w.length) * (w.b - w.a);
                double ta = dot(to_point(a) - w.a, u), tb = dot(to_point(b) - w.a, u);
                if (ta > tb) std::swap(ta, tb);
                ta = std::max(ta, 0.0), tb = std::min(tb, w.length);
                clip_to_scanner(w, k, q, ta, tb, par, parts);
                break;
            }
        } while (++c != first);
        // Merge touching parts of the same wall.
        std::sort(parts.begin(), parts.end(), [](const wall_part& x, const wall_part& y) {
            return x.wall != y.wall ? x.wall < y.wall : x.t0 < y.t0;
        });
        std::size_t n = 0;
        for (std::size_t k = 0; k < parts.size(); ++k) {
            if (n > 0 && parts[n - 1].wall == parts[k].wall && parts[k].t0 <= parts[n - 1].t1)
                parts[n - 1].t1 = std::max(parts[n - 1].t1, parts[k].t1);
            else
                parts[n++] = parts[k];
        }
        parts.resize(n);
    }

    /// V(q) with its exact vertices (CGAL's regularised triangular expansion,
    /// no range limit); empty when q is outside P.
    exact_polygon compute_exact(const exact_point& q) const {
        exact_polygon poly;
        segment_arrangement out;
        const segment_arrangement::Face_handle f = visibility_face(q, out);
        if (f == segment_arrangement::Face_handle()) return poly;
        auto first = f->outer_ccb(), c = first;
        do poly.push_back(c->source()->point());
        while (++c != first);
        return poly;
    }

private:
    /// The face of `out` that is V(eq); a default handle when eq is outside P.
    segment_arrangement::Face_handle visibility_face(const exact_point& eq, segment_arrangement& out) const {
        segment_arrangement::Face_handle f;
        const auto located = loc_->locate(eq);
        if (auto face = boost::get<segment_arrangement::Face_const_handle>(&located)) {
            if ((*face)->is_unbounded()) return {};
            f = tev_->compute_visibility(eq, *face, out);
        } else if (auto he = boost::get<segment_arrangement::Halfedge_const_handle>(&located)) {
            auto h = *he;
            if (!is_wall_direction(h)) h = h->twin();
            if (!is_wall_direction(h)) return {};
            f = tev_->compute_visibility(eq, h, out);
        } else if (auto v = boost::get<segment_arrangement::Vertex_const_handle>(&located)) {
            auto first = (*v)->incident_halfedges(), c = first;
            segment_arrangement::Halfedge_const_handle pick;
            bool found = false;
            do {
                if (is_wall_direction(c)) pick = c, found = true;
            } while (!found && ++c != first);
            if (!found) return {};
            f = tev_->compute_visibility(eq, pick, out);
        } else {
            return {};
        }
        if (!f->has_outer_ccb()) return {};
        return f;
    }

    bool is_wall_direction(segment_arrangement::Halfedge_const_handle h) const {
        const point a = to_point(h->source()->point()), b = to_point(h->target()->point());
        return directed_.count({{a.x, a.y}, {b.x, b.y}}) > 0 && !h->face()->is_unbounded();
    }

    const std::vector<wall>& walls_;
    std::vector<exact_segment> exact_;
    std::map<std::pair<std::pair<double, double>, std::pair<double, double>>, int> directed_;
    segment_arrangement arr_;
    detail::segment_index index_;
    std::unique_ptr<locator> loc_;
    std::unique_ptr<tev> tev_;
};

/// The cell size of a visibility_engine's wall index: the mean wall length,
/// at least 1/512 of the walls' extent.
inline double visibility_cell(const std::vector<wall>& walls, const geometry_tolerances& tol = {}) {
    if (walls.empty()) return 1.0;
    double minx = walls[0].a.x, maxx = minx, miny = walls[0].a.y, maxy = miny, total = 0;
    for (const wall& w : walls) {
        minx = std::min(minx, w.a.x), maxx = std::max(maxx, w.a.x);
        miny = std::min(miny, w.a.y), maxy = std::max(maxy, w.a.y);
        total += w.length;
    }
    return std::max({total / static_cast<double>(walls.size()), (maxx - minx + maxy - miny) / 512, tol.length});
}

/// Visibility polygons and observed wall parts of every candidate, on up to
/// `threads` threads (0: all hardware threads). A raised `stop` ends the work
/// after each thread's current candidate (the results are then partial).
inline void compute_visibility(const std::vector<wall>& walls, const std::vector<point>& candidates,
                               const scene_parameters& par, std::vector<ring>& polys,
                               std::vector<std::vector<wall_part>>& observed, unsigned threads = 0,
                               const geometry_tolerances& tol = {}, const std::atomic<bool>* stop = nullptr,
                               detail::progress_meter* progress = nullptr) {
    polys.assign(candidates.size(), {});
    observed.assign(candidates.size(), {});
    if (candidates.empty() || walls.empty()) return;
    const double cell = visibility_cell(walls, tol);
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    threads = std::min<unsigned>(threads, static_cast<unsigned>(candidates.size()));
    auto work = [&](unsigned t) {
        visibility_engine engine(walls, cell, tol);
        for (std::size_t k = t; k < candidates.size() && !(stop && stop->load(std::memory_order_relaxed)); k += threads)
        {
            engine.compute(candidates[k], par, polys[k], observed[k]);
            if (progress) progress->tick();
        }
    };
    detail::run_on_threads(threads, work);
}

} // namespace scanplan::geometry
