// OneStep: the paper's hierarchical model in one branch-and-cut: the fewest
// standpoints, then the shortest geodesic tour over every candidate pair.
#pragma once

#include "two_step.hpp"

#include <algorithm>
#include <string>
#include <vector>

namespace scanplan::scan {

/// Candidates beyond this put too many pairs in the LP for OneStep.
inline constexpr int max_onestep_candidates = 700;

/// OneStep. Level 1 is TwoStep's (the count, proven there); level 2
/// minimizes the geodesic tour over tour-edge variables y_pq in {0, 1, 2}
/// for every reachable pair of candidates, with degree rows y(delta(p)) =
/// 2 x_p, the standpoint count held at its optimum, the covering and
/// network constraints of level 1, and generalized subtour cuts y(delta(S))
/// >= 2 (x_i + x_j - 1) (by max-flow at fractional points; the paper
/// formulation only at integral ones). An open tour gets a depot at distance
/// 0 from every candidate. `start` (a plan of the same scene, e.g. TwoStep's
/// or LocalSearch's) is the MIP start; without one TwoStep runs first.
inline plan solve_one_step(const geometry::scene_geometry& g, const plan_options& opt, const plan* start = nullptr) {
    detail::check_plan_options(opt);
    deadline clock(opt.lim);
    const int n = static_cast<int>(g.candidates.size());
    if (n > max_onestep_candidates)
        throw invalid_argument("scan.too_large", "onestep puts every candidate pair in the LP and is limited to " +
                                                     std::to_string(max_onestep_candidates) + " candidates; this scene has " +
                                                     std::to_string(n) + " (use --method localsearch or a coarser --grid-size)");
    plan first = start ? *start : solve_two_step(g, opt);
    plan out = first;
    out.method = "onestep";
    if (first.standpoints.size() <= 1 || first.status == termination::infeasible) {
        out.time_s = clock.elapsed_s();
        return out;
    }
    const int z1 = static_cast<int>(first.standpoints.size());
    const bool level1_proven = first.bound_standpoints >= z1 - 0.5;

    detail::network_problem np = detail::scene_network(g, opt);
    detail::tour_problem tp;
    tp.in_tour.assign(n, 1);
    tp.depot = !opt.closed_tour;
    tp.max_chosen = z1 - static_cast<int>(g.fixed.size());
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) {
            const double c = g.routes(a, b);
            if (c < geometry::geodesic_routes::unreachable) tp.edges.push_back({a, b, c, 0.0, 2.0});
        }
    if (tp.depot)
        for (int a = 0; a < n; ++a) tp.edges.push_back({a, n, 0.0, 0.0, 1.0});
    std::vector<int> cycle = first.standpoints;
    if (tp.depot) cycle.insert(cycle.begin(), n);
    limits lim = opt.lim;
    lim.time_limit_s = std::max(0.0, opt.lim.time_limit_s - clock.elapsed_s());
    const detail::level_result r = detail::solve_tour_level(np, tp, cycle, {lim, opt.log, opt.seed});
    out.nodes += r.nodes;
    out.bound_tour_length = r.bound;
    if (r.has_solution) {
        std::vector<int> order = r.order;
        if (tp.depot) order.erase(order.begin());
        detail::set_route(out, g, std::move(order));
    }
    out.status = !level1_proven && r.status == termination::optimal ? first.status : r.status;
    out.optimal = level1_proven && r.status == termination::optimal;
    out.gap = r.gap;
    out.time_s = clock.elapsed_s();
    return out;
}

} // namespace scanplan::scan
