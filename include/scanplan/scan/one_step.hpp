// OneStep: the paper's hierarchical model in one branch-and-cut: the fewest
// standpoints, then the shortest geodesic tour over every candidate pair.
#pragma once

#include "detail/count_fixing.hpp"
#include "detail/planning_kit.hpp"
#include "detail/plan_status.hpp"
#include "detail/tour_bounds.hpp"
#include "detail/tour_core.hpp"
#include "detail/tour_level.hpp"
#include "plan.hpp"
#include "plan_options.hpp"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace scanplan::scan {

/// The bound on every route is a TSP over this many coverage rows (and
/// fixed standpoints), picked farthest-first, given at most this share of
/// the time (detail::tour_bounds::group_tour).
inline constexpr int group_tour_groups = 80;
inline constexpr double group_tour_time_share = 0.05;

/// Candidates beyond this put too many pairs in the LP for OneStep.
inline constexpr int max_onestep_candidates = 700;

/// OneStep. Level 1 is TwoStep's (the count, proven there); level 2
/// minimizes the geodesic tour over tour-edge variables y_pq in {0, 1} (in
/// {0, 1, 2} for a closed tour of two) for every reachable pair of
/// candidates, with degree rows y(delta(p)) = 2 x_p, the standpoint count
/// held at its optimum, the covering and
/// network constraints of level 1, and generalized subtour cuts y(delta(S))
/// >= 2 (x_i + x_j - 1) (by max-flow at fractional points; the paper
/// formulation only at integral ones). An open tour gets a depot at distance
/// 0 from every candidate. The default formulation leaves out the
/// candidates and pairs that no route as short as the start's can use
/// (detail::tour_bounds) and reports its bound on every route (a TSP over
/// coverage rows) when the search stops before the LP bound passes it. `start` (a plan of the
/// same scene, e.g. TwoStep's or LocalSearch's) is the MIP start; without
/// one TwoStep runs first, with half the time limit.
inline plan solve_one_step(const geometry::scene_geometry& g, const plan_options& opt, const plan* start = nullptr) {
    detail::check_plan_options(opt);
    const stopwatch clock;
    const int n = static_cast<int>(g.candidates.size());
    if (n > max_onestep_candidates)
        throw invalid_argument("scan.too_large", "onestep puts every candidate pair in the LP and is limited to " +
                                                     std::to_string(max_onestep_candidates) + " candidates; this scene has " +
                                                     std::to_string(n) + " (use --method localsearch or a coarser --grid-size)");
    plan first = start ? *start : detail::fewest_then_shortest_tour(g, detail::time_share(opt, 0.5), nullptr);
    plan out = first;
    out.method = plan_method::onestep;
    if (first.standpoints.size() <= 1 || first.status == termination::infeasible) {
        out.time_s = clock.elapsed_s();
        return out;
    }
    const int z1 = static_cast<int>(first.standpoints.size());

    detail::network_problem np = detail::scene_network(g, opt);
    detail::tour_problem tp;
    tp.in_tour.assign(n, 1);
    tp.depot = !opt.closed_tour;
    tp.max_chosen = z1 - static_cast<int>(g.fixed.size());
    // Bounds (default formulation only): no route as short as the start's uses these candidates or steps.
    std::optional<detail::tour_bounds> bounds;
    if (!np.paper) {
        std::vector<std::vector<int>> groups = np.rows;
        for (int f : g.fixed) groups.push_back({f});
        bounds.emplace(n, [&](int a, int b) { return g.routes(a, b); }, std::move(groups), opt.closed_tour);
    }
    const double ub = first.tour_length + 1e-7 * std::max(1.0, first.tour_length);
    limits group_lim = opt.lim;
    group_lim.time = opt.lim.time.share(group_tour_time_share);
    const double route_bound = bounds ? bounds->group_tour(group_tour_groups, group_lim) : 0.0;
    std::vector<char> in_start(n, 0);
    for (int v : first.standpoints) in_start[v] = 1;
    np.banned.assign(n, 0);
    if (bounds)
        for (int v = 0; v < n; ++v)
            if (!in_start[v] && !np.fixed[v] && bounds->through_node(v) > ub) np.banned[v] = 1;
    // Level 1's LP: no plan with the start's count uses these candidates or steps (detail::count_fixing).
    const detail::count_fixing by_count = detail::count_fixing_of(np, tp.max_chosen, {opt.lim, {}, opt.seed});
    const std::vector<char> tour_banned = np.banned;
    long count_banned = 0, steps_left_by_tour = 0, steps_left_by_count = 0;
    for (int v = 0; v < n; ++v)
        if (!in_start[v] && !np.fixed[v] && !np.banned[v] && by_count.excludes(v)) np.banned[v] = 1, ++count_banned;
    std::vector<char> start_step(static_cast<std::size_t>(n) * n, 0);
    for (std::size_t i = 0; i + 1 < first.standpoints.size() + (opt.closed_tour ? 1 : 0); ++i) {
        const int a = first.standpoints[i], b = first.standpoints[(i + 1) % first.standpoints.size()];
        start_step[static_cast<std::size_t>(a) * n + b] = start_step[static_cast<std::size_t>(b) * n + a] = 1;
    }
    const bool two_node_tour = opt.closed_tour && z1 == 2; // else every step is taken at most once
    long pairs = 0;
    // Ctrl-C is honoured here too: the loop over every pair takes a second on the large scenes.
    auto stop_requested = [&] { return opt.lim.time.stop_requested(); };
    for (int a = 0; a < n && !stop_requested(); ++a)
        for (int b = a + 1; b < n; ++b) {
            const double c = g.routes(a, b);
            if (!(c < geometry::geodesic_routes::unreachable)) continue;
            ++pairs;
            const bool in_start_tour = start_step[static_cast<std::size_t>(a) * n + b];
            const bool by_tour = !in_start_tour && (tour_banned[a] || tour_banned[b] || (bounds && bounds->through_step(a, b) > ub));
            const bool by_lp = !in_start_tour && !by_tour && (np.banned[a] || np.banned[b] || by_count.excludes(a, b));
            steps_left_by_tour += by_tour;
            steps_left_by_count += by_lp;
            if (!by_tour && !by_lp) tp.edges.push_back({a, b, c, 0.0, two_node_tour ? 2.0 : 1.0});
        }
    if (bounds)
        opt.log(log_level::info, "tour bounds: every route >= " + std::to_string(route_bound) + " m; no route <= " +
                                     std::to_string(first.tour_length) + " m uses " +
                                     std::to_string(std::count(tour_banned.begin(), tour_banned.end(), 1)) + " of " +
                                     std::to_string(n) + " candidates or " + std::to_string(steps_left_by_tour) + " of " +
                                     std::to_string(pairs) + " steps (left out)");
    opt.log(log_level::info, "count fixing: cover LP bound " + std::to_string(by_count.lp_bound) + "; no plan of " +
                                 std::to_string(tp.max_chosen) + " free standpoints uses " + std::to_string(count_banned) +
                                 " more candidates or " + std::to_string(steps_left_by_count) + " more steps (left out)");
    if (stop_requested()) { // the start plan, with the bound on every route
        // As below when the search stops: the bound on every route, not the start's own tour bound.
        detail::compose_status(out, {detail::count_proof_of(first), {termination::interrupted, route_bound}});
        out.time_s = clock.elapsed_s();
        return out;
    }
    if (tp.depot)
        for (int a = 0; a < n; ++a) tp.edges.push_back({a, n, 0.0, 0.0, 1.0});
    std::vector<int> cycle = first.standpoints;
    if (tp.depot) cycle.insert(cycle.begin(), n);
    // The default formulation solves on a core of the edges, the others priced in (detail::tour_core).
    const detail::level_result r = np.paper ? detail::solve_tour_level(np, tp, cycle, {opt.lim, opt.log, opt.seed})
                                            : detail::solve_tour_level_on_core(np, tp, cycle, {opt.lim, opt.log, opt.seed});
    out.nodes += r.nodes;
    out.tour_search.ran = true;
    out.tour_search.root_bound = r.root_bound;
    out.tour_search.route_bound = route_bound;
    out.tour_search.candidates = n;
    out.tour_search.live_candidates = n - static_cast<int>(std::count(np.banned.begin(), np.banned.end(), 1));
    out.tour_search.pairs = pairs;
    out.tour_search.live_pairs = static_cast<long>(tp.edges.size()) - (tp.depot ? n : 0);
    if (r.has_solution) {
        std::vector<int> order = r.order;
        if (tp.depot) order.erase(order.begin());
        detail::set_route(out, g, std::move(order));
    }
    // The tour bound holds for every plan with the start's number of standpoints.
    detail::compose_status(out, {detail::count_proof_of(first),
                                 {r.status, r.status == termination::optimal ? r.bound : std::max(r.bound, route_bound)}});
    out.time_s = clock.elapsed_s();
    return out;
}

} // namespace scanplan::scan
