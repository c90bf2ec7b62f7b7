// The planning kit that TwoStep, OneStep, LocalSearch and auto share: option checks, the
// covering problem of a scene, the fewest standpoints, and TwoStep's plan as everyone's start.
#pragma once

#include "../../geometry/scene_geometry.hpp"
#include "../../graph/tsp.hpp"
#include "../plan.hpp"
#include "../plan_options.hpp"
#include "count_keeping_swaps.hpp"
#include "cover_level.hpp"
#include "coverage_rows.hpp"
#include "dominance.hpp"
#include "greedy_cover.hpp"
#include "network_model.hpp"
#include "plan_assembly.hpp"
#include "plan_status.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace scanplan::scan::detail {

inline void check_plan_options(const plan_options& opt) {
    if (opt.redundancy < 1)
        throw invalid_argument("scan.redundancy", "redundancy " + std::to_string(opt.redundancy) +
                                                      " is not a k of after-pruning-k-edge-connectivity (k >= 1)");
}

/// `opt` with `share` of the time it has left: for a start plan (TwoStep
/// before OneStep or LocalSearch) that must leave time to improve on it.
inline plan_options time_share(plan_options opt, double share) {
    opt.lim.time = opt.lim.time.share(share);
    return opt;
}

/// The covering problem of a whole scene over all candidates.
inline network_problem scene_network(const geometry::scene_geometry& g, const plan_options& opt) {
    network_problem np;
    np.nodes = static_cast<int>(g.candidates.size());
    np.rows = reduced_coverage(g);
    np.registration = registration_pairs(g);
    np.fixed.assign(np.nodes, 0);
    for (int f : g.fixed) np.fixed[f] = 1;
    np.redundancy = capped_redundancy(opt.redundancy, np.nodes, np.registration);
    np.paper = opt.formulation == plan_formulation::paper;
    return np;
}

/// Share of the time limit that the default formulation gives redundancy
/// 1's count before a redundancy k >= 2 level: its bound is a row there.
inline constexpr double connected_bound_time_share = 0.1;

/// The fewest standpoints (level 1 of TwoStep and OneStep). The default
/// formulation drops dominated candidates first (redundancy 1; exact for the
/// count) and adds the greedy heuristic; for redundancy k >= 2 it first
/// bounds the count with redundancy 1 (every after-pruning-k-edge-connected
/// network is connected, and that level is much smaller after the presolve)
/// and holds x(free) >= that bound. Every formulation starts from a greedy
/// plan (greedy_cover, or greedy_redundant_cover for redundancy >= 2).
inline level_result fewest_standpoints(const geometry::scene_geometry& g, const plan_options& opt,
                                       const std::vector<int>& start, const limits& lim) {
    network_problem np = scene_network(g, opt);
    limits rest = lim;
    long long bound_nodes = 0; // the redundancy-1 bound's
    if (!np.paper && np.redundancy >= 2) {
        plan_options connected = opt;
        connected.redundancy = 1;
        limits first = lim;
        first.time = lim.time.share(connected_bound_time_share);
        const level_result r1 = fewest_standpoints(g, connected, {}, first);
        if (r1.status == termination::infeasible) return r1;
        bound_nodes = r1.nodes;
        np.min_chosen = static_cast<int>(std::ceil(r1.bound - 1e-6));
        opt.log(log_level::info, "redundancy " + std::to_string(opt.redundancy) + ": at least " +
                                     std::to_string(np.min_chosen) + " free standpoints (redundancy 1's bound)");
    }
    bool greedy_heuristic = false;
    std::vector<int> dominator; // of each dropped candidate (redundancy 1, default formulation)
    if (!np.paper && np.redundancy == 1) {
        np.banned = dominated_candidates(np.nodes, np.rows, np.registration, g.fixed, &dominator);
        np.rows = reduced_rows(std::move(np.rows), np.banned);
        std::vector<std::pair<int, int>> kept;
        for (auto [a, b] : np.registration)
            if (!np.banned[a] && !np.banned[b]) kept.emplace_back(a, b);
        np.registration = std::move(kept);
        long dropped = std::count(np.banned.begin(), np.banned.end(), 1);
        opt.log(log_level::info, "presolve: " + std::to_string(dropped) + " of " + std::to_string(np.nodes) +
                                     " candidates dominated, " + std::to_string(np.rows.size()) + " coverage rows");
        greedy_heuristic = true;
    }
    // A start through dropped candidates: each replaced by the kept one that dominates it, which
    // keeps every row covered and the network connected (dominance.hpp), with no more standpoints.
    std::vector<int> s;
    for (int v : start) {
        const int w = dominator.empty() ? v : kept_replacement(v, dominator);
        if (std::find(s.begin(), s.end(), w) == s.end()) s.push_back(w);
    }
    if (s.empty()) { // a greedy plan as the first incumbent (the driver checks it against every constraint)
        const std::vector<double> ones(static_cast<std::size_t>(np.nodes), 1.0);
        s = np.redundancy >= 2 ? greedy_redundant_cover(np, ones) : greedy_cover(np, ones);
    }
    level_options lo{rest, opt.log, opt.seed, opt.zero_half_cuts};
    level_result r = solve_cover_level(np, s, lo, greedy_heuristic);
    r.nodes += bound_nodes;
    return r;
}


/// The exact route over `chosen` (candidate ids): the TSP over them, with a
/// dummy city at distance 0 for an open route. `order` is in route order
/// (candidate ids); `unreachable` names a pair with no route between them
/// (then nothing is solved).
struct exact_route {
    std::vector<int> order;
    graph::tsp_result tsp;
    std::string unreachable;
};

