// The tour level (OneStep's level 2, LocalSearch's windows): the shortest tour through
// the chosen nodes of a network problem, with its edge columns, degree rows and subtour cuts.
#pragma once

#include "../../graph/rooted_subtour_separator.hpp"
#include "../../model/model.hpp"
#include "../../model/solve.hpp"
#include "network_model.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <span>
#include <utility>
#include <vector>

namespace scanplan::scan::detail {

/// One edge of the tour level (local ids; the depot is node `nodes`).
struct tour_edge {
    int a = 0, b = 0;
    double cost = 0.0;
    double lower = 0.0, upper = 2.0; ///< y in {lower .. upper}; 2 = a two-node tour
};

/// The tour level: a tour through every chosen node with a degree row (every
/// node with tour[v]; nodes without one are chosen or not but not visited,
/// e.g. the fixed interior of a LocalSearch route), plus the depot when
/// `depot` (an always-visited extra node, for open routes).
struct tour_problem {
    std::vector<char> in_tour;   ///< per node
    bool depot = false;
    std::vector<tour_edge> edges;
    int max_chosen = -1;         ///< sum over the non-fixed nodes' x <= this (-1: no row)
};

/// Walks the tour of the integral edge values y (a multigraph: y = 2 is a
/// two-node tour), starting at `first`.
inline std::vector<int> walk_tour(int tour_nodes, const std::vector<tour_edge>& edges, std::span<const double> y_of_edge,
                                  int first) {
    std::vector<std::vector<int>> adj(tour_nodes);
    for (std::size_t e = 0; e < edges.size(); ++e)
        for (long k = 0; k < std::lround(y_of_edge[e]); ++k) {
            adj[edges[e].a].push_back(edges[e].b);
            adj[edges[e].b].push_back(edges[e].a);
        }
    std::vector<int> order{first};
    int prev = -1, cur = first;
    while (order.size() <= static_cast<std::size_t>(tour_nodes)) {
        int next = -1;
        for (int w : adj[cur])
            if (w != prev || (adj[cur].size() == 2 && adj[cur][0] == adj[cur][1])) {
                next = w;
                break;
            }
        if (next < 0 || next == first) break;
        order.push_back(next);
        prev = cur;
        cur = next;
    }
    return order;
}

/// Edge values of a cycle through the tour nodes (node ids as in the
/// edges): fixed edges (lower == upper) keep their value and stand for one
/// step of the cycle between their ends; the other steps use a free edge.
inline std::vector<double> cycle_edge_values(const std::vector<tour_edge>& edges, const std::vector<int>& cycle) {
    std::vector<double> y(edges.size(), 0.0);
    std::map<std::pair<int, int>, std::vector<int>> free_of, fixed_of;
    for (std::size_t e = 0; e < edges.size(); ++e) {
        const std::pair<int, int> key{std::min(edges[e].a, edges[e].b), std::max(edges[e].a, edges[e].b)};
        y[e] = edges[e].lower;
        (edges[e].lower == edges[e].upper ? fixed_of : free_of)[key].push_back(static_cast<int>(e));
    }
    if (cycle.size() < 2) return y;
    for (std::size_t i = 0; i < cycle.size(); ++i) {
        const int a = cycle[i], b = cycle[(i + 1) % cycle.size()];
        const std::pair<int, int> key{std::min(a, b), std::max(a, b)};
        if (auto it = fixed_of.find(key); it != fixed_of.end() && !it->second.empty()) {
            it->second.pop_back(); // this step is the fixed edge
            continue;
        }
        if (auto it = free_of.find(key); it != free_of.end() && !it->second.empty()) y[it->second.front()] += 1.0;
    }
    return y;
}

/// The tour level as a model, with where everything lives.
struct tour_model {
    model m{"tour_level"};
    network_vars network;
    std::vector<int> tour_id;                 ///< per node (and the depot at index nodes): tour node id or -1
    std::vector<var> tour_var;                ///< per tour node: its x (or the depot's) variable
    std::vector<var> y;                       ///< per tour edge: times the tour uses it
    std::vector<std::pair<int, int>> local_edges; ///< per tour edge: its tour-node ends
    std::vector<constraint> degree;           ///< per tour node: y(delta(v)) - 2 x_v = 0
};

/// Builds the tour level: the covering part (add_network), the count row
/// x(free) <= max_chosen, the depot variable, the y variables and the degree
/// rows y(delta(v)) = 2 x_v; the objective is the tour's length. The subtour
/// family is not in it (solve_tour_level separates it; exporters add a
/// compact equivalent).
inline tour_model build_tour_level(const network_problem& np, const tour_problem& tp) {
    tour_model tm;
    model& md = tm.m;
    const network_vars& c = tm.network = add_network(md, np);
    const int m = np.nodes;
    if (tp.max_chosen >= 0) md.add_constraint(chosen_free_nodes(np, c), -inf, static_cast<double>(tp.max_chosen));
    // Tour nodes: the nodes with a degree row, then the depot.
    tm.tour_id.assign(m + 1, -1);
    for (int v = 0; v < m; ++v)
        if (tp.in_tour[v]) tm.tour_id[v] = static_cast<int>(tm.tour_var.size()), tm.tour_var.push_back(c.x[v]);
    if (tp.depot) {
        tm.tour_id[m] = static_cast<int>(tm.tour_var.size());
        tm.tour_var.push_back(md.add_integer(1.0, 1.0, "depot"));
    }
    const int k = static_cast<int>(tm.tour_var.size());
    std::vector<linear_expr> degree(k);
    for (int v = 0; v < k; ++v) degree[v] = -2.0 * tm.tour_var[v];
    linear_expr_builder length;
    for (const tour_edge& te : tp.edges) {
        const var y = md.add_integer(te.lower, te.upper);
        tm.y.push_back(y);
        tm.local_edges.emplace_back(tm.tour_id[te.a], tm.tour_id[te.b]);
        degree[tm.local_edges.back().first] += y;
        degree[tm.local_edges.back().second] += y;
        length.add(y, te.cost);
    }
    for (int v = 0; v < k; ++v) tm.degree.push_back(md.add_constraint(std::move(degree[v]), 0.0, 0.0));
    md.set_objective(std::move(length).finish());
    return tm;
}

/// The tour level's cuts at fractional points (default formulation): rooted
/// subtour cuts y(delta(S)) >= 2 x_i for S outside a set that holds a visited
/// node in every plan (the depot, up to three fixed tour nodes, the smallest
/// coverage rows, up to four sets in all), and covering-tour cuts
/// y(delta(S)) >= 2 for S holding one coverage row and missing another
/// (graph::rooted_subtour_cuts). Only rows wholly made of tour nodes count.
inline graph::rooted_subtour_cuts tour_level_cuts(const network_problem& np, const tour_problem& tp, const tour_model& tm) {
    const std::vector<int>& tour_id = tm.tour_id;
    const int m = np.nodes;
    std::vector<std::vector<int>> roots;
    if (tp.depot) roots.push_back({tour_id[m]});
    for (int v = 0; v < m && roots.size() < 3; ++v)
        if (!np.fixed.empty() && np.fixed[v] && tour_id[v] >= 0) roots.push_back({tour_id[v]});
    std::vector<std::vector<int>> tour_rows; // the coverage rows in tour ids
    for (const auto& r : np.rows)
        if (std::all_of(r.begin(), r.end(), [&](int v) { return tour_id[v] >= 0; })) {
            std::vector<int> R;
            for (int v : r) R.push_back(tour_id[v]);
            tour_rows.push_back(std::move(R));
        }
    {
        std::vector<const std::vector<int>*> by_size;
        for (const auto& R : tour_rows) by_size.push_back(&R);
        std::stable_sort(by_size.begin(), by_size.end(), [](auto* a, auto* b) { return a->size() < b->size(); });
        for (std::size_t i = 0; i < by_size.size() && roots.size() < 4; ++i) roots.push_back(*by_size[i]);
    }
    graph::rooted_subtour_cuts rooted(static_cast<int>(tm.tour_var.size()), tm.local_edges, columns_of(tm.tour_var),
                                      columns_of(tm.y), std::move(roots));
    rooted.set_rows(std::move(tour_rows));
    return rooted;
}

/// The MIP start of the tour level: the cycle `start_cycle` (tour nodes in
/// order, the depot as np.nodes) through its nodes and the fixed ones.
inline void set_tour_start(const network_problem& np, const tour_problem& tp, tour_model& tm,
                           const std::vector<int>& start_cycle) {
    const int m = np.nodes;
    std::vector<double> s(static_cast<std::size_t>(tm.m.num_vars()), 0.0);
    std::vector<int> chosen;
    for (int v : start_cycle)
        if (v < m) chosen.push_back(v);
    for (int v = 0; v < m; ++v)
        if (!np.fixed.empty() && np.fixed[v] && std::find(chosen.begin(), chosen.end(), v) == chosen.end())
            chosen.push_back(v);
    std::sort(chosen.begin(), chosen.end());
    start_network(s, np, tm.network, chosen);
    if (tp.depot) s[tm.tour_var[tm.tour_id[m]].index()] = 1.0;
    const std::vector<double> ye = cycle_edge_values(tp.edges, start_cycle);
    for (std::size_t e = 0; e < ye.size(); ++e) s[tm.y[e].index()] = ye[e];
    tm.m.set_start(s);
}

/// The visiting order of a tour-level solution (node ids, the depot as
/// np.nodes): from the depot, or else from the first chosen tour node.
inline void set_tour_order(level_result& r, const solution& sol, const network_problem& np, const tour_problem& tp,
                           const tour_model& tm) {
    if (!r.has_solution) return;
    const int m = np.nodes;
    const int k = static_cast<int>(tm.tour_var.size());
    const std::span<const double> x = sol.values();
    std::vector<double> ye(tp.edges.size());
    for (std::size_t e = 0; e < tp.edges.size(); ++e) ye[e] = x[tm.y[e].index()];
    int first = -1;
    for (int v = 0; v < k && first < 0; ++v)
        if (x[tm.tour_var[v].index()] > 0.5) first = v;
    if (tp.depot) first = tm.tour_id[m];
    std::vector<int> back(k);
    for (int v = 0; v <= m; ++v)
        if (tm.tour_id[v] >= 0) back[tm.tour_id[v]] = v;
    // Map the local edges back to node ids for the walk.
    std::vector<tour_edge> in_tour_ids = tp.edges;
    for (std::size_t e = 0; e < in_tour_ids.size(); ++e)
        in_tour_ids[e].a = tm.local_edges[e].first, in_tour_ids[e].b = tm.local_edges[e].second;
    if (first >= 0)
        for (int v : walk_tour(k, in_tour_ids, ye, first)) r.order.push_back(back[v]);
}

/// Branch-and-cut on a built tour level `tm` (of `tp`, possibly holding rows
/// added after build_tour_level): the network's separators, generalized
/// subtour cuts y(delta(S)) >= 2 (x_i + x_j - 1) by max-flow and the rooted
/// and covering-tour cuts (the paper formulation: the subtour cuts only at
/// integral points); `start_cycle` (tour nodes in order, the depot as
/// np.nodes) is a MIP start when non-empty. The order reported begins at the
/// depot, or else at the first chosen tour node. `root_cut_rounds` >= 0
/// replaces the search's root separation rounds (a caller whose model holds
/// an earlier root's cuts needs few).
inline level_result solve_tour_model(const network_problem& np, const tour_problem& tp, tour_model& tm,
                                     const std::vector<int>& start_cycle, const level_options& o, int root_cut_rounds = -1) {
    const std::vector<int> tour_col = columns_of(tm.tour_var);
    const int k = static_cast<int>(tour_col.size());
    solve_options so = solve_options_for(o);
    if (root_cut_rounds >= 0) so.mip.root_cut_rounds = root_cut_rounds;
    network_separators seps(np, tm.network);
    seps.attach(so);
    graph::connectivity_separator tour(k, tm.local_edges, tour_col, columns_of(tm.y), 2);
    lazy_only<graph::connectivity_separator> lazy_tour(tour);
    graph::rooted_subtour_cuts rooted = tour_level_cuts(np, tp, tm);
    if (np.paper) {
        so.add_separator(lazy_tour);
    } else {
        so.add_separator(tour);
        so.add_separator(rooted);
    }
    if (!start_cycle.empty()) set_tour_start(np, tp, tm, start_cycle);
    const solution sol = solve(tm.m, so);
    level_result r = level_result_of(sol, tm.network);
    set_tour_order(r, sol, np, tp, tm);
    return r;
}

/// Tour level: min tour cost over the network problem with the tour
/// problem's degree rows and edges, by solve_tour_model on the model of
/// every edge.
inline level_result solve_tour_level(const network_problem& np, const tour_problem& tp,
                                     const std::vector<int>& start_cycle, const level_options& o) {
    if (o.lim.time.stop_requested()) { // before a second of model building
        level_result stopped;
        stopped.status = termination::interrupted;
        return stopped;
    }
    tour_model tm = build_tour_level(np, tp);
    return solve_tour_model(np, tp, tm, start_cycle, o);
}

} // namespace scanplan::scan::detail
