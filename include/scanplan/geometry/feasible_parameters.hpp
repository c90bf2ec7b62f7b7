// Feasible registrability parameters: whether one registrability component covers
// R, and which values of a metric's declared thresholds make it so (searched, verified). CGAL-free.
#pragma once

#include "registrability.hpp"
#include "scene_geometry.hpp"

#include <scanplan/core/error.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <numeric>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::geometry {

namespace detail {

struct union_find {
    std::vector<int> parent;
    explicit union_find(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
    int find(int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    }
    void unite(int a, int b) { parent[find(a)] = find(b); }
};

} // namespace detail

/// Components of the candidates under `edges` (pairs p, q): does one of them
/// observe every coverable segment (and floor face) and hold every fixed
/// candidate? That is exactly when the planners' covering problem with a
/// connected registration network (redundancy 1) has a solution.
template <class Edges>
bool one_component_covers(const scene_geometry& g, const Edges& edges) {
    const std::size_t n = g.candidates.size();
    if (n == 0) return g.segments.empty() && g.fixed.empty();
    detail::union_find uf(n);
    for (const auto& [p, q] : edges) uf.unite(p, q);
    // Roots of the components that could still cover everything.
    std::vector<int> alive;
    for (std::size_t c = 0; c < n; ++c)
        if (uf.find(static_cast<int>(c)) == static_cast<int>(c)) alive.push_back(static_cast<int>(c));
    for (int f : g.fixed) {
        const int r = uf.find(f);
        std::erase_if(alive, [&](int c) { return c != r; });
    }
    std::vector<std::size_t> stamp(n, 0);
    std::size_t row = 0;
    auto keep_observers = [&](const std::vector<int>& observers) {
        ++row;
        for (int o : observers) stamp[uf.find(o)] = row;
        std::erase_if(alive, [&](int c) { return stamp[c] != row; });
    };
    for (std::size_t s = 0; s < g.segments.size() && !alive.empty(); ++s) keep_observers(g.segments[s].observers);
    for (std::size_t f = 0; f < g.floor_faces.size() && !alive.empty(); ++f) keep_observers(g.floor_faces[f].observers);
    return !alive.empty();
}

/// What the search found for a metric's declared thresholds.
struct feasible_parameters {
    std::string metric;                      ///< metric_name() of the metric in force
    std::vector<metric_parameter> in_force;  ///< the thresholds it declares, with their values in force (empty: none)
    bool found = false;                      ///< `suggested` makes one component cover R
    double scale = 0;                        ///< found: suggested = scale * in_force, scale < 1 (the largest found)
    std::vector<double> suggested;           ///< found: every threshold, in the order of in_force
    /// Per threshold: the largest value found at which lowering it alone (the
    /// others in force) makes one component cover R; none when that cannot.
    std::vector<std::optional<double>> alone;
    std::string note;                        ///< in words
};

namespace detail {

/// Bisection over the thresholds `values(t)` (t = 0: every scaled threshold 0,
/// t = 1: the values in force) for the largest t < 1 at which one component
/// covers R. Lowering a threshold only adds registrable pairs, so a pair
/// registrable at hi is registrable at every t below it and one not
/// registrable at lo at none above it: each step asks the metric about the
/// pairs undecided between lo and hi only. The answer is checked once more
/// against every pair (so a metric that is not monotone gets no false hint).
template <parameterized_registrability_metric M>
class threshold_search {
public:
    threshold_search(const scene_geometry& g, const M& metric)
        : g_(g), metric_(metric), index_(g.walls, g.segments, g.candidates.size()) {
        for (const pair_overlap& o : g.overlaps)
            if (o.p < 0 || o.q < 0 || static_cast<std::size_t>(o.p) >= g.candidates.size() ||
                static_cast<std::size_t>(o.q) >= g.candidates.size())
                throw invalid_argument("geometry.bad_pair", "pair (" + std::to_string(o.p) + ", " + std::to_string(o.q) +
                                                                ") names a candidate outside the candidates");
        for (const metric_parameter& p : metric.parameters()) in_force_.push_back(p.value);
    }

    /// The thresholds at t: the masked ones scaled by t, the others in force.
    std::vector<double> values_at(double t, const std::vector<char>& scaled) const {
        std::vector<double> v = in_force_;
        for (std::size_t i = 0; i < v.size(); ++i)
            if (scaled[i]) v[i] *= t;
        return v;
    }

    /// The pairs of `among` (indices into g.overlaps) that `values` make registrable.
    std::vector<int> registrable(const std::vector<double>& values, const std::vector<int>& among) const {
        const M m = metric_.with_parameters(std::span<const double>(values));
        std::vector<int> out;
        for (int k : among) {
            const pair_overlap& o = g_.overlaps[k];
            const pair_observations obs(o, g_.candidates[o.p], g_.candidates[o.q], index_);
            if (m.registrable(obs)) out.push_back(k);
        }
        return out;
    }

