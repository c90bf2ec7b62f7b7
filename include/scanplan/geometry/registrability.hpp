// Registrability: the metric policy concept that decides whether two scans
// can be registered, the spec's overlap rule as the default model, and the graph.
#pragma once

#include "scene_geometry.hpp"

#include <concepts>
#include <vector>

namespace scanplan::geometry {

/// A registrability metric looks at the overlaps of a pair of candidates and
/// says whether their scans can be registered, and how strongly (a weight).
template <class M>
concept registrability_metric = requires(const M& m, const pair_overlap& o) {
    { m.registrable(o) } -> std::convertible_to<bool>;
    { m.weight(o) } -> std::convertible_to<double>;
};

/// The spec's rule: registrable when L_pq >= L_min and A_pq >= A_min; the
/// weight is the wall overlap L_pq.
struct overlap_threshold_metric {
    double min_wall_overlap = 20.0;
    double min_floor_overlap = 20.0;

    static overlap_threshold_metric from(const scene_parameters& p) { return {p.min_wall_overlap, p.min_floor_overlap}; }
    bool registrable(const pair_overlap& o) const {
        return o.wall >= min_wall_overlap && o.floor >= min_floor_overlap;
    }
    double weight(const pair_overlap& o) const { return o.wall; }
};
static_assert(registrability_metric<overlap_threshold_metric>);

/// The registrability graph: one edge per registrable pair.
template <registrability_metric Metric>
std::vector<registrability_edge> registrability_graph(const std::vector<pair_overlap>& pairs, const Metric& metric) {
    std::vector<registrability_edge> out;
    for (const pair_overlap& o : pairs)
        if (metric.registrable(o)) out.push_back({o.p, o.q, static_cast<double>(metric.weight(o)), o.wall, o.floor});
    return out;
}

} // namespace scanplan::geometry
