// solve_art_gallery: the fewest guards from a candidate set that together see a
// polygon with holes, exactly (CGAL visibility, lazy witnesses, mip::branch_and_cut).
#pragma once

#include "../core/error.hpp"
#include "../core/limits.hpp"
#include "../core/status.hpp"
#include "../geometry/candidate_grid.hpp"
#include "../geometry/kernel.hpp"
#include "../geometry/point.hpp"
#include "../geometry/scene_geometry.hpp"
#include "../geometry/visibility.hpp"
#include "../mip/separator.hpp"
#include "../model/cuts.hpp"
#include "../model/model.hpp"
#include "../model/solve.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <numbers>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::gallery {

struct art_gallery_options {
    bool vertex_candidates = true;        ///< every vertex of P (outer ring, then holes) is a candidate
    double grid_spacing = 0;              ///< > 0: also the grid (minx + i g, miny + j g) strictly inside P
    std::vector<geometry::point> extra_candidates{}; ///< more candidates (in P or on its boundary)
    /// Scanner range: a guard sees V(g) intersected with the regular
    /// `range_polygon_sides`-gon inscribed in the circle of this radius
    /// (conservative: whatever is reported seen is within range). inf: unlimited.
    double max_range = std::numeric_limits<double>::infinity();
    int range_polygon_sides = 64;
    bool greedy_start = true;             ///< greedy cover as first incumbent (its witnesses seed the model)
    limits lim{};                         ///< the whole solve's limits (time budget, nodes, gaps)
    mip::mip_options mip{};               ///< branch-and-cut settings (its limits are taken from lim)
};

struct art_gallery_result {
    /// optimal: `guards` is a minimum set over the candidates and is verified
    /// exactly to see all of P. infeasible: the candidates together do not see
    /// P (`uncovered_area` > 0). A limit: `guards` (if any) is verified, not
    /// proven minimum; `bound` is the proven lower bound.
    termination status = termination::not_solved;
    std::vector<geometry::point> candidates;
    std::vector<int> guards;              ///< indices into candidates, increasing
    std::vector<geometry::point> witnesses; ///< the witness points of the final model (rounded to doubles)
    double bound = 0;
    int iterations = 0;                   ///< exact checks that found P not covered and added witnesses
    int checks = 0;                       ///< exact coverage checks (Boolean union against P)
    int greedy_guards = 0;                ///< size of the greedy start (0: none)
    double uncovered_area = 0;            ///< area of P that no candidate sees (infeasible case)
    std::int64_t nodes = 0;
    double visibility_seconds = 0, seconds = 0;
};

namespace detail {

using geometry::exact_point;
using geometry::exact_polygon;
using geometry::exact_polygon_set;
using geometry::exact_polygon_with_holes;

/// Walls of P (P to their left): outer ring counter-clockwise, holes clockwise.
inline std::vector<geometry::wall> polygon_walls(const geometry::polygon& p) {
    std::vector<geometry::wall> walls;
    auto add = [&](geometry::ring r, bool hole, int ring_id) {
        const double a = geometry::signed_area(r);
        if ((a < 0) != hole) std::reverse(r.begin(), r.end());
        for (std::size_t k = 0; k < r.size(); ++k) {
            geometry::wall w;
            w.a = r[k], w.b = r[(k + 1) % r.size()];
            w.length = geometry::distance(w.a, w.b);
            w.ring = ring_id;
            w.observe = true;
            walls.push_back(w);
        }
    };
    add(p.outer, false, 0);
    for (std::size_t h = 0; h < p.holes.size(); ++h) add(p.holes[h], true, static_cast<int>(h) + 1);
    return walls;
}

/// Closed containment of q in a polygon with holes.
inline bool contains_closed(const exact_polygon_with_holes& p, const exact_point& q) {
    if (p.outer_boundary().bounded_side(q) == CGAL::ON_UNBOUNDED_SIDE) return false;
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h)
        if (h->bounded_side(q) == CGAL::ON_BOUNDED_SIDE) return false;
    return true;
}

