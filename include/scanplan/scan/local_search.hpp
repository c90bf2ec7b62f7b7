// LocalSearch (the paper's Algorithm 1): re-optimize a few consecutive standpoints of
// a plan at a time with the OneStep model over a window (cover and tour levels).
#pragma once

#include "detail/cover_level.hpp"
#include "detail/planning_kit.hpp"
#include "detail/plan_status.hpp"
#include "detail/tour_level.hpp"
#include "plan.hpp"
#include "plan_options.hpp"

#include <algorithm>
#include <numeric>
#include <random>
#include <string>
#include <vector>

namespace scanplan::scan {

namespace detail {

/// One LocalSearch step: the window route[lo..hi] (positions, hi >= lo) is
/// re-planned with the OneStep model while every other standpoint and the
/// route between them stay fixed. Free nodes: the window and the
/// ls_candidates candidates nearest (geodesically) to it. The route between
/// the fixed ends a (before the window) and b (after it) is one fixed edge
/// a-b of the fixed path's length; the subproblem finds the fewest new
/// standpoints, then the shortest path a -> ... -> b through them. With an
/// open route, a or b may be the depot (distance 0). Returns the new
/// window, or nothing when it is not better (fewer standpoints, or as many
/// and a shorter route). `coverage` is reduced_coverage(g).
struct window_result {
    bool improved = false;
    std::vector<int> window;   ///< new standpoints in route order
    long long nodes = 0;
};

inline window_result improve_window(const geometry::scene_geometry& g, const std::vector<std::vector<int>>& coverage,
                                    const plan_options& opt, const std::vector<int>& route, int lo, int hi,
                                    const limits& lim) {
    window_result out;
    const int n = static_cast<int>(g.candidates.size());
    const int len = static_cast<int>(route.size());
    const bool closed = opt.closed_tour;
    // Route positions in the window, and its fixed ends (-1: the depot).
    std::vector<int> window;
    for (int i = lo; i <= hi; ++i) window.push_back(route[((i % len) + len) % len]);
    const int a = closed ? route[(((lo - 1) % len) + len) % len] : (lo > 0 ? route[lo - 1] : -1);
    const int b = closed ? route[((hi + 1) % len + len) % len] : (hi + 1 < len ? route[hi + 1] : -1);
    std::vector<char> in_window(n, 0), is_route(n, 0);
    for (int v : window) in_window[v] = 1;
    for (int v : route) is_route[v] = 1;
    if (closed && (a == b || in_window[a] || in_window[b])) return out; // too few fixed standpoints
    if (!closed && a < 0 && b < 0) return out;
    // Fixed path b -> ... -> a (the rest of the route), its length.
    double fixed_length = 0.0;
    if (closed) {
        for (int i = hi + 1; i < lo - 1 + len; ++i)
            fixed_length += g.routes(route[((i % len) + len) % len], route[(((i + 1) % len) + len) % len]);
    } else {
        for (int i = 0; i + 1 < lo; ++i) fixed_length += g.routes(route[i], route[i + 1]);
        for (int i = hi + 1; i + 1 < len; ++i) fixed_length += g.routes(route[i], route[i + 1]);
    }
    // Free nodes: the window, then the nearest other candidates.
    std::vector<double> near(n, geometry::geodesic_routes::unreachable);
    for (int v = 0; v < n; ++v)
        for (int w : window) near[v] = std::min(near[v], g.routes(v, w));
    std::vector<int> others;
    for (int v = 0; v < n; ++v)
        if (!is_route[v] && near[v] < geometry::geodesic_routes::unreachable) others.push_back(v);
    std::stable_sort(others.begin(), others.end(), [&](int p, int q) { return near[p] < near[q]; });
    if (static_cast<int>(others.size()) > opt.ls_candidates) others.resize(static_cast<std::size_t>(opt.ls_candidates));
    // Local ids: fixed route standpoints, then the free nodes.
    std::vector<int> cand, local(n, -1);
    for (int v : route)
        if (!in_window[v]) local[v] = static_cast<int>(cand.size()), cand.push_back(v);
    const int num_fixed = static_cast<int>(cand.size());
    for (int v : window) local[v] = static_cast<int>(cand.size()), cand.push_back(v);
    for (int v : others) local[v] = static_cast<int>(cand.size()), cand.push_back(v);
    const int m = static_cast<int>(cand.size());
    network_problem np;
    np.nodes = m;
    np.paper = opt.formulation == plan_formulation::paper;
    np.fixed.assign(m, 0);
    for (int i = 0; i < num_fixed; ++i) np.fixed[i] = 1;
    for (int f : g.fixed)
        if (local[f] >= 0) np.fixed[local[f]] = 1;
    std::vector<std::vector<int>> rows;
    for (const auto& r : coverage) {
        if (std::any_of(r.begin(), r.end(), [&](int v) { return local[v] >= 0 && local[v] < num_fixed; })) continue;
        std::vector<int> lr;
        for (int v : r)
            if (local[v] >= 0) lr.push_back(local[v]);
        if (lr.empty()) return out; // cannot happen for a feasible route
        rows.push_back(std::move(lr));
    }
    np.rows = reduced_rows(std::move(rows));
    for (const auto& e : g.registrability)
        if (local[e.p] >= 0 && local[e.q] >= 0)
            np.registration.emplace_back(std::min(local[e.p], local[e.q]), std::max(local[e.p], local[e.q]));
    np.redundancy = capped_redundancy(opt.redundancy, m, np.registration);
    // Level 1: the fewest free standpoints.
    std::vector<int> start_window;
    for (int v : window) start_window.push_back(local[v]);
    std::vector<int> start_chosen = start_window;
    for (int i = 0; i < num_fixed; ++i) start_chosen.push_back(i);
    std::sort(start_chosen.begin(), start_chosen.end());
    level_options lo_opt{lim, {}, opt.seed, opt.zero_half_cuts};
    const level_result l1 = solve_cover_level(np, start_chosen, lo_opt);
    out.nodes += l1.nodes;
    if (!l1.has_solution) return out;
    int fixed_in_window = 0;
    for (int v : window) fixed_in_window += np.fixed[local[v]] ? 1 : 0;
    const int z1 = static_cast<int>(std::lround(l1.objective)); // free nodes chosen (fixed window nodes cost 0)
    // Level 2: the shortest route a -> new standpoints -> b.
    tour_problem tp;
    tp.in_tour.assign(m, 0);
    for (int i = num_fixed; i < m; ++i) tp.in_tour[i] = 1;
    const int la = a >= 0 ? local[a] : m, lb = b >= 0 ? local[b] : m;
    tp.depot = a < 0 || b < 0;
    if (a >= 0) tp.in_tour[la] = 1;
    if (b >= 0) tp.in_tour[lb] = 1;
    tp.max_chosen = z1;
    auto dist = [&](int p, int q) { // local ids, m = depot
        if (p == m || q == m) return 0.0;
        return g.routes(cand[p], cand[q]);
    };
    std::vector<int> tour_nodes;
    for (int i = 0; i < m; ++i)
        if (tp.in_tour[i]) tour_nodes.push_back(i);
    if (tp.depot) tour_nodes.push_back(m);
    for (std::size_t i = 0; i < tour_nodes.size(); ++i)
        for (std::size_t j = i + 1; j < tour_nodes.size(); ++j) {
            const int p = tour_nodes[i], q = tour_nodes[j];
            const double c = dist(p, q);
            if (!(c < geometry::geodesic_routes::unreachable)) continue;
            const bool ends = (p == la && q == lb) || (p == lb && q == la);
            tp.edges.push_back({p, q, c, 0.0, ends ? 1.0 : 2.0});
        }
    tp.edges.push_back({std::min(la, lb), std::max(la, lb), fixed_length, 1.0, 1.0}); // the fixed route b -> a
    std::vector<int> cycle{la};
    for (int v : start_window) cycle.push_back(v);
    cycle.push_back(lb);
    const level_result l2 = solve_tour_level(np, tp, cycle, lo_opt);
    out.nodes += l2.nodes;
    if (!l2.has_solution) return out;
    // Orient the cycle a, window..., b.
    std::vector<int> order = l2.order;
    const auto it = std::find(order.begin(), order.end(), la);
    if (it == order.end()) return out;
    std::rotate(order.begin(), it, order.end());
    if (order.size() > 2 && order[1] == lb) std::reverse(order.begin() + 1, order.end());
    if (order.back() != lb) return out;
    std::vector<int> fresh;
    for (std::size_t i = 1; i + 1 < order.size(); ++i) fresh.push_back(cand[order[i]]);
    double old_length = fixed_length, new_length = fixed_length;
    std::vector<int> old_path{la}, new_path{la};
    for (int v : window) old_path.push_back(local[v]);
    for (std::size_t i = 1; i + 1 < order.size(); ++i) new_path.push_back(order[i]);
    old_path.push_back(lb), new_path.push_back(lb);
    for (std::size_t i = 0; i + 1 < old_path.size(); ++i) old_length += dist(old_path[i], old_path[i + 1]);
    for (std::size_t i = 0; i + 1 < new_path.size(); ++i) new_length += dist(new_path[i], new_path[i + 1]);
    const int old_count = static_cast<int>(window.size()) - fixed_in_window;
    const int new_count = static_cast<int>(fresh.size()) - fixed_in_window;
    if (new_count < old_count || (new_count == old_count && new_length < old_length - 1e-9 * std::max(1.0, old_length))) {
        out.improved = true;
        out.window = std::move(fresh);
    }
    return out;
}

/// The options LocalSearch refuses (and `auto` checks before its first stage).
inline void check_local_search_options(const plan_options& opt) {
    check_plan_options(opt);
    if (opt.ls_neighbours < 0 || opt.ls_neighbours % 2 != 0)
        throw invalid_argument("scan.ls_neighbours", "local search neighbours must be even and >= 0, got " +
                                                         std::to_string(opt.ls_neighbours));
    if (opt.ls_iterations < 1) throw invalid_argument("scan.ls_iterations", "local search needs at least one iteration");
    if (opt.ls_restarts < 0)
        throw invalid_argument("scan.ls_restarts", "local search restarts must be >= 0, got " + std::to_string(opt.ls_restarts));
}

} // namespace detail

/// LocalSearch (Algorithm 1): start from `start` (when null, TwoStep's plan
/// with half the time limit);
/// i = ls_iterations times, for every standpoint s in shuffled order (seeded
/// by opt.seed), re-plan s and its np = ls_neighbours route neighbours (np/2
/// on each side) with the OneStep model, the rest of the route fixed, and
/// keep the result when it has fewer standpoints or a shorter route. Then,
/// while time is left, up to ls_restarts further runs of the i passes from the
/// same start, each in its own shuffled order; the best run's route is kept
/// (run 0 is the paper's algorithm, so restarts never give a worse plan). The
/// plan is feasible, not proven optimal: status feasible, optimal false,
/// bound_standpoints the start's, no tour bound.
inline plan solve_local_search(const geometry::scene_geometry& g, const plan_options& opt, const plan* start = nullptr) {
    detail::check_local_search_options(opt);
    const stopwatch clock;
    plan out = start ? *start : detail::fewest_then_shortest_tour(g, detail::time_share(opt, 0.5), nullptr);
    out.method = plan_method::localsearch;
    if (out.standpoints.size() < 2 || out.status == termination::infeasible) {
        out.time_s = clock.elapsed_s();
        return out;
    }
    const double initial = out.tour_length;
    const std::vector<int> start_route = out.standpoints;
    const std::vector<std::vector<int>> coverage = detail::reduced_coverage(g); // once for every window
    std::mt19937 rng(opt.seed ? opt.seed : 20240611u);
    const int half = opt.ls_neighbours / 2;
    bool stopped = false; // the time ran out in the first run (a restart may always be cut short)
    int improvements = 0;
    std::vector<int> best_route;
    double best_length = 0.0;
    int runs = 0;
    for (int run = 0; run <= opt.ls_restarts; ++run) {
        if (run > 0 && opt.lim.time.exhausted()) break;
        ++runs;
        std::vector<int> route = start_route;
        bool run_stopped = false;
        for (int iter = 0; iter < opt.ls_iterations && !run_stopped; ++iter) {
            std::vector<int> order = route;
            std::shuffle(order.begin(), order.end(), rng);
            for (int s : order) {
                if (opt.lim.time.exhausted()) {
                    run_stopped = true;
                    break;
                }
                const auto pos_it = std::find(route.begin(), route.end(), s);
                if (pos_it == route.end()) continue; // replaced by an earlier step
                const int pos = static_cast<int>(pos_it - route.begin()), len = static_cast<int>(route.size());
                int lo = pos - half, hi = pos + half;
                if (hi - lo + 1 > len - 1 && opt.closed_tour) { lo = pos, hi = pos + std::max(0, len - 3); }
                if (!opt.closed_tour) lo = std::max(lo, 0), hi = std::min(hi, len - 1);
                const detail::window_result w = detail::improve_window(g, coverage, opt, route, lo, hi, opt.lim);
                out.nodes += w.nodes;
                if (!w.improved) continue;
                ++improvements;
                // Splice: route positions lo..hi (cyclic when closed) become w.window.
                std::vector<int> next;
                if (opt.closed_tour) {
                    for (int i = hi + 1; i < lo + len; ++i) next.push_back(route[((i % len) + len) % len]);
                    next.insert(next.end(), w.window.begin(), w.window.end());
                } else {
                    next.assign(route.begin(), route.begin() + lo);
                    next.insert(next.end(), w.window.begin(), w.window.end());
                    next.insert(next.end(), route.begin() + hi + 1, route.end());
                }
                route = std::move(next);
            }
        }
        if (run == 0) stopped = run_stopped;
        // Every run's route is feasible (each splice keeps coverage and registrability):
        // the fewest standpoints, then the shortest route, is kept.
        const double length = detail::route_length(g, route, opt.closed_tour);
        if (run == 0 || route.size() < best_route.size() ||
            (route.size() == best_route.size() && length < best_length - 1e-9 * std::max(1.0, best_length))) {
            best_route = route;
            best_length = length;
        }
        if (stopped) break;
    }
    const std::vector<int>& route = best_route;
    detail::set_route(out, g, route);
    opt.log(log_level::info, "local search: " + std::to_string(improvements) + " improving steps in " + std::to_string(runs) +
                                 " run(s), route " + std::to_string(initial) + " m -> " + std::to_string(out.tour_length) + " m");
    // The count as the start proved it (for the route's count now); no tour bound: a heuristic.
    const termination tour = stopped ? (opt.lim.time.stop_requested() ? termination::interrupted : termination::time_limit)
                                     : termination::feasible;
    detail::compose_status(out, {detail::count_proof_of(out), {tour, 0.0}});
    out.time_s = clock.elapsed_s();
    return out;
}

} // namespace scanplan::scan
