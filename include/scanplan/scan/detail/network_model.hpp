// The models shared by TwoStep, OneStep and LocalSearch: the covering level
// (fewest standpoints, registrable network) and the tour level over them.
#pragma once

#include "../../core/limits.hpp"
#include "../../core/log.hpp"
#include "../../core/status.hpp"
#include "../../graph/bridge_separator.hpp"
#include "../../graph/connectivity_separator.hpp"
#include "../../lp/lp_problem.hpp"
#include "../../mip/branch_and_cut.hpp"
#include "induced_connectivity.hpp"
#include "rooted_subtour_cuts.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::scan::detail {

/// A covering problem on local nodes 0..m-1: every row needs a chosen node,
/// the chosen nodes' registration network is connected (redundancy 1) or
/// after-pruning-k-edge-connected (redundancy k >= 2: the nodes of degree
/// >= 2 in it induce a k-edge-connected graph), `fixed` nodes are chosen,
/// `banned` ones are not. Rows and edges use local ids.
struct network_problem {
    int nodes = 0;
    std::vector<std::vector<int>> rows;
    std::vector<std::pair<int, int>> registration; ///< a < b
    std::vector<char> fixed, banned;               ///< per node (empty: none)
    int redundancy = 1;
    bool paper = false;  ///< the paper's formulation: single-commodity flow connectivity, lazy DFJ subtours
    int min_chosen = 0;  ///< a valid lower bound on the chosen free nodes (a row when > 0), e.g. redundancy 1's
};

/// k of after-pruning-k-edge-connectivity with the same feasible networks
/// but no coefficient beyond need: a core of two or more nodes needs k links
/// at each, so every k above the most links of any node (plus one) allows
/// only cores of one node, as that value does.
inline int capped_redundancy(int k, int nodes, const std::vector<std::pair<int, int>>& registration) {
    std::vector<int> links(static_cast<std::size_t>(std::max(nodes, 0)), 0);
    for (auto [a, b] : registration) ++links[a], ++links[b];
    const int most = links.empty() ? 0 : *std::max_element(links.begin(), links.end());
    return std::max(1, std::min(k, most + 1));
}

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

/// Where the covering part lives in an lp_problem.
struct network_columns {
    std::vector<int> x;                 ///< per node
    std::vector<int> z;                 ///< per registration edge (redundancy >= 2)
    std::vector<int> d;                 ///< per node: 1 when it keeps degree >= 2 (redundancy >= 3)
    int w_begin = -1;                   ///< paper: the sink columns w_v = w_begin + v
    int f_begin = -1;                   ///< paper: flows f_ab = f_begin + 2e, f_ba = f_begin + 2e + 1
};