/// A point strictly inside a polygon with holes: on the vertical line midway
/// between the two smallest distinct vertex x, midway between its lowest two
/// boundary crossings (exact).
inline exact_point interior_point(const exact_polygon_with_holes& p) {
    std::vector<geometry::exact_number> xs;
    std::vector<std::pair<exact_point, exact_point>> edges;
    auto collect = [&](const exact_polygon& r) {
        for (auto e = r.edges_begin(); e != r.edges_end(); ++e) {
            xs.push_back(e->source().x());
            edges.emplace_back(e->source(), e->target());
        }
    };
    collect(p.outer_boundary());
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) collect(*h);
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
    if (xs.size() < 2) throw invalid_argument("gallery.degenerate_region", "interior_point: region has no area");
    const geometry::exact_number x = (xs[0] + xs[1]) / 2;
    std::vector<geometry::exact_number> ys;
    for (const auto& [a, b] : edges) {
        if ((a.x() < x) == (b.x() < x)) continue; // no vertex has this x: crossings are proper
        ys.push_back(a.y() + (b.y() - a.y()) * (x - a.x()) / (b.x() - a.x()));
    }
    std::sort(ys.begin(), ys.end());
    if (ys.size() < 2) throw invalid_argument("gallery.degenerate_region", "interior_point: no crossing pair");
    return exact_point(x, (ys[0] + ys[1]) / 2);
}

inline double exact_area(const exact_polygon_with_holes& p) {
    geometry::exact_number a = p.outer_boundary().area();
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) a += h->area(); // holes are clockwise: negative
    return CGAL::to_double(a);
}

/// The visibility regions of the candidates and the exact coverage test.
class coverage {
public:
    coverage(const exact_polygon_with_holes& P, std::vector<std::vector<exact_polygon_with_holes>> regions)
        : P_(P), regions_(std::move(regions)) {
        for (const auto& rs : regions_) {
            CGAL::Bbox_2 box;
            for (const auto& r : rs) box += r.outer_boundary().bbox();
            boxes_.push_back(box);
        }
    }

    int size() const { return static_cast<int>(regions_.size()); }

    /// The candidates whose closed visibility region contains q.
    std::vector<int> seers(const exact_point& q) const {
        std::vector<int> out;
        const CGAL::Bbox_2 qb = q.bbox();
        for (int g = 0; g < size(); ++g) {
            if (!CGAL::do_overlap(boxes_[g], qb)) continue;
            for (const auto& r : regions_[g])
                if (contains_closed(r, q)) {
                    out.push_back(g);
                    break;
                }
        }
        return out;
    }

    /// The components of P minus the union of the chosen regions (exact,
    /// regularised Boolean operations); empty when they see all of P.
    std::vector<exact_polygon_with_holes> uncovered(std::span<const int> chosen) {
        ++checks;
        exact_polygon_set rest(P_);
        if (!chosen.empty()) {
            std::vector<exact_polygon_with_holes> all;
            for (int g : chosen) all.insert(all.end(), regions_[g].begin(), regions_[g].end());
            exact_polygon_set seen;
            seen.join(all.begin(), all.end());
            rest.difference(seen);
        }
        std::vector<exact_polygon_with_holes> out;
        rest.polygons_with_holes(std::back_inserter(out));
        return out;
    }

    int checks = 0;

private:
    exact_polygon_with_holes P_;
    std::vector<std::vector<exact_polygon_with_holes>> regions_;
    std::vector<CGAL::Bbox_2> boxes_;
};

/// The covering rows sum_{g sees w} x_g >= 1 of all witnesses w, held lazily
/// over the model's guard variables x: check() is the exact coverage test;
/// enforce() adds one witness per uncovered component.
class witness_separator {
public:
    witness_separator(coverage& cov, std::vector<var> x) : cov_(cov), x_(std::move(x)) {}

    std::string name() const { return "witnesses"; }

    bool check(std::span<const double> x) { return components(x).empty(); }

    void enforce(const mip::separation_point& p, mip::cut_sink& sink) {
        const auto& comps = components(p.x);
        if (comps.empty()) return;
        ++iterations;
        for (const auto& c : comps) add_cut(sink, witness_row(add_witness(interior_point(c))));
    }

    /// Records w and returns its row (the candidates that see it).
    std::vector<int> add_witness(const exact_point& w) {
        witnesses.push_back(w);
        return cov_.seers(w);
    }
    /// sum of x_g over the guards g that see a witness >= 1.
    bounded_expr witness_row(const std::vector<int>& seers) const {
        return sum(seers, [&](int g) { return x_[static_cast<std::size_t>(g)]; }) >= 1.0;
    }

    std::vector<exact_point> witnesses;
    int iterations = 0;

private:
    const std::vector<exact_polygon_with_holes>& components(std::span<const double> x) {
        std::vector<int> chosen;
        for (std::size_t g = 0; g < x_.size(); ++g)
            if (value_at(x, x_[g]) > 0.5) chosen.push_back(static_cast<int>(g));
        auto it = cache_.find(chosen);
        if (it == cache_.end()) it = cache_.emplace(chosen, cov_.uncovered(chosen)).first;
        return it->second;
    }

