// solve_tsp: exact symmetric TSP by branch-and-cut on a sparse core of edges
// (subtour cuts; the other edges priced in by reduced cost, as in Concorde).
#pragma once

#include "../core/limits.hpp"
#include "../core/log.hpp"
#include "../core/status.hpp"
#include "../lp/lp_problem.hpp"
#include "../lp/simplex.hpp"
#include "../mip/branch_and_cut.hpp"
#include "blossom_separator.hpp"
#include "subtour_separator.hpp"
#include "tour_heuristics.hpp"

#include <algorithm>
#include <cmath>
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
    int price_batch = 200;     ///< most edges added per pricing round
    bool blossoms = true;      ///< separate 2-matching (blossom) inequalities in the branch-and-cut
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
    int cuts = 0;              ///< subtour cuts found at the root
    double root_bound = 0.0;   ///< subtour LP bound
    double seconds = 0.0;
};

namespace detail {

/// Reduced costs of edges against the root LP duals: c_e - y_u - y_v minus
/// the dual of every subtour cut x(delta(S_k)) >= 2 (row n + k) that e crosses.
struct edge_pricer {
    int n;
    std::vector<double> y;
    std::vector<std::vector<char>> in; ///< in[k][v]: v is in S_k

    edge_pricer(int num_cities, std::vector<double> duals, const std::vector<std::vector<int>>& sets)
        : n(num_cities), y(std::move(duals)), in(sets.size(), std::vector<char>(num_cities, 0)) {
        for (std::size_t k = 0; k < sets.size(); ++k)
            for (int v : sets[k]) in[k][v] = 1;
    }
    bool crosses(std::size_t k, int u, int v) const { return in[k][u] != in[k][v]; }
    double reduced_cost(double cost, int u, int v) const {
        double rc = cost - y[u] - y[v];
        for (std::size_t k = 0; k < in.size(); ++k)
            if (crosses(k, u, v)) rc -= y[n + k];
        return rc;
    }
};

} // namespace detail

