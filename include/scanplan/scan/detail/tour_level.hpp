// The tour level (OneStep's level 2, LocalSearch's windows): the shortest tour through
// the chosen nodes of a network problem, with its edge columns, degree rows and subtour cuts.
#pragma once

#include "../../graph/rooted_subtour_separator.hpp"
#include "../../mip/branch_and_cut.hpp"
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

/// The tour level as an lp_problem, with where everything lives.
struct tour_model {
    lp::lp_problem problem;
    network_columns network;
    std::vector<int> tour_id;                 ///< per node (and the depot at index nodes): tour node id or -1
    std::vector<int> tour_col;                ///< per tour node: its x (or depot) column
    std::vector<int> y;                       ///< per tour edge: its column
    std::vector<std::pair<int, int>> local_edges; ///< per tour edge: its tour-node ends
};

/// Builds the tour level: the covering part with zero costs, the count row
/// (max_chosen), the depot column, the y columns with the edge costs and
/// the degree rows y(delta(v)) = 2 x_v. The subtour family is not in it
/// (solve_tour_level separates it; exporters add a compact equivalent).
inline tour_model build_tour_level(const network_problem& np, const tour_problem& tp) {
    tour_model tm;
    lp::problem_builder build(tm.problem);
    const network_columns c = add_network(build, np, 0.0);
    const int m = np.nodes;
    if (tp.max_chosen >= 0) {
        const int i = build.add_row(-lp::inf, static_cast<double>(tp.max_chosen));
        for (int v = 0; v < m; ++v)
            if (np.fixed.empty() || !np.fixed[v]) build.add(i, c.x[v], 1.0);
    }
    // Tour nodes: the nodes with a degree row, then the depot.
    std::vector<int>& tour_id = tm.tour_id;
    std::vector<int>& tour_col = tm.tour_col;
    tour_id.assign(m + 1, -1);
    for (int v = 0; v < m; ++v)
        if (tp.in_tour[v]) tour_id[v] = static_cast<int>(tour_col.size()), tour_col.push_back(c.x[v]);
    if (tp.depot) {
        tour_id[m] = static_cast<int>(tour_col.size());
        tour_col.push_back(build.add_col(0.0, 1.0, 1.0, "depot", lp::var_kind::integer));
    }
    const int k = static_cast<int>(tour_col.size());
    std::vector<int>& y = tm.y;
    y.resize(tp.edges.size());
    std::vector<std::pair<int, int>>& local_edges = tm.local_edges;
    for (std::size_t e = 0; e < tp.edges.size(); ++e) {
        const auto& te = tp.edges[e];
        y[e] = build.add_col(te.cost, te.lower, te.upper, {}, lp::var_kind::integer);
        local_edges.emplace_back(tour_id[te.a], tour_id[te.b]);
    }
    std::vector<int> degree(k);
    for (int v = 0; v < k; ++v) {
        degree[v] = build.add_row(0.0, 0.0);
        build.add(degree[v], tour_col[v], -2.0);
    }
    for (std::size_t e = 0; e < tp.edges.size(); ++e) {
        build.add(degree[local_edges[e].first], y[e], 1.0);
        build.add(degree[local_edges[e].second], y[e], 1.0);
    }
    build.finish();

    tm.network = c;
    return tm;
}

