// solve_tsp: exact symmetric TSP by branch-and-cut on a sparse core of edges
// (subtour cuts; the other edges priced in by reduced cost, as in Concorde).
#pragma once

#include "../core/limits.hpp"
#include "../core/log.hpp"
#include "../core/status.hpp"
#include "../mip/options.hpp"
#include "../mip/separator.hpp"
#include "../model/constraint.hpp"
#include "../model/cuts.hpp"
#include "../model/incremental_lp.hpp"
#include "../model/linear_expr.hpp"
#include "../model/model.hpp"
#include "../model/solution.hpp"
#include "../model/solve.hpp"
#include "../model/var.hpp"
#include "blossom_separator.hpp"
#include "comb_separator.hpp"
#include "lin_kernighan.hpp"
#include "subtour_separator.hpp"
#include "tour_heuristics.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <chrono>
#include <numeric>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::graph {

struct tsp_options {
    limits lim{};
    logger log{};
    int core_neighbours = 8;   ///< each city's nearest neighbours start in the core
    int kicks_per_city = 20;    ///< iterated local search: double-bridge kicks per city for the start tour
    double good_tour_share = 0.002; ///< local optima within this share of the best give their edges to the core
    double heuristic_time_share = 0.1; ///< at most this share of the time limit goes to the start tour
    double early_join_share = 1.0; ///< edges that could improve the start tour join the core before the search when at most this share of it (0: never)
    int price_batch = 200;     ///< most edges added per pricing round
    bool blossoms = true;      ///< separate 2-matching (blossom) inequalities in the branch-and-cut
    bool combs = true;         ///< separate block combs (comb_separator) in the branch-and-cut (at the root: comb_max_depth)
    int comb_max_depth = 0;    ///< combs only at nodes of at most this depth (< 0: everywhere; 0, the default: the root, measured best on rd400, d493)
    bool lin_kernighan = false; ///< start tour by Chained Lin-Kernighan instead of iterated 2-opt + Or-opt
    mip::mip_options mip{};    ///< branch-and-cut settings (limits are taken from lim)
};

struct tsp_result {
    termination status = termination::not_solved;
    std::vector<int> tour;     ///< city order, 0-based (empty when none)
    double length = 0.0;       ///< length of `tour`
    double bound = 0.0;        ///< proven lower bound
    std::int64_t nodes = 0;
    int core_edges = 0;        ///< edges in the final LP
    int priced_edges = 0;      ///< edges added by pricing
    int early_edges = 0;       ///< edges that joined before the search (they could improve the start tour)
    int passes = 0;            ///< branch-and-cut passes (another after each failed optimality check)
    int cuts = 0;              ///< subtour cuts found at the root
    double root_bound = 0.0;   ///< subtour LP bound
    double start_length = 0.0; ///< length of the heuristic start tour
    double cut_root_bound = 0.0; ///< root bound of the (last) branch-and-cut, with its blossom/comb cuts
    long long combs = 0;       ///< comb cuts emitted by comb_separator (all passes)
    double seconds = 0.0;
};

namespace detail {

/// Reduced costs of edges against the root LP duals: c_e - y_u - y_v minus
/// the dual of every subtour cut x(delta(S_k)) >= 2 that e crosses.
struct edge_pricer {
    std::vector<double> y;     ///< y[v]: dual of v's degree constraint
    std::vector<double> ycut;  ///< ycut[k]: dual of the cut of S_k
    std::vector<std::vector<char>> in; ///< in[k][v]: v is in S_k

    edge_pricer(const incremental_lp& lp, const std::vector<constraint>& degree,
                const std::vector<constraint>& cut_rows, const std::vector<std::vector<int>>& sets)
        : y(degree.size()), ycut(cut_rows.size()), in(sets.size(), std::vector<char>(degree.size(), 0)) {
        for (std::size_t v = 0; v < degree.size(); ++v) y[v] = lp.dual(degree[v]);
        for (std::size_t k = 0; k < cut_rows.size(); ++k) ycut[k] = lp.dual(cut_rows[k]);
        for (std::size_t k = 0; k < sets.size(); ++k)
            for (int v : sets[k]) in[k][v] = 1;
    }
    bool crosses(std::size_t k, int u, int v) const { return in[k][u] != in[k][v]; }
    double reduced_cost(double cost, int u, int v) const {
        double rc = cost - y[u] - y[v];
        for (std::size_t k = 0; k < in.size(); ++k)
            if (crosses(k, u, v)) rc -= ycut[k];
        return rc;
    }
};

/// The column of edge 0: the graph separators read edge k at column offset + k,
/// and x[k] is column x[0] + k (the model holds only the edge variables, made
/// in core order).
inline int column_offset(const std::vector<var>& x) { return x.front().index(); }

} // namespace detail

