// Off-grid refinement (NLopt): moves each standpoint of a plan within a radius
// of its candidate to shorten the tour, keeping coverage and registrability exact.
#pragma once

#include "detail/nlopt_minimize.hpp"
#include "detail/observations.hpp"

#include <scanplan/geometry/candidate_grid.hpp>
#include <scanplan/geometry/registrability.hpp>
#include <scanplan/geometry/routing.hpp>
#include <scanplan/geometry/visibility.hpp>
#include <scanplan/core/budget.hpp>
#include <scanplan/scan/plan.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <cmath>
#include <limits>
#include <map>
#include <utility>
#include <vector>

namespace scanplan::refine {

struct refine_options {
    double radius = 0;         ///< [m] how far a standpoint may move from its candidate (0: one grid step)
    int passes = 2;            ///< sweeps along the route
    int evaluations = 40;      ///< objective evaluations per standpoint and sweep
    double min_gain = 1e-6;    ///< [m] a move must shorten the tour by more than this
    budget time{};             ///< deadline and stop flag (core/budget.hpp), checked before each standpoint's move
};

struct refine_report {
    double tour_before = 0;    ///< the grid plan's tour [m]
    double tour_after = 0;     ///< the refined tour [m] (never longer)
    int moved = 0;             ///< standpoints that left their candidate
    int evaluations = 0;       ///< objective evaluations (each an exact visibility and check)
    double seconds = 0;
};

namespace detail {

/// The search state: every standpoint where it stands now, with what it sees.
class refiner {
public:
    template <class Metric>
    refiner(const geometry::scene_geometry& g, const scan::plan& p, const Metric& metric, const refine_options& opt)
        : g_(g), opt_(opt), engine_(g.walls, geometry::visibility_cell(g.walls)),
          admissible_(g.region, g.restricted, g.parameters.clearance),
          router_(g.routes, g.candidate_region, g.parameters.clearance), observations_(g),
          registrable_([&metric](const geometry::pair_observations& o) { return static_cast<bool>(metric.registrable(o)); }),
          radius_(opt.radius > 0 ? opt.radius : g.parameters.grid_size), closed_(p.closed_tour) {
        const std::size_t n = p.standpoints.size();
        ids_ = p.standpoints;
        for (std::size_t k = 0; k < n; ++k) {
            const int c = ids_[k];
            stand s;
            s.at = g.candidates[static_cast<std::size_t>(c)];
            s.vis = g.visibility[static_cast<std::size_t>(c)];
            s.parts = g.observed[static_cast<std::size_t>(c)];
            s.floor = observations_.floor_region(s.at, s.vis);
            s.corners = router_.corners_seen(s.at);
            s.fixed = std::find(g.fixed.begin(), g.fixed.end(), c) != g.fixed.end();
            stands_.push_back(std::move(s));
        }
        for (const auto& l : p.registration) {
            const auto a = std::find(ids_.begin(), ids_.end(), l.a) - ids_.begin();
            const auto b = std::find(ids_.begin(), ids_.end(), l.b) - ids_.begin();
            if (static_cast<std::size_t>(a) < n && static_cast<std::size_t>(b) < n) links_.emplace_back(a, b);
        }
        std::vector<char> in_plan(g.candidates.size(), 0);
        for (int c : ids_) in_plan[static_cast<std::size_t>(c)] = 1;
        for (const auto& e : g.registrability)
            if (in_plan[static_cast<std::size_t>(e.p)] && in_plan[static_cast<std::size_t>(e.q)])
                grid_pairs_[{std::min(e.p, e.q), std::max(e.p, e.q)}] = {true, e.wall_overlap, e.floor_overlap};
    }

    std::size_t size() const { return stands_.size(); }
    double radius() const { return radius_; }
    int evaluations() const { return evaluations_; }

    /// The length of standpoint k's two route legs if it stood at c.
    double legs_through(std::size_t k, geometry::point c, const std::vector<std::int32_t>& corners) const {
        const std::size_t n = stands_.size();
        double length = 0;
        auto leg = [&](std::size_t j) { length += router_.distance(stands_[j].at, stands_[j].corners, c, corners); };
        if (closed_ || k > 0) leg((k + n - 1) % n);
        if (closed_ || k + 1 < n) leg((k + 1) % n);
        return length;
    }