    bool covers(const std::vector<int>& a, const std::vector<int>& b = {}) const {
        std::vector<std::pair<int, int>> e;
        e.reserve(a.size() + b.size());
        for (int k : a) e.emplace_back(g_.overlaps[k].p, g_.overlaps[k].q);
        for (int k : b) e.emplace_back(g_.overlaps[k].p, g_.overlaps[k].q);
        return one_component_covers(g_, e);
    }

    /// The largest t < 1 found, verified; none when even t = 0 does not cover
    /// R, or when t = 1 already does (nothing to suggest).
    std::optional<double> largest_feasible(const std::vector<char>& scaled) const {
        std::vector<int> all(g_.overlaps.size());
        std::iota(all.begin(), all.end(), 0);
        std::vector<int> at_lo = registrable(values_at(0, scaled), all);
        if (!covers(at_lo)) return std::nullopt;
        std::vector<int> sure = registrable(values_at(1, scaled), at_lo); // registrable at hi
        if (covers(sure)) return std::nullopt;
        std::vector<int> undecided; // registrable at lo, not at hi
        std::set_difference(at_lo.begin(), at_lo.end(), sure.begin(), sure.end(), std::back_inserter(undecided));
        double lo = 0, hi = 1;
        for (int step = 0; step < 200 && hi - lo > 1e-10 * hi && hi > 1e-12; ++step) {
            const double mid = lo + (hi - lo) / 2;
            std::vector<int> got = registrable(values_at(mid, scaled), undecided);
            if (covers(sure, got)) {
                lo = mid;
                undecided = std::move(got);
            } else {
                hi = mid;
                std::vector<int> rest;
                std::set_difference(undecided.begin(), undecided.end(), got.begin(), got.end(), std::back_inserter(rest));
                std::vector<int> more;
                std::merge(sure.begin(), sure.end(), got.begin(), got.end(), std::back_inserter(more));
                sure = std::move(more);
                undecided = std::move(rest);
            }
        }
        if (!covers(registrable(values_at(lo, scaled), all))) return std::nullopt; // the check, over every pair
        return lo;
    }

private:
    const scene_geometry& g_;
    const M& metric_;
    const shared_wall_index index_;
    std::vector<double> in_force_;
};

inline std::string threshold_list(const std::vector<metric_parameter>& p, const std::vector<double>* values = nullptr) {
    std::string out;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (i) out += i + 1 == p.size() ? " and " : ", ";
        out += p[i].name;
        if (values) { // rounded down at 3 decimals: lower thresholds are looser, so still feasible
            char v[64];
            std::snprintf(v, sizeof v, " %.3f %s", std::floor((*values)[i] * 1000) / 1000, p[i].unit.c_str());
            out += v;
        }
    }
    return out;
}

} // namespace detail

/// For a metric that declares its thresholds: the largest scale t < 1 of all
/// of them together, and per threshold the largest value lowered alone, at
/// which one registrability component covers R (redundancy 1), each checked
/// on the graph that those values give. For a metric that declares none:
/// nothing found, and a note that says no value can be suggested.
/// `redundancy`: the plan's k, named in the note when >= 2.
template <registrability_metric M>
feasible_parameters search_feasible_parameters(const scene_geometry& g, const M& metric, int redundancy = 1) {
    feasible_parameters out;
    out.metric = metric_name(metric);
    if constexpr (!parameterized_registrability_metric<M>) {
        out.note = "the " + out.metric + " registrability metric in force declares no parameters: no value can be suggested";
        return out;
    } else {
        out.in_force = metric.parameters();
        const std::size_t m = out.in_force.size();
        if (m == 0) {
            out.note = "the " + out.metric + " registrability metric in force declares no parameters: no value can be suggested";
            return out;
        }
        const detail::threshold_search<M> search(g, metric);
        const auto t = search.largest_feasible(std::vector<char>(m, 1));
        out.alone.resize(m);
        for (std::size_t i = 0; i < m; ++i) {
            std::vector<char> only(m, 0);
            only[i] = 1;
            if (const auto ti = search.largest_feasible(only)) out.alone[i] = search.values_at(*ti, only)[i];
        }
        const std::string rule = "the " + out.metric + " rule's ";
        if (!t) {
            out.note = "no values of " + rule + detail::threshold_list(out.in_force) +
                       " (down to 0) make one registrability component cover every coverable wall: no value can be suggested";
            return out;
        }
        out.found = true;
        out.scale = *t;
        out.suggested = search.values_at(*t, std::vector<char>(m, 1));
        char scale[48];
        std::snprintf(scale, sizeof scale, "%.6g", *t);
        out.note = "one registrability component covers every coverable wall at " + rule +
                   detail::threshold_list(out.in_force, &out.suggested) + " (the values in force scaled by " + scale + ")";
        if (redundancy >= 2)
            out.note += "; checked for a connected network (redundancy 1), a necessary condition for redundancy " +
                        std::to_string(redundancy);
        return out;
    }
}

} // namespace scanplan::geometry