inline exact_route exact_route_over(const geometry::scene_geometry& g, const std::vector<int>& chosen,
                                    const plan_options& opt) {
    exact_route out;
    const int k = static_cast<int>(chosen.size());
    const bool open = !opt.closed_tour;
    const int cities = k + (open ? 1 : 0);
    auto d = [&](int i, int j) -> double {
        if (i == j) return 0.0;
        if (open && (i == k || j == k)) return 0.0;
        return g.routes(chosen[i], chosen[j]);
    };
    for (int i = 0; i < k; ++i)
        for (int j = i + 1; j < k; ++j)
            if (!(d(i, j) < geometry::geodesic_routes::unreachable)) {
                out.unreachable = "standpoints " + std::to_string(chosen[i]) + " and " + std::to_string(chosen[j]) +
                                  " cannot be reached from each other inside the routable region";
                return out;
            }
    graph::tsp_options to;
    to.lim = opt.lim;
    to.log = opt.log;
    out.tsp = graph::solve_tsp(cities, d, to);
    out.order = out.tsp.tour;
    if (open) { // rotate so the dummy is last, then drop it
        const auto it = std::find(out.order.begin(), out.order.end(), k);
        std::rotate(out.order.begin(), it + 1, out.order.end());
        out.order.pop_back();
    }
    for (int& c : out.order) c = chosen[c];
    return out;
}

/// A route of as many standpoints no longer than `order` (a plan of g, in
/// route order): the count-keeping swaps from it (shorter_route_by_swaps over
/// every candidate), then the exact tour over the set they reach. Returns that
/// route when it is shorter than `order`, else an empty one (also when the
/// time is up before it starts). `who` names the planner in the log line.
inline exact_route shorter_route_of_as_many(const geometry::scene_geometry& g, const plan_options& opt,
                                            const std::vector<int>& order, const std::string& who) {
    if (order.size() < 2 || opt.lim.time.exhausted()) return {};
    const network_problem whole = scene_network(g, opt);
    const double before = route_length(g, order, opt.closed_tour);
    std::vector<int> swapped = shorter_route_by_swaps(
        whole, order, opt.closed_tour, [&](int a, int b) { return g.routes(a, b); }, opt.lim);
    std::sort(swapped.begin(), swapped.end());
    exact_route other = exact_route_over(g, swapped, opt);
    if (!other.unreachable.empty()) return {};
    const double after = route_length(g, other.order, opt.closed_tour);
    if (!(after < before - 1e-9 * std::max(1.0, before))) return {};
    opt.log(log_level::info, who + ": swaps that keep the count and the exact tour shorten the route from " +
                                 std::to_string(before) + " to " + std::to_string(after) + " m");
    return other;
}

/// The fewest standpoints, then the exact tour through them: TwoStep's plan
/// (solve_two_step), and the start of OneStep and LocalSearch when they are
/// given none. `start` is level 1's MIP start (see solve_two_step). The
/// default formulation then breaks the tie among plans of that count toward
/// short routes: one-for-one swaps over all candidates that keep coverage and
/// the network (shorter_route_by_swaps), and the exact tour over the set they
/// reach when it is shorter; the paper formulation keeps level 1's set.
inline plan fewest_then_shortest_tour(const geometry::scene_geometry& g, const plan_options& opt, const plan* start) {
    check_plan_options(opt);
    const stopwatch clock;
    plan out;
    out.method = plan_method::twostep;
    out.closed_tour = opt.closed_tour;
    out.redundancy = opt.redundancy;
    const int n = static_cast<int>(g.candidates.size());
    if (n == 0) {
        out.status = termination::infeasible;
        out.reason = "the scene has no candidate standpoints";
        return out;
    }
    const detail::level_result l1 = fewest_standpoints(g, opt, start ? start->standpoints : std::vector<int>{}, opt.lim);
    out.nodes += l1.nodes;
    out.bound_standpoints = l1.bound;
    if (!l1.has_solution) {
        out.status = l1.status;
        if (l1.status == termination::infeasible)
            out.reason = std::string("no set of candidates covers every coverable wall") +
                         (g.floor_faces.empty() ? "" : " and floor face") + " with a connected" +
                         (opt.redundancy >= 2 ? ", after-pruning-" + std::to_string(opt.redundancy) + "-edge-connected" : std::string()) + " registration network";
        out.time_s = clock.elapsed_s();
        return out;
    }
    // Level 2: the exact tour over the chosen standpoints.
    exact_route route = exact_route_over(g, l1.chosen, opt);
    if (!route.unreachable.empty()) {
        out.status = termination::infeasible;
        out.reason = route.unreachable;
        out.time_s = clock.elapsed_s();
        return out;
    }
    out.nodes += route.tsp.nodes;
    if (opt.formulation != plan_formulation::paper) {
        exact_route polished = shorter_route_of_as_many(g, opt, route.order, "TwoStep");
        if (!polished.order.empty()) {
            out.nodes += polished.tsp.nodes;
            route = std::move(polished);
        }
    }
    set_route(out, g, std::move(route.order));
    // The count bound is level 1's over the free standpoints, plus the fixed ones; the tour
    // bound holds for these standpoints.
    compose_status(out, {{l1.status, l1.bound + static_cast<double>(g.fixed.size())}, {route.tsp.status, route.tsp.bound}});
    out.time_s = clock.elapsed_s();
    return out;
}

} // namespace scanplan::scan::detail