/// Exact TSP over n cities with symmetric distances d(i, j) (integral
/// distances make the pruning one unit stronger; any non-negative costs work).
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
    // Incumbent from heuristics: best of a few nearest-neighbour starts, improved.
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
    // Core: nearest neighbours of each city plus the heuristic tour's edges.
    std::set<std::pair<int, int>> core_set;
    auto key = [](int a, int b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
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
        // --- root LP with subtour cuts and pricing -------------------------------
        lp::lp_problem p;
        for (int i = 0; i < n; ++i) {
            p.row_lower.push_back(2.0);
            p.row_upper.push_back(2.0);
            p.row_names.push_back(std::string("deg").append(std::to_string(i)));
        }
        auto add_edge_column = [&](lp::lp_problem& q, int u, int v) {
            const int rows[] = {u, v};
            const double ones[] = {1.0, 1.0};
            q.add_column(d(u, v), 0.0, 1.0, rows, ones, {}, lp::var_kind::integer);
        };
        for (auto [u, v] : core) add_edge_column(p, u, v);
        std::vector<std::vector<int>> sets; // S of every subtour cut row, row n + k
        lp::simplex_solver lp(p);
        double root = 0.0;
        for (;;) {
            // cut loop
            for (;;) {
                lp.options().lim.time = opt.lim.time;
                const termination t = lp.solve();
                if (t != termination::optimal) {
                    res.status = is_limit(t) ? t : termination::numerical_error;
                    res.tour = best_tour;
                    res.length = best_len;
                    res.seconds = clock.elapsed_s();
                    return res;
                }
                subtour_separator sep(n, core);
                mip::cut_sink sink;
                const std::vector<double> x = lp.primal();
                mip::separation_point pt{x, false, 0};
                sep.separate(pt, sink);
                if (sink.empty()) break;
                // One row per distinct node set (S and its complement give the same row).
                for (const std::vector<int>& S : sep.cut_sets()) {
                    const mip::cut c = sep.cut_for(S);
                    lp.add_row(c.lower, c.upper, c.index, c.value);
                    sets.push_back(S);
                }
            }
            root = lp.objective();
            // pricing: edges outside the core with a negative reduced cost
            const detail::edge_pricer pricer(n, lp.row_duals(), sets);
            std::vector<std::pair<double, std::pair<int, int>>> negative;
            for (int u = 0; u < n; ++u)
                for (int v = u + 1; v < n; ++v) {
                    if (core_set.count({u, v})) continue;
                    const double rc = pricer.reduced_cost(d(u, v), u, v);
                    if (rc < -1e-9 * std::max(1.0, std::abs(d(u, v)))) negative.push_back({rc, {u, v}});
                }
            if (negative.empty()) break;
            std::sort(negative.begin(), negative.end());
            if (static_cast<int>(negative.size()) > opt.price_batch) negative.resize(opt.price_batch);
            for (auto& [rc, e] : negative) {
                auto [u, v] = e;
                std::vector<int> rows = {u, v};
                std::vector<double> vals = {1.0, 1.0};
                for (std::size_t k = 0; k < sets.size(); ++k)
                    if (pricer.crosses(k, u, v)) {
                        rows.push_back(n + static_cast<int>(k));
                        vals.push_back(1.0);
                    }
                lp.add_column(d(u, v), 0.0, 1.0, rows, vals);
                core.push_back(e);
                core_set.insert(e);
                ++res.priced_edges;
            }
        }
        res.root_bound = root;
        res.cuts = static_cast<int>(sets.size());
        // Reduced costs of the edges left out, for the optimality check below.
        const detail::edge_pricer pricer(n, lp.row_duals(), sets);

        // --- branch-and-cut on the core -------------------------------------------
        lp::lp_problem q;
        q.row_lower.assign(n, 2.0);
        q.row_upper.assign(n, 2.0);
        for (auto [u, v] : core) add_edge_column(q, u, v);
        subtour_separator sep(n, core);
        for (const auto& s : sets) {
            const mip::cut c = sep.cut_for(s);
            q.add_row(c.lower, c.upper, c.index, c.value);
        }
        mip::mip_options mo = opt.mip;
        mo.lim = opt.lim;
        mo.log = opt.log;
        mo.gomory_cuts = false; // subtour cuts carry the bound; Gomory rows on 0/1 tours add little
        mip::branch_and_cut<> bc(q, mo);
        bc.add_separator(sep);
        blossom_separator blossoms(n, core);
        if (opt.blossoms) bc.add_separator(blossoms);
        // MIP start: the heuristic tour (all its edges are in the core).
        {
            std::vector<double> start(core.size(), 0.0);
            std::set<std::pair<int, int>> tour_edges;
            for (int k = 0; k < n; ++k) tour_edges.insert(key(best_tour[k], best_tour[(k + 1) % n]));
            for (std::size_t e = 0; e < core.size(); ++e)
                if (tour_edges.count(key(core[e].first, core[e].second))) start[e] = 1.0;
            bc.add_start(start);
        }
        const termination t = bc.solve();
        res.nodes += bc.statistics().nodes;
        if (bc.has_solution()) {
            // Walk the chosen edges into a city order.
            std::vector<std::vector<int>> adj(n);
            const auto& x = bc.solution();
            for (std::size_t e = 0; e < core.size(); ++e)
                if (x[e] > 0.5) {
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
            res.status = t;
            res.bound = bc.bound();
            res.seconds = clock.elapsed_s();
            return res;
        }
        // Optimal on the core. An edge e outside it is in a better tour only if
        // root + rc_e < best (minus one unit for integral costs).
        const double target = integral_costs ? best_len - 1.0 + 1e-6 : best_len - 1e-9 * std::max(1.0, best_len);
        std::vector<std::pair<int, int>> needed;
        for (int u = 0; u < n; ++u)
            for (int v = u + 1; v < n; ++v) {
                if (core_set.count({u, v})) continue;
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
        for (auto e : needed) {
            core.push_back(e);
            core_set.insert(e);
        }
        if (integral_costs)
            for (auto [u, v] : needed)
                if (d(u, v) != std::round(d(u, v))) integral_costs = false;
    }
}

} // namespace scanplan::graph