/// Exact TSP over n cities with symmetric distances d(i, j) (integral
/// distances make the pruning one unit stronger; any non-negative costs work).
///
/// A model over binary x_e, one per edge of a sparse core (each city's
/// nearest neighbours and the heuristic tour), with x(delta(v)) = 2. Its LP
/// relaxation is solved live (incremental_lp): subtour cuts are added as
/// constraints and edges outside the core with a negative reduced cost as
/// variables (with their entries in the degree and cut rows), re-solved warm,
/// until neither is found. The model, cuts included, is then solved by
/// branch-and-cut (scanplan::solve with the subtour and blossom separators,
/// the heuristic tour as MIP start). A core optimum is optimal when no edge
/// left out has root bound + reduced cost below the tour (one unit below for
/// integral costs); otherwise those edges join the core and it starts over.
template <class Distance>
tsp_result solve_tsp(int n, const Distance& d, tsp_options opt = {}) {
    const stopwatch clock;
    tsp_result res;
    if (n < 3) {
        res.tour.resize(static_cast<std::size_t>(std::max(n, 0)));
        std::iota(res.tour.begin(), res.tour.end(), 0);
        res.length = n == 2 ? 2 * d(0, 1) : 0.0;
        res.bound = res.length;
        res.status = termination::optimal;
        return res;
    }
    // Incumbent: the best of a few nearest-neighbour starts, improved, then iterated local
    // search from it; the edges of its good local optima join the core (they are where a
    // shortest tour is likely to run), with each city's nearest neighbours.
    std::set<std::pair<int, int>> core_set;
    auto key = [](int a, int b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
    std::vector<int> best_tour;
    double best_len = lp::inf;
    for (int s = 0; s < std::min(n, 5); ++s) {
        std::vector<int> t = nearest_neighbour_tour(n, d, (s * n) / std::min(n, 5));
        const double len = improve_tour(t, d);
        if (len < best_len) {
            best_len = len;
            best_tour = t;
        }
    }
    {
        const double heuristic_s = opt.lim.time.has_deadline() ? opt.heuristic_time_share * opt.lim.time.remaining_s() : lp::inf;
        auto stop = [&] { return opt.lim.time.stop_requested() || clock.elapsed_s() >= heuristic_s; };
        auto collect = [&](const std::vector<int>& t) {
            for (std::size_t k = 0; k < t.size(); ++k) core_set.insert(key(t[k], t[(k + 1) % t.size()]));
        };
        if (opt.lin_kernighan)
            best_len = chained_lin_kernighan(best_tour, d, opt.kicks_per_city * n, opt.mip.seed, stop, opt.good_tour_share, collect);
        else
            best_len = iterated_local_search(best_tour, d, opt.kicks_per_city * n, opt.mip.seed, stop, opt.good_tour_share, collect);
        res.start_length = best_len;
        opt.log(log_level::info, "tsp: start tour " + std::to_string(best_len) + " by " +
                                     (opt.lin_kernighan ? "chained Lin-Kernighan (" : "iterated local search (") +
                                     std::to_string(opt.kicks_per_city * n) + " kicks at most, " +
                                     std::to_string(clock.elapsed_s()) + " s)");
    }
    for (int i = 0; i < n; ++i) {
        std::vector<int> others;
        for (int j = 0; j < n; ++j)
            if (j != i) others.push_back(j);
        const int k = std::min<int>(opt.core_neighbours, static_cast<int>(others.size()));
        std::partial_sort(others.begin(), others.begin() + k, others.end(),
                          [&](int a, int b) { return d(i, a) < d(i, b); });
        for (int t = 0; t < k; ++t) core_set.insert(key(i, others[t]));
    }
    for (int k = 0; k < n; ++k) core_set.insert(key(best_tour[k], best_tour[(k + 1) % n]));
    std::vector<std::pair<int, int>> core(core_set.begin(), core_set.end());

    bool integral_costs = true;
    for (auto [u, v] : core)
        if (d(u, v) != std::round(d(u, v))) integral_costs = false;

    for (int outer = 0;; ++outer) {
        // --- the model: x_e per core edge, degree constraints -------------------------
        model m("tsp");
        m.reserve(core.size(), static_cast<std::size_t>(n));
        std::vector<var> x;                          // x[k]: edge core[k]
        std::map<std::pair<int, int>, var> edge_var; // edge -> its variable
        x.reserve(core.size());
        linear_expr length;
        std::vector<linear_expr> incident(static_cast<std::size_t>(n));
        for (auto [u, v] : core) {
            const var xe = m.add_binary();
            x.push_back(xe);
            edge_var.emplace(std::make_pair(u, v), xe);
            length.add_term(xe, d(u, v));
            incident[u].add_term(xe, 1.0);
            incident[v].add_term(xe, 1.0);
        }
        m.set_objective(std::move(length));
        std::vector<constraint> degree;
        degree.reserve(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i)
            degree.push_back(m.add_constraint(std::move(incident[i]) == 2.0, "deg" + std::to_string(i)));

        // --- root LP with subtour cuts and pricing, re-solved warm -------------------
        incremental_lp lp(m);
        lp.options().lim.time = opt.lim.time;
        std::vector<std::vector<int>> sets; // S of every subtour cut
        std::vector<constraint> cut_rows;   // cut_rows[k]: x(delta(sets[k])) >= 2
        double root = 0.0;
        for (;;) {
            // cut loop
            for (;;) {
                const termination t = lp.solve();
                if (t != termination::optimal) {
                    res.status = is_limit(t) ? t : termination::numerical_error;
                    res.tour = best_tour;
                    res.length = best_len;
                    res.seconds = clock.elapsed_s();
                    return res;
                }
                subtour_separator sep(n, core, detail::column_offset(x));
                mip::cut_sink sink;
                sep.separate(mip::separation_point{lp.values(), false, 0}, sink);
                if (sink.empty()) break;
                // One constraint per distinct node set (S and its complement give the same row).
                for (const std::vector<int>& S : sep.cut_sets()) {
                    cut_rows.push_back(lp.add_constraint(to_constraint(m, sep.cut_for(S))));
                    sets.push_back(S);
                }
            }
            root = lp.objective_value();
            // pricing: edges outside the core with a negative reduced cost
            const detail::edge_pricer pricer(lp, degree, cut_rows, sets);
            std::vector<std::pair<double, std::pair<int, int>>> negative;
            for (int u = 0; u < n; ++u)
                for (int v = u + 1; v < n; ++v) {
                    if (edge_var.count({u, v})) continue;
                    const double rc = pricer.reduced_cost(d(u, v), u, v);
                    if (rc < -1e-9 * std::max(1.0, std::abs(d(u, v)))) negative.push_back({rc, {u, v}});
                }
            if (negative.empty()) break;
            std::sort(negative.begin(), negative.end());
            if (static_cast<int>(negative.size()) > opt.price_batch) negative.resize(opt.price_batch);
            std::vector<column_entry> column;
            for (auto& [rc, e] : negative) {
                auto [u, v] = e;
                column.assign({{degree[u], 1.0}, {degree[v], 1.0}});
                for (std::size_t k = 0; k < sets.size(); ++k)
                    if (pricer.crosses(k, u, v)) column.push_back({cut_rows[k], 1.0});
                const var xe = lp.add_var(0.0, 1.0, var_type::binary, d(u, v), column);
                x.push_back(xe);
                edge_var.emplace(e, xe);
                core.push_back(e);
                ++res.priced_edges;
            }
        }
        res.root_bound = root;
        res.cuts = static_cast<int>(sets.size());
        // Reduced costs of the edges left out (root duals), for the optimality check below.
        const detail::edge_pricer pricer(lp, degree, cut_rows, sets);
        // The edges the optimality check below would ask for against the incumbent (root + rc_e
        // no more than it, minus one unit for integral costs) join the core now when they are
        // no more than the core itself (a good start tour), so that the search runs once: the
        // incumbent only gets shorter, so the check then asks for none of the edges still left
        // out. Their reduced costs are >= 0, so the root LP stays optimal. More of them (a poor
        // start) would slow every node; the check then adds those a better tour still needs.
        {
            const double target = integral_costs ? best_len - 1.0 + 1e-6 : best_len - 1e-9 * std::max(1.0, best_len);
            std::vector<std::pair<int, int>> early;
            for (int u = 0; u < n; ++u)
                for (int v = u + 1; v < n; ++v)
                    if (!edge_var.count({u, v}) && root + pricer.reduced_cost(d(u, v), u, v) <= target) early.emplace_back(u, v);
            if (!early.empty() && static_cast<double>(early.size()) <= opt.early_join_share * static_cast<double>(core.size())) {
                res.early_edges += static_cast<int>(early.size());
                std::vector<column_entry> column;
                for (auto [u, v] : early) {
                    column.assign({{degree[u], 1.0}, {degree[v], 1.0}});
                    for (std::size_t k = 0; k < sets.size(); ++k)
                        if (pricer.crosses(k, u, v)) column.push_back({cut_rows[k], 1.0});
                    const var xe = lp.add_var(0.0, 1.0, var_type::binary, d(u, v), column);
                    x.push_back(xe);
                    edge_var.emplace(std::make_pair(u, v), xe);
                    core.emplace_back(u, v);
                    if (d(u, v) != std::round(d(u, v))) integral_costs = false;
                }
                opt.log(log_level::info, "tsp: " + std::to_string(early.size()) +
                                             " edges outside the core could improve the start tour by their root reduced cost; they join the core");
            }
        }

        // --- branch-and-cut on the core (the model holds the root's cuts) ------------
        mip::mip_options mo = opt.mip;
        mo.lim = opt.lim;
        mo.log = opt.log;
        mo.gomory_cuts = false; // subtour cuts carry the bound; Gomory rows on 0/1 tours add little
        solve_options so(mo);
        subtour_separator sep(n, core, detail::column_offset(x));
        so.add_separator(sep);
        blossom_separator blossoms(n, core, detail::column_offset(x));
        if (opt.blossoms) so.add_separator(blossoms);
        comb_separator combs(n, core, detail::column_offset(x));
        combs.set_max_depth(opt.comb_max_depth);
        if (opt.combs) so.add_separator(combs);
        // MIP start: the heuristic tour (all its edges are in the core); the other edges start at 0.
        for (int k = 0; k < n; ++k) m.set_start(edge_var.at(key(best_tour[k], best_tour[(k + 1) % n])), 1.0);
        const solution s = solve(m, so);
        ++res.passes;
        res.cut_root_bound = s.root_bound();
        res.combs += combs.stats().combs;
        const termination t = s.status();
        res.nodes += s.nodes();
        if (s.has_values()) {
            // Walk the chosen edges into a city order.
            std::vector<std::vector<int>> adj(n);
            for (std::size_t e = 0; e < core.size(); ++e)
                if (s.value(x[e]) > 0.5) {
                    adj[core[e].first].push_back(core[e].second);
                    adj[core[e].second].push_back(core[e].first);
                }
            std::vector<int> tour = {0};
            int prev = -1, cur = 0;
            while (static_cast<int>(tour.size()) < n) {
                const int next = adj[cur][0] != prev ? adj[cur][0] : adj[cur][1];
                tour.push_back(next);
                prev = cur;
                cur = next;
            }
            const double len = tour_length(tour, d);
            if (len < best_len) {
                best_len = len;
                best_tour = tour;
            }
        }
        res.tour = best_tour;
        res.length = best_len;
        res.core_edges = static_cast<int>(core.size());
        if (t != termination::optimal) {
            // The core's bound holds for tours inside the core; a tour through an edge e
            // left out costs at least root + rc_e (the root duals are feasible for every
            // edge: pricing ended with none negative).
            double outside = lp::inf;
            for (int u = 0; u < n; ++u)
                for (int v = u + 1; v < n; ++v)
                    if (!edge_var.count({u, v})) outside = std::min(outside, root + pricer.reduced_cost(d(u, v), u, v));
            res.status = t;
            res.bound = std::min(s.bound(), outside);
            res.seconds = clock.elapsed_s();
            return res;
        }
        // Optimal on the core. An edge e outside it is in a better tour only if
        // root + rc_e < best (minus one unit for integral costs).
        const double target = integral_costs ? best_len - 1.0 + 1e-6 : best_len - 1e-9 * std::max(1.0, best_len);
        std::vector<std::pair<int, int>> needed;
        for (int u = 0; u < n; ++u)
            for (int v = u + 1; v < n; ++v) {
                if (edge_var.count({u, v})) continue;
                if (root + pricer.reduced_cost(d(u, v), u, v) <= target) needed.push_back({u, v});
            }
        if (needed.empty()) {
            res.status = termination::optimal;
            res.bound = best_len;
            res.seconds = clock.elapsed_s();
            return res;
        }
        opt.log(log_level::info, "tsp: " + std::to_string(needed.size()) +
                                     " edges outside the core could improve the tour; adding them and resolving");
        for (auto e : needed) core.push_back(e);
        if (integral_costs)
            for (auto [u, v] : needed)
                if (d(u, v) != std::round(d(u, v))) integral_costs = false;
    }
}

} // namespace scanplan::graph