    coverage& cov_;
    std::vector<var> x_;
    std::map<std::vector<int>, std::vector<exact_polygon_with_holes>> cache_;
};
static_assert(mip::constraint_family<witness_separator> && !mip::cut_separator<witness_separator>);

/// The regular n-gon inscribed (with a relative margin for the rounding of
/// its double vertices) in the circle of radius r about c, counter-clockwise.
inline exact_polygon range_polygon(geometry::point c, double r, int n) {
    exact_polygon out;
    const double rr = r * (1 - 1e-12);
    for (int k = 0; k < n; ++k) {
        const double t = 2 * std::numbers::pi * k / n;
        out.push_back(exact_point(c.x + rr * std::cos(t), c.y + rr * std::sin(t)));
    }
    return out;
}

} // namespace detail

/// Candidate guards for P under `opt`: vertices (outer ring, then holes, in
/// file order), grid points strictly inside P, then opt.extra_candidates.
inline std::vector<geometry::point> art_gallery_candidates(const geometry::polygon& P, const art_gallery_options& opt = {}) {
    std::vector<geometry::point> c;
    if (opt.vertex_candidates) {
        c.insert(c.end(), P.outer.begin(), P.outer.end());
        for (const auto& h : P.holes) c.insert(c.end(), h.begin(), h.end());
    }
    if (opt.grid_spacing > 0) {
        const geometry::exact_polygon_with_holes ep = geometry::to_exact(P);
        double minx = P.outer[0].x, maxx = minx, miny = P.outer[0].y, maxy = miny;
        for (const auto& q : P.outer) {
            minx = std::min(minx, q.x), maxx = std::max(maxx, q.x);
            miny = std::min(miny, q.y), maxy = std::max(maxy, q.y);
        }
        const auto nx = static_cast<long long>(std::floor((maxx - minx) / opt.grid_spacing));
        const auto ny = static_cast<long long>(std::floor((maxy - miny) / opt.grid_spacing));
        if ((nx + 1) * (ny + 1) > 10'000'000)
            throw invalid_argument("gallery.grid_too_fine", "art_gallery_candidates: grid spacing " +
                                                                std::to_string(opt.grid_spacing) + " gives over 1e7 points");
        for (long long j = 0; j <= ny; ++j)
            for (long long i = 0; i <= nx; ++i) {
                const geometry::point q{minx + static_cast<double>(i) * opt.grid_spacing,
                                        miny + static_cast<double>(j) * opt.grid_spacing};
                if (geometry::detail::locate(q, ep) == CGAL::ON_BOUNDED_SIDE) c.push_back(q);
            }
    }
    c.insert(c.end(), opt.extra_candidates.begin(), opt.extra_candidates.end());
    return c;
}

/// The exact visibility region of every candidate in P (with the range
/// polygon of opt.max_range when finite); a candidate outside P sees nothing.
inline std::vector<std::vector<geometry::exact_polygon_with_holes>>
art_gallery_visibility(const geometry::polygon& P, const std::vector<geometry::point>& candidates,
                       const art_gallery_options& opt = {}) {
    const std::vector<geometry::wall> walls = detail::polygon_walls(P);
    double total = 0;
    for (const auto& w : walls) total += w.length;
    geometry::visibility_engine engine(walls, total / static_cast<double>(walls.size()));
    std::vector<std::vector<geometry::exact_polygon_with_holes>> regions(candidates.size());
    for (std::size_t g = 0; g < candidates.size(); ++g) {
        const geometry::exact_polygon v = engine.compute_exact(geometry::to_exact(candidates[g]));
        if (v.size() < 3) continue;
        if (std::isfinite(opt.max_range)) {
            geometry::exact_polygon_set s(v);
            s.intersection(detail::range_polygon(candidates[g], opt.max_range, opt.range_polygon_sides));
            s.polygons_with_holes(std::back_inserter(regions[g]));
        } else {
            regions[g].emplace_back(v);
        }
    }
    return regions;
}

