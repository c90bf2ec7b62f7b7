// Independent checks of a whole plan against the scene's definition (coverage by ray
// tests, the spec's registrability, pruned edge connectivity, the route in free space).
#pragma once

#include "independent_checks.hpp"

#include <scanplan/geometry/scene_geometry.hpp>
#include <scanplan/graph/algorithms.hpp>
#include <scanplan/scan/plan.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::test_support {

/// Every property a plan must have, checked from the scene's definition rather than
/// from the planner's data: each standpoint a candidate, visited once, the fixed ones
/// included; every coverable segment observed (by the coverage rows and by a ray test
/// at its midpoint); the links exactly the registrable standpoint pairs, connected and,
/// for redundancy k >= 2, k-edge-connected after pruning; each leg of the route in free
/// space, adding up to the reported length. Returns what is wrong, one line each
/// (empty: the plan passes). Used by tests/geometry and by bench/plan on its plans.
inline std::vector<std::string> plan_violations(const geometry::scene_geometry& geo, const scan::plan& p, int redundancy,
                                                bool closed) {
    std::vector<std::string> bad;
    auto say = [&](auto&&... parts) {
        std::ostringstream s;
        (s << ... << parts);
        bad.push_back(s.str());
    };
    if (p.standpoints.empty()) {
        say("no standpoints");
        return bad;
    }
    const int n = static_cast<int>(geo.candidates.size());
    std::vector<char> on(n, 0);
    for (int v : p.standpoints) {
        if (v < 0 || v >= n) {
            say("standpoint ", v, " is not a candidate (", n, " candidates)");
            return bad;
        }
        if (on[v]) say("standpoint ", v, " visited twice");
        on[v] = 1;
    }
    for (int f : geo.fixed)
        if (!on[f]) say("fixed standpoint ", f, " missing");
    double missed_exact = 0, missed_ray = 0;
    for (const auto& s : geo.segments) {
        if (std::none_of(s.observers.begin(), s.observers.end(), [&](int v) { return on[v] != 0; }))
            missed_exact += s.length;
        const double t = 0.5 * (s.t0 + s.t1);
        if (std::none_of(p.standpoints.begin(), p.standpoints.end(),
                         [&](int v) { return ray_sees(geo, geo.candidates[v], s.wall, t); }))
            missed_ray += s.length;
    }
    if (missed_exact != 0.0) say("coverage rows: ", missed_exact, " m of coverable wall unobserved");
    if (missed_ray > 0.005 * geo.coverable_length) // critical-point rounding only
        say("ray tests: ", missed_ray, " m of coverable wall unobserved (allowed ", 0.005 * geo.coverable_length, " m)");
    std::set<std::pair<int, int>> registrable;
    for (const auto& o : geo.overlaps)
        if (on[o.p] && on[o.q] && o.wall >= geo.parameters.min_wall_overlap && o.floor >= geo.parameters.min_floor_overlap)
            registrable.insert({std::min(o.p, o.q), std::max(o.p, o.q)});
    std::set<std::pair<int, int>> links;
    for (const auto& l : p.registration) links.insert({std::min(l.a, l.b), std::max(l.a, l.b)});
    if (links != registrable)
        say("registration: ", links.size(), " links where the spec's rule gives ", registrable.size(), " registrable pairs");
    std::vector<std::pair<int, int>> edges(links.begin(), links.end()); // the plan's own network
    std::vector<graph::weighted_edge> weighted;
    for (auto [a, b] : edges) weighted.push_back({a, b, 1.0});
    int components = 0;
    for (const auto& c : graph::components(n, weighted, 0.5))
        if (std::any_of(c.begin(), c.end(), [&](int v) { return on[v] != 0; })) ++components;
    if (components != 1) say("registration network in ", components, " pieces");
    if (redundancy >= 2) { // after pruning the pendant standpoints once, k edge-disjoint paths join every two left
        const int k = pruned_edge_connectivity(n, edges);
        if (k < redundancy) say("registration network ", k, "-edge-connected after pruning, redundancy ", redundancy, " asked");
    }
    double length = 0;
    const std::size_t legs = closed ? p.standpoints.size() : p.standpoints.size() - 1;
    for (std::size_t s = 0; s < legs && p.standpoints.size() > 1; ++s) {
        const int a = p.standpoints[s], b = p.standpoints[(s + 1) % p.standpoints.size()];
        const auto path = geo.routes.path(a, b);
        if (path.size() < 2) {
            say("no route between standpoints ", a, " and ", b);
            return bad;
        }
        if (!in_free_space(geo, path)) say("the leg ", a, " -> ", b, " leaves the free space");
        length += polyline_length(path);
    }
    if (std::abs(p.tour_length - length) > 1e-6 * std::max(1.0, length))
        say("tour length ", p.tour_length, " m reported, ", length, " m along the legs");
    return bad;
}

} // namespace scanplan::test_support