/// Adds the covering part: x columns (cost `x_cost` for free nodes), the
/// coverage rows, the count row x(free) >= min_chosen, for redundancy >= 2
/// the edge columns z with z <= x_a, z <= x_b, z >= x_a + x_b - 1, for
/// redundancy k >= 3 the core columns d_v (binary: v has degree >= 2 in the
/// network, so it stays after pruning) with d_v <= x_v, 2 d_v <= z(delta(v))
/// and z(delta(v)) <= 1 + (deg v - 1) d_v, and in the paper formulation the
/// flow columns and rows of its eqs. (5)-(8).
inline network_columns add_network(lp::problem_builder& build, const network_problem& np, double x_cost) {
    network_columns c;
    for (int v = 0; v < np.nodes; ++v) {
        const bool fixed = !np.fixed.empty() && np.fixed[v], banned = !np.banned.empty() && np.banned[v];
        c.x.push_back(build.add_col(fixed ? 0.0 : x_cost, fixed ? 1.0 : 0.0, banned && !fixed ? 0.0 : 1.0,
                              std::string("x").append(std::to_string(v)), lp::var_kind::integer));
    }
    for (const auto& r : np.rows) {
        const int i = build.add_row(1.0, lp::inf);
        for (int v : r) build.add(i, c.x[v], 1.0);
    }
    if (np.min_chosen > 0) {
        const int i = build.add_row(static_cast<double>(np.min_chosen), lp::inf);
        for (int v = 0; v < np.nodes; ++v)
            if (np.fixed.empty() || !np.fixed[v]) build.add(i, c.x[v], 1.0);
    }
    const int m = np.nodes;
    if (np.redundancy >= 2)
        for (std::size_t e = 0; e < np.registration.size(); ++e) {
            const auto [a, b] = np.registration[e];
            const int z = build.add_col(0.0, 0.0, 1.0, std::string("z").append(std::to_string(e)), lp::var_kind::integer);
            c.z.push_back(z);
            for (int end : {a, b}) {
                const int i = build.add_row(-lp::inf, 0.0);
                build.add(i, z, 1.0);
                build.add(i, c.x[end], -1.0);
            }
            const int i = build.add_row(-lp::inf, 1.0);
            build.add(i, c.x[a], 1.0);
            build.add(i, c.x[b], 1.0);
            build.add(i, z, -1.0);
        }
    if (np.redundancy >= 3) { // binary z fix d: degree >= 2 forces d = 1, degree <= 1 forces d = 0
        std::vector<std::vector<int>> z_at(m);
        for (std::size_t e = 0; e < np.registration.size(); ++e) {
            z_at[np.registration[e].first].push_back(c.z[e]);
            z_at[np.registration[e].second].push_back(c.z[e]);
        }
        for (int v = 0; v < m; ++v) {
            const int d = build.add_col(0.0, 0.0, 1.0, std::string("d").append(std::to_string(v)), lp::var_kind::integer);
            c.d.push_back(d);
            const int below_x = build.add_row(-lp::inf, 0.0);
            build.add(below_x, d, 1.0);
            build.add(below_x, c.x[v], -1.0);
            const int two_edges = build.add_row(0.0, lp::inf);
            build.add(two_edges, d, -2.0);
            for (int z : z_at[v]) build.add(two_edges, z, 1.0);
            const double deg = static_cast<double>(z_at[v].size());
            if (deg < 2) continue;
            const int one_edge_unless_core = build.add_row(-lp::inf, 1.0);
            build.add(one_edge_unless_core, d, -(deg - 1.0));
            for (int z : z_at[v]) build.add(one_edge_unless_core, z, 1.0);
        }
    }
    if (np.paper && m > 1) { // Shirabe's flow: (5) one sink, (6) w <= x, (7) outflow <= (|V|-1) x, (8) balance
        std::vector<int> w(m);
        for (int v = 0; v < m; ++v)
            w[v] = build.add_col(0.0, 0.0, 1.0, std::string("w").append(std::to_string(v)), lp::var_kind::integer);
        c.w_begin = w[0];
        const int one_sink = build.add_row(1.0, 1.0);
        for (int v = 0; v < m; ++v) {
            build.add(one_sink, w[v], 1.0);
            const int i = build.add_row(-lp::inf, 0.0);
            build.add(i, w[v], 1.0);
            build.add(i, c.x[v], -1.0);
        }
        std::vector<int> out_row(m), balance_row(m);
        for (int v = 0; v < m; ++v) {
            out_row[v] = build.add_row(-lp::inf, 0.0);
            build.add(out_row[v], c.x[v], -static_cast<double>(m - 1));
            balance_row[v] = build.add_row(0.0, lp::inf); // out - in - x + |V| w >= 0
            build.add(balance_row[v], c.x[v], -1.0);
            build.add(balance_row[v], w[v], static_cast<double>(m));
        }
        c.f_begin = build.problem().num_cols();
        for (const auto& [a, b] : np.registration)
            for (auto [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
                const int f = build.add_col(0.0, 0.0, lp::inf, {}, lp::var_kind::continuous);
                build.add(out_row[from], f, 1.0);
                build.add(balance_row[from], f, 1.0);
                build.add(balance_row[to], f, -1.0);
            }
    }
    return c;
}

/// A separator's constraint family alone, enforced only on integral points
/// (the paper's lazy DFJ-style subtour elimination): no fractional cuts.
template <mip::constraint_family S>
class lazy_only {
public:
    explicit lazy_only(S& s) : s_(s) {}
    std::string name() const { return s_.name(); }
    bool check(std::span<const double> x) const { return s_.check(x); }
    void enforce(const mip::separation_point& p, mip::cut_sink& k) { s_.enforce(p, k); }

private:
    S& s_;
};

/// The separators of the covering part, built over the columns; they live
/// as long as this object: connectivity of the chosen nodes (default
/// formulation; the paper's uses flow rows), for redundancy 2 the paper's
/// bridge cuts (eq. 15), for redundancy k >= 3 the cuts z(delta(S)) >= k
/// (d_s + d_t - 1) between core nodes (Definition 1 for every k).
class network_separators {
public:
    network_separators(const network_problem& np, const network_columns& c) {
        if (!np.paper) {
            // The node columns are 0..m-1 in every model here; induced_connectivity needs that.
            for (int v = 0; v < np.nodes; ++v)
                if (c.x[v] != v) throw invalid_argument("scan.internal", "node columns must come first");
            connected_.emplace(np.nodes, np.registration);
        }
        if (np.redundancy == 2) bridges_.emplace(np.nodes, np.registration, c.z);
        if (np.redundancy >= 3) core_.emplace(np.nodes, np.registration, c.d, c.z, np.redundancy);
    }
    network_separators(const network_separators&) = delete;
    network_separators& operator=(const network_separators&) = delete;

    template <class BC>
    void attach(BC& bc) {
        if (connected_) bc.add_separator(*connected_);
        if (bridges_) bc.add_separator(*bridges_);
        if (core_) bc.add_separator(*core_);
    }

private:
    std::optional<induced_connectivity> connected_;
    std::optional<graph::bridge_separator> bridges_;
    std::optional<graph::connectivity_separator> core_;
};

/// The result of a level: the chosen nodes and, for the tour level, the
/// visiting order of the tour nodes (the depot as `nodes`).
struct level_result {
    termination status = termination::not_solved;
    bool has_solution = false;
    std::vector<int> chosen;   ///< ascending
    std::vector<int> order;    ///< tour order (tour level)
    double objective = 0.0, bound = 0.0, gap = 0.0;
    long long nodes = 0;
};

inline std::vector<int> chosen_nodes(std::span<const double> x, const network_columns& c) {
    std::vector<int> out;
    for (std::size_t v = 0; v < c.x.size(); ++v)
        if (x[c.x[v]] > 0.5) out.push_back(static_cast<int>(v));
    return out;
}

/// Solves a level's branch-and-cut and collects what every level reports:
/// status, nodes, bound, gap and, with a solution, its value and chosen nodes.
inline level_result solve_level(mip::branch_and_cut<>& bc, const network_columns& c) {
    level_result r;
    r.status = bc.solve();
    r.nodes = bc.statistics().nodes;
    r.bound = std::isfinite(bc.bound()) ? bc.bound() : 0.0;
    r.gap = bc.gap();
    if (bc.has_solution()) {
        r.has_solution = true;
        r.objective = bc.objective();
        r.chosen = chosen_nodes(bc.solution(), c);
    }
    return r;
}

/// Start values of the covering part for the chosen nodes.
inline void start_network(std::vector<double>& start, const network_problem& np, const network_columns& c,
                          const std::vector<int>& chosen) {
    std::vector<char> on(np.nodes, 0);
    for (int v : chosen) on[v] = 1, start[c.x[v]] = 1.0;
    std::vector<int> degree(np.nodes, 0);
    for (std::size_t e = 0; e < c.z.size(); ++e)
        if (on[np.registration[e].first] && on[np.registration[e].second]) {
            start[c.z[e]] = 1.0;
            ++degree[np.registration[e].first];
            ++degree[np.registration[e].second];
        }
    for (std::size_t v = 0; v < c.d.size(); ++v) start[c.d[v]] = degree[v] >= 2 ? 1.0 : 0.0;
    if (c.w_begin < 0 || chosen.empty()) return;
    // Flow: a spanning tree of the chosen network towards the sink chosen[0].
    const int m = np.nodes;
    start[c.w_begin + chosen[0]] = 1.0;
    std::vector<std::vector<std::pair<int, int>>> adj(m); // (neighbour, edge index)
    for (std::size_t e = 0; e < np.registration.size(); ++e) {
        const auto [a, b] = np.registration[e];
        if (on[a] && on[b]) adj[a].push_back({b, static_cast<int>(e)}), adj[b].push_back({a, static_cast<int>(e)});
    }
    std::vector<int> parent(m, -2), parent_edge(m, -1), order{chosen[0]};
    parent[chosen[0]] = -1;
    for (std::size_t h = 0; h < order.size(); ++h)
        for (auto [w, e] : adj[order[h]])
            if (parent[w] == -2) parent[w] = order[h], parent_edge[w] = e, order.push_back(w);
    std::vector<double> subtree(m, 0.0);
    const int f0 = c.f_begin;
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
        const int v = *it;
        subtree[v] += 1.0;
        if (parent[v] < 0) continue;
        const int e = parent_edge[v];
        const bool forward = np.registration[e].first == v; // flow v -> parent
        start[f0 + 2 * e + (forward ? 0 : 1)] = subtree[v];
        subtree[parent[v]] += subtree[v];
    }
}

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

/// Options of one level's solve.
struct level_options {
    limits lim{};
    logger log{};
    unsigned seed = 0;
};

inline mip::mip_options mip_options_for(const level_options& o) {
    mip::mip_options mo;
    mo.lim = o.lim;
    mo.log = o.log;
    if (o.seed) mo.seed = o.seed;
    return mo;
}

/// Covering level: min (number of chosen free nodes) over the network
/// problem. `start` (chosen nodes) is a MIP start when non-empty.
inline level_result solve_cover_level(const network_problem& np, const std::vector<int>& start,
                                      const level_options& o,
                                      mip::heuristic heuristic = {}) {
    lp::lp_problem p;
    lp::problem_builder build(p);
    const network_columns c = add_network(build, np, 1.0);
    build.finish();
    mip::branch_and_cut<> bc(p, mip_options_for(o));
    network_separators seps(np, c);
    seps.attach(bc);
    if (heuristic) bc.add_heuristic(std::move(heuristic));
    if (!start.empty()) {
        std::vector<double> s(p.cost.size(), 0.0);
        start_network(s, np, c, start);
        bc.add_start(s);
    }
    return solve_level(bc, c);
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
    rooted_subtour_cuts rooted(k, local_edges, tour_col, y, std::move(roots));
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