/// Tour level: min tour cost over the network problem with the tour
/// problem's degree rows and edges; generalized subtour cuts y(delta(S)) >=
/// 2 (x_i + x_j - 1) by max-flow (the paper formulation: only at integral
/// points). `start_cycle` (tour nodes in order, the depot as np.nodes) is
/// a MIP start when non-empty. The order reported begins at the depot, or
/// else at the first chosen tour node.
inline level_result solve_tour_level(const network_problem& np, const tour_problem& tp,
                                     const std::vector<int>& start_cycle, const level_options& o) {
    if (o.lim.time.stop_requested()) { // before a second of model building
        level_result stopped;
        stopped.status = termination::interrupted;
        return stopped;
    }
    tour_model tm = build_tour_level(np, tp);
    const lp::lp_problem& p = tm.problem;
    const network_columns& c = tm.network;
    const std::vector<int>&tour_id = tm.tour_id, &tour_col = tm.tour_col, &y = tm.y;
    const std::vector<std::pair<int, int>>& local_edges = tm.local_edges;
    const int m = np.nodes;
    const int k = static_cast<int>(tour_col.size());
    mip::branch_and_cut<> bc(p, mip_options_for(o));
    network_separators seps(np, c);
    seps.attach(bc);
    graph::connectivity_separator tour(k, local_edges, tour_col, y, 2);
    lazy_only<graph::connectivity_separator> lazy_tour(tour);
    // Root sets for the rooted cuts: the depot, fixed tour nodes, the smallest coverage rows.
    std::vector<std::vector<int>> roots;
    if (tp.depot) roots.push_back({tour_id[m]});
    for (int v = 0; v < m && roots.size() < 3; ++v)
        if (!np.fixed.empty() && np.fixed[v] && tour_id[v] >= 0) roots.push_back({tour_id[v]});
    {
        std::vector<const std::vector<int>*> rows;
        for (const auto& r : np.rows)
            if (std::all_of(r.begin(), r.end(), [&](int v) { return tour_id[v] >= 0; })) rows.push_back(&r);
        std::stable_sort(rows.begin(), rows.end(), [](auto* a, auto* b) { return a->size() < b->size(); });
        for (std::size_t i = 0; i < rows.size() && roots.size() < 4; ++i) {
            std::vector<int> R;
            for (int v : *rows[i]) R.push_back(tour_id[v]);
            roots.push_back(std::move(R));
        }
    }
    graph::rooted_subtour_cuts rooted(k, local_edges, tour_col, y, std::move(roots));
    {
        std::vector<std::vector<int>> tour_rows;
        for (const auto& r : np.rows)
            if (std::all_of(r.begin(), r.end(), [&](int v) { return tour_id[v] >= 0; })) {
                std::vector<int> R;
                for (int v : r) R.push_back(tour_id[v]);
                tour_rows.push_back(std::move(R));
            }
        rooted.set_rows(std::move(tour_rows));
    }
    if (np.paper) {
        bc.add_separator(lazy_tour);
    } else {
        bc.add_separator(tour);
        bc.add_separator(rooted);
    }
    if (!start_cycle.empty()) {
        std::vector<double> s(p.cost.size(), 0.0);
        std::vector<int> chosen;
        for (int v : start_cycle)
            if (v < m) chosen.push_back(v);
        for (int v = 0; v < m; ++v)
            if (!np.fixed.empty() && np.fixed[v] && std::find(chosen.begin(), chosen.end(), v) == chosen.end())
                chosen.push_back(v);
        std::sort(chosen.begin(), chosen.end());
        start_network(s, np, c, chosen);
        if (tp.depot) s[tour_col[tour_id[m]]] = 1.0;
        const std::vector<double> ye = cycle_edge_values(tp.edges, start_cycle);
        for (std::size_t e = 0; e < ye.size(); ++e) s[y[e]] = ye[e];
        bc.add_start(s);
    }
    level_result r = solve_level(bc, c);
    if (r.has_solution) {
        const auto& x = bc.solution();
        std::vector<double> ye(tp.edges.size());
        for (std::size_t e = 0; e < tp.edges.size(); ++e) ye[e] = x[y[e]];
        int first = -1;
        for (int v = 0; v < k && first < 0; ++v)
            if (x[tour_col[v]] > 0.5) first = v;
        if (tp.depot) first = tour_id[m];
        std::vector<int> back(k);
        for (int v = 0; v <= m; ++v)
            if (tour_id[v] >= 0) back[tour_id[v]] = v;
        // Map the local edges back to node ids for the walk.
        std::vector<tour_edge> in_tour_ids = tp.edges;
        for (std::size_t e = 0; e < in_tour_ids.size(); ++e) in_tour_ids[e].a = local_edges[e].first, in_tour_ids[e].b = local_edges[e].second;
        if (first >= 0)
            for (int v : walk_tour(k, in_tour_ids, ye, first)) r.order.push_back(back[v]);
    }
    return r;
}

} // namespace scanplan::scan::detail