/// The fewest candidates that together see all of P (outer ring
/// counter-clockwise or not, holes; P must be a valid polygon with holes).
/// Set cover over witness points, a model/ instantiation (one binary x_g per
/// candidate, min sum x_g) solved with the witnesses as lazy constraints: whenever an integral solution is a
/// candidate incumbent, the union of its guards' exact visibility regions is
/// compared with P (CGAL Boolean operations); every uncovered component gives
/// a witness point strictly inside it and a row sum_{g sees w} x_g >= 1. The
/// final guards therefore see P exactly, and the optimum is over the
/// candidate set (vertex guards by default).
inline art_gallery_result solve_art_gallery(const geometry::polygon& P, const art_gallery_options& opt = {}) {
    const stopwatch clock;
    art_gallery_result res;
    if (P.outer.size() < 3) throw invalid_argument("gallery.bad_polygon", "solve_art_gallery: outer ring has < 3 vertices");
    if (!(opt.max_range > 0)) throw invalid_argument("gallery.bad_range", "solve_art_gallery: max_range must be > 0");
    if (opt.range_polygon_sides < 3)
        throw invalid_argument("gallery.bad_range", "solve_art_gallery: range_polygon_sides must be >= 3");
    const geometry::exact_polygon_with_holes EP = geometry::to_exact(P);
    if (!EP.outer_boundary().is_simple())
        throw invalid_argument("gallery.bad_polygon", "solve_art_gallery: the outer ring is not simple");
    for (auto h = EP.holes_begin(); h != EP.holes_end(); ++h)
        if (!h->is_simple()) throw invalid_argument("gallery.bad_polygon", "solve_art_gallery: a hole is not simple");

    res.candidates = art_gallery_candidates(P, opt);
    const int n = static_cast<int>(res.candidates.size());
    detail::coverage cov(EP, art_gallery_visibility(P, res.candidates, opt));
    res.visibility_seconds = clock.elapsed_s();

    // Can the candidates see P at all?
    std::vector<int> everyone(static_cast<std::size_t>(n));
    for (int g = 0; g < n; ++g) everyone[g] = g;
    const auto blind = cov.uncovered(everyone);
    if (!blind.empty()) {
        for (const auto& c : blind) res.uncovered_area += detail::exact_area(c);
        res.status = termination::infeasible;
        res.checks = cov.checks;
        res.seconds = clock.elapsed_s();
        return res;
    }

    model m("art_gallery");
    const std::vector<var> x = m.add_vars(static_cast<std::size_t>(n), 0.0, 1.0, var_type::binary, "x");
    m.set_objective(sum(x), objective_sense::minimize);
    detail::witness_separator sep(cov, x);
    std::vector<std::vector<int>> rows;
    auto add_row = [&](const geometry::exact_point& w) { rows.push_back(sep.add_witness(w)); };

    // Greedy cover: add the guard seeing the most uncovered witnesses until
    // P is covered (stopped early by the limits: then no start is offered).
    std::vector<int> chosen;
    bool greedy_done = false;
    for (;;) {
        const auto comps = cov.uncovered(chosen);
        if (comps.empty()) {
            greedy_done = true;
            break;
        }
        std::vector<int> fresh;
        for (const auto& c : comps) {
            fresh.push_back(static_cast<int>(rows.size()));
            add_row(detail::interior_point(c));
        }
        if (!opt.greedy_start || opt.lim.time.exhausted()) break;
        std::vector<int> score(static_cast<std::size_t>(n), 0);
        for (int r : fresh)
            for (int g : rows[r]) ++score[g];
        const int best = static_cast<int>(std::max_element(score.begin(), score.end()) - score.begin());
        if (score[best] == 0) break; // cannot happen: every witness is seen by somebody
        chosen.push_back(best);
    }
    if (opt.greedy_start && greedy_done) {
        for (int g : chosen) m.set_start(x[static_cast<std::size_t>(g)], 1.0); // the others start at 0
        res.greedy_guards = static_cast<int>(chosen.size());
    }
    for (const auto& r : rows) m.add_constraint(sep.witness_row(r));

    mip::mip_options mo = opt.mip;
    mo.lim = opt.lim;
    const solution s = solve(m, mo, sep);
    res.status = s.status();
    res.bound = s.bound();
    res.nodes = s.nodes();
    if (s.has_values())
        for (int g = 0; g < n; ++g)
            if (s.value(x[static_cast<std::size_t>(g)]) > 0.5) res.guards.push_back(g);
    if (res.status == termination::optimal || s.has_values()) {
        // Final exact verification of the returned guards.
        if (!cov.uncovered(res.guards).empty()) res.status = termination::numerical_error;
    }
    for (const auto& w : sep.witnesses) res.witnesses.push_back(geometry::to_point(w));
    res.iterations = sep.iterations;
    res.checks = cov.checks;
    res.seconds = clock.elapsed_s();
    return res;
}

} // namespace scanplan::gallery