    /// Tries to move standpoint k; true when it moved (its legs got shorter).
    bool improve(std::size_t k) {
        stand& s = stands_[k];
        const std::size_t n = stands_.size();
        if (s.fixed || n < 2) return false;
        const geometry::point origin = g_.candidates[static_cast<std::size_t>(ids_[k])];
        const double current = legs_through(k, s.at, s.corners);
        const std::vector<std::size_t> needy = needy_segments(k);
        const double penalty = 1e9;
        auto objective = [&](const std::vector<double>& x) -> double {
            const geometry::point c{x[0], x[1]};
            const double off = geometry::distance(c, origin);
            if (off > radius_) return penalty + off;
            stand t;
            if (!try_position(k, c, needy, t)) return penalty + current;
            const double length = legs_through(k, c, t.corners);
            return std::isfinite(length) ? length : penalty + current;
        };
        const auto r = minimize_in_box(objective, {s.at.x, s.at.y}, {origin.x - radius_, origin.y - radius_},
                                       {origin.x + radius_, origin.y + radius_}, 0.25 * radius_, opt_.evaluations,
                                       1e-4 * radius_);
        evaluations_ += r.evaluations;
        if (r.x.size() != 2 || !(r.value < current - opt_.min_gain)) return false;
        // The exact check once more, at the point NLopt returned: it decides.
        const geometry::point c{r.x[0], r.x[1]};
        stand t;
        if (geometry::distance(c, origin) > radius_ || !try_position(k, c, needy, t)) return false;
        const double length = legs_through(k, c, t.corners);
        if (!(length < current - opt_.min_gain)) return false;
        t.moved = true;
        s = std::move(t);
        return true;
    }

