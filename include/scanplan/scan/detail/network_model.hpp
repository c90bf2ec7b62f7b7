// The covering part that both levels of the planners share: a network problem (rows,
// registration, redundancy), its columns and rows, its separators, and a level's solve.
#pragma once

#include "../../core/limits.hpp"
#include "../../core/log.hpp"
#include "../../core/status.hpp"
#include "../../graph/bridge_separator.hpp"
#include "../../graph/connectivity_separator.hpp"
#include "../../lp/lp_problem.hpp"
#include "../../mip/branch_and_cut.hpp"
#include "../../graph/induced_connectivity_separator.hpp"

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
    std::optional<graph::induced_connectivity> connected_;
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

} // namespace scanplan::scan::detail