    /// The refined plan: positions, legs, the route length, every registrable
    /// pair of standpoints as the registration network (a superset of the old).
    void write(scan::plan& p, double tour_before) const {
        const std::size_t n = stands_.size();
        scan::refinement r;
        r.tour_length_grid = tour_before;
        for (const stand& s : stands_) {
            r.positions.push_back(s.at);
            r.moved.push_back(s.moved ? 1 : 0);
        }
        for (std::size_t k = 0; k < legs(); ++k) {
            const stand& a = stands_[k];
            const stand& b = stands_[(k + 1) % n];
            r.legs.push_back(!a.moved && !b.moved ? g_.routes.path(ids_[k], ids_[(k + 1) % n]) : router_.path(a.at, b.at));
        }
        p.tour_length = tour();
        p.registration.clear();
        for (std::size_t a = 0; a < n; ++a)
            for (std::size_t b = a + 1; b < n; ++b) {
                const auto o = pair(a, b);
                if (!o.registrable) continue;
                const int ia = ids_[a], ib = ids_[b];
                p.registration.push_back({std::min(ia, ib), std::max(ia, ib), o.wall, o.floor});
            }
        std::sort(p.registration.begin(), p.registration.end(),
                  [](const auto& x, const auto& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
        p.refined = std::move(r);
    }

    /// The tour through the standpoints where they stand now.
    double tour() const {
        const std::size_t n = stands_.size();
        double length = 0;
        for (std::size_t k = 0; k < legs(); ++k) {
            const stand& a = stands_[k];
            const stand& b = stands_[(k + 1) % n];
            length += (!a.moved && !b.moved) ? g_.routes(ids_[k], ids_[(k + 1) % n])
                                             : router_.distance(a.at, a.corners, b.at, b.corners);
        }
        return length;
    }

private:
    /// Route legs: k -> k + 1, and last -> first when closed.
    std::size_t legs() const {
        const std::size_t n = stands_.size();
        return closed_ && n > 1 ? n : (n == 0 ? 0 : n - 1);
    }

    struct stand {
        geometry::point at;
        geometry::ring vis;
        std::vector<geometry::wall_part> parts;
        geometry::detail::floor_region floor;
        std::vector<std::int32_t> corners;
        bool fixed = false, moved = false;
    };

    /// The segments no other standpoint observes wholly: standpoint k must keep them.
    /// Segments the grid plan leaves unobserved (coverage_tolerance > 0) are not
    /// needed: keeping the others observed keeps every unobserved stretch as short.
    std::vector<std::size_t> needy_segments(std::size_t k) const {
        std::vector<std::size_t> out;
        for (std::size_t s = 0; s < g_.segments.size(); ++s) {
            const geometry::wall_segment& seg = g_.segments[s];
            if (std::none_of(ids_.begin(), ids_.end(),
                             [&](int id) { return std::binary_search(seg.observers.begin(), seg.observers.end(), id); }))
                continue;
            bool held = false;
            for (std::size_t j = 0; j < stands_.size() && !held; ++j) {
                if (j == k) continue;
                held = stands_[j].moved ? observations_.observes(stands_[j].parts, seg)
                                        : std::binary_search(seg.observers.begin(), seg.observers.end(), ids_[j]);
            }
            if (!held) out.push_back(s);
        }
        return out;
    }

    /// Standpoint k at c, if c keeps every rule: admissible, the needy
    /// segments still observed (by c and the other moved standpoints
    /// together), every link of k registrable. Fills t.
    bool try_position(std::size_t k, geometry::point c, const std::vector<std::size_t>& needy, stand& t) {
        if (!admissible_.admissible(c)) return false;
        t.at = c;
        t.corners = router_.corners_seen(c);
        engine_.compute(c, g_.parameters, t.vis, t.parts);
        if (t.vis.size() < 3) return false;
        std::vector<const std::vector<geometry::wall_part>*> lists{&t.parts}; // c and the other moved standpoints
        for (std::size_t j = 0; j < stands_.size(); ++j)
            if (j != k && stands_[j].moved) lists.push_back(&stands_[j].parts);
        for (std::size_t s : needy)
            if (!observations_.observed_together(lists, g_.segments[s])) return false;
        t.floor = observations_.floor_region(c, t.vis);
        for (const auto& [a, b] : links_) {
            if (a != k && b != k) continue;
            const std::size_t j = a == k ? b : a;
            const stand& other = stands_[j];
            const int id_k = ids_[k], id_j = ids_[j];
            const bool k_first = id_k < id_j;
            const auto o = observations_.pair(k_first ? t.at : other.at, k_first ? t.parts : other.parts,
                                              k_first ? t.floor : other.floor, !k_first ? t.at : other.at,
                                              !k_first ? t.parts : other.parts, !k_first ? t.floor : other.floor,
                                              std::min(id_k, id_j), std::max(id_k, id_j), registrable_);
            if (!o.registrable) return false;
        }
        return true;
    }

    pair_verdict pair(std::size_t a, std::size_t b) const {
        const stand& x = stands_[a];
        const stand& y = stands_[b];
        const int ia = ids_[a], ib = ids_[b];
        if (!x.moved && !y.moved) { // the pipeline's own verdict for two candidates
            const auto it = grid_pairs_.find({std::min(ia, ib), std::max(ia, ib)});
            return it != grid_pairs_.end() ? it->second : pair_verdict{false, 0, 0};
        }
        const bool a_first = ia < ib;
        const stand& p = a_first ? x : y;
        const stand& q = a_first ? y : x;
        return observations_.pair(p.at, p.parts, p.floor, q.at, q.parts, q.floor, std::min(ia, ib), std::max(ia, ib),
                                  registrable_);
    }

    const geometry::scene_geometry& g_;
    refine_options opt_;
    geometry::visibility_engine engine_;
    geometry::standpoint_test admissible_;
    geometry::free_point_router router_;
    observation_builder observations_;
    std::function<bool(const geometry::pair_observations&)> registrable_;
    double radius_;
    bool closed_;
    std::vector<int> ids_;
    std::vector<stand> stands_;
    std::vector<std::pair<std::size_t, std::size_t>> links_;
    std::map<std::pair<int, int>, pair_verdict> grid_pairs_; ///< the registrability graph's edges between the plan's candidates
    int evaluations_ = 0;
};

} // namespace detail

/// Refines plan p in place: sweeps along the route and lets NLopt move each
/// standpoint (not the fixed ones) within `radius` of its candidate to
/// shorten its two legs, accepting a position only when the geometry layer
/// confirms it: an admissible standpoint, every coverage segment still
/// observed, every registration link still registrable under `metric`.
/// Fills p.refined, p.tour_length and p.registration (every registrable pair
/// of standpoints, a superset of the links before). The tour never grows.
template <geometry::registrability_metric Metric>
refine_report refine_plan(scan::plan& p, const geometry::scene_geometry& g, const Metric& metric,
                          const refine_options& opt = {}) {
    const stopwatch clock;
    refine_report report;
    report.tour_before = report.tour_after = p.tour_length;
    if (p.standpoints.empty() || g.routes.size() != g.candidates.size() || g.routes.distance.empty()) return report;
    detail::refiner r(g, p, metric, opt);
    const double before = r.tour();
    for (int pass = 0; pass < opt.passes; ++pass) {
        bool moved = false;
        for (std::size_t k = 0; k < r.size(); ++k) {
            if (opt.time.exhausted()) break;
            moved = r.improve(k) || moved;
        }
        if (!moved) break;
    }
    report.evaluations = r.evaluations();
    // Every accepted move shortened the sum of the legs it changed, so the
    // tour is at most `before`; the refined plan is written even without moves.
    r.write(p, before);
    report.tour_before = before;
    report.tour_after = p.tour_length;
    for (char m : p.refined->moved) report.moved += m;
    report.seconds = clock.elapsed_s();
    return report;
}

} // namespace scanplan::refine
