// The covering part that both levels of the planners share: a network problem (rows,
// registration, redundancy), its columns and rows, its separators, and a level's solve.
#pragma once

#include "../../core/limits.hpp"
#include "../../core/log.hpp"
#include "../../core/status.hpp"
#include "../../graph/bridge_separator.hpp"
#include "../../graph/connectivity_separator.hpp"
#include "../../model/model.hpp"
#include "../../model/solve.hpp"
#include "../../graph/induced_connectivity_separator.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <span>
#include <string>
#include <string_view>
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

/// Where the covering part lives in its model: the variable families,
/// indexed by node or by registration edge.
struct network_vars {
    std::vector<var> x; ///< per node: chosen
    std::vector<var> z; ///< per registration edge: both ends chosen (redundancy >= 2)
    std::vector<var> d; ///< per node: keeps degree >= 2 in the network (redundancy >= 3)
    std::vector<var> w; ///< paper: per node, the flow's sink
    std::vector<var> f; ///< paper: per registration edge e, the flows a -> b (2e) and b -> a (2e + 1)
};

/// prefix + a (+ "_" + b): a column or row name (built by append: no GCC 12 -Wrestrict noise).
inline std::string label(std::string_view prefix, const std::string& a, const std::string& b = {}) {
    std::string s(prefix);
    s.append(a);
    if (!b.empty()) s.append("_").append(b);
    return s;
}

/// The number of chosen free (not fixed) nodes, the cover level's objective.
inline linear_expr chosen_free_nodes(const network_problem& np, const network_vars& nv) {
    linear_expr e;
    for (int v = 0; v < np.nodes; ++v)
        if (np.fixed.empty() || !np.fixed[v]) e += nv.x[v];
    return e;
}

/// Adds the covering part to m: the x variables (fixed nodes at 1, banned
/// at 0), the coverage rows x(row) >= 1, the count row x(free) >= min_chosen,
/// for redundancy >= 2 the edge variables z with z <= x_a, z <= x_b,
/// z >= x_a + x_b - 1, for redundancy k >= 3 the core variables d_v (binary:
/// v has degree >= 2 in the network, so it stays after pruning) with
/// d_v <= x_v, 2 d_v <= z(delta(v)) and z(delta(v)) <= 1 + (deg v - 1) d_v,
/// and in the paper formulation the flow variables and rows of its eqs.
/// (5)-(8). Node variables come first (x_v is column v of a fresh model).
/// `row_names`: name the coverage and flow rows and the flow columns as
/// the exported model documents them (export_model.hpp).
inline network_vars add_network(model& md, const network_problem& np, bool row_names = false) {
    network_vars c;
    const int m = np.nodes;
    auto name = [&](std::string_view prefix, const std::string& a, const std::string& b = {}) {
        return row_names ? label(prefix, a, b) : std::string();
    };
    for (int v = 0; v < m; ++v) {
        const bool fixed = !np.fixed.empty() && np.fixed[v], banned = !np.banned.empty() && np.banned[v];
        c.x.push_back(md.add_integer(fixed ? 1.0 : 0.0, banned && !fixed ? 0.0 : 1.0, label("x", std::to_string(v))));
    }
    for (std::size_t r = 0; r < np.rows.size(); ++r)
        md.add_constraint(sum(np.rows[r], [&](int v) { return c.x[v]; }), 1.0, inf, name("cover", std::to_string(r)));
    if (np.min_chosen > 0) md.add_constraint(chosen_free_nodes(np, c), static_cast<double>(np.min_chosen), inf);
    if (np.redundancy >= 2)
        for (std::size_t e = 0; e < np.registration.size(); ++e) {
            const auto [a, b] = np.registration[e];
            const var z = md.add_integer(0.0, 1.0, label("z", std::to_string(e)));
            c.z.push_back(z);
            for (int end : {a, b}) md.add_constraint(z - c.x[end], -inf, 0.0);
            md.add_constraint(c.x[a] + c.x[b] - z, -inf, 1.0);
        }
    if (np.redundancy >= 3) { // binary z fix d: degree >= 2 forces d = 1, degree <= 1 forces d = 0
        std::vector<std::vector<var>> z_at(m);
        for (std::size_t e = 0; e < np.registration.size(); ++e) {
            z_at[np.registration[e].first].push_back(c.z[e]);
            z_at[np.registration[e].second].push_back(c.z[e]);
        }
        for (int v = 0; v < m; ++v) {
            const var d = md.add_integer(0.0, 1.0, label("d", std::to_string(v)));
            c.d.push_back(d);
            md.add_constraint(d - c.x[v], -inf, 0.0);                // d_v <= x_v
            md.add_constraint(sum(z_at[v]) - 2.0 * d, 0.0, inf);     // 2 d_v <= z(delta(v))
            const double deg = static_cast<double>(z_at[v].size());
            if (deg < 2) continue;
            md.add_constraint(sum(z_at[v]) - (deg - 1.0) * d, -inf, 1.0); // z(delta(v)) <= 1 + (deg - 1) d_v
        }
    }
    if (np.paper && m > 1) { // Shirabe's flow: (5) one sink, (6) w <= x, (7) outflow <= (|V|-1) x, (8) balance
        for (int v = 0; v < m; ++v) c.w.push_back(md.add_integer(0.0, 1.0, label("w", std::to_string(v))));
        std::vector<linear_expr> out(m), balance(m); // out - in - x + |V| w >= 0
        for (std::size_t e = 0; e < np.registration.size(); ++e) {
            const auto [a, b] = np.registration[e];
            for (auto [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
                const var f = md.add_continuous(0.0, inf, name("f", std::to_string(from), std::to_string(to)));
                c.f.push_back(f);
                out[from] += f;
                balance[from] += f;
                balance[to] -= f;
            }
        }
        md.add_constraint(sum(c.w), 1.0, 1.0, row_names ? "one_sink" : "");
        for (int v = 0; v < m; ++v) md.add_constraint(c.w[v] - c.x[v], -inf, 0.0, name("sink", std::to_string(v)));
        for (int v = 0; v < m; ++v) {
            md.add_constraint(std::move(out[v]) - static_cast<double>(m - 1) * c.x[v], -inf, 0.0,
                              name("regout", std::to_string(v)));
            md.add_constraint(std::move(balance[v]) - c.x[v] + static_cast<double>(m) * c.w[v], 0.0, inf,
                              name("regbal", std::to_string(v)));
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
    network_separators(const network_problem& np, const network_vars& c) {
        if (!np.paper) {
            // The node columns are 0..m-1 in every model here; induced_connectivity needs that.
            for (int v = 0; v < np.nodes; ++v)
                if (c.x[v].index() != v) throw invalid_argument("scan.internal", "node columns must come first");
            connected_.emplace(np.nodes, np.registration);
        }
        if (np.redundancy == 2) bridges_.emplace(np.nodes, np.registration, columns_of(c.z));
        if (np.redundancy >= 3) core_.emplace(np.nodes, np.registration, columns_of(c.d), columns_of(c.z), np.redundancy);
    }
    network_separators(const network_separators&) = delete;
    network_separators& operator=(const network_separators&) = delete;

    void attach(solve_options& o) {
        if (connected_) o.add_separator(*connected_);
        if (bridges_) o.add_separator(*bridges_);
        if (core_) o.add_separator(*core_);
    }

    /// Every separator's cuts at the fractional point x, for a relaxation
    /// solved outside branch-and-cut (count_fixing's cut loop).
    void separate(std::span<const double> x, mip::cut_sink& sink) {
        const mip::separation_point p{x, false, 0};
        if (connected_) connected_->separate(p, sink);
        if (bridges_) bridges_->separate(p, sink);
        if (core_) core_->separate(p, sink);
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
    double root_bound = 0.0; ///< the LP bound after the root's cut loop (0: none)
    long long nodes = 0;
};

inline std::vector<int> chosen_nodes(const solution& s, const network_vars& c) {
    std::vector<int> out;
    for (std::size_t v = 0; v < c.x.size(); ++v)
        if (s.value(c.x[v]) > 0.5) out.push_back(static_cast<int>(v));
    return out;
}

/// What every level reports of its solve: status, nodes, bound, gap and,
/// with a solution, its value and chosen nodes.
inline level_result level_result_of(const solution& s, const network_vars& c) {
    level_result r;
    r.status = s.status();
    r.nodes = s.nodes();
    r.bound = std::isfinite(s.bound()) ? s.bound() : 0.0;
    r.gap = s.gap();
    r.root_bound = std::isfinite(s.root_bound()) ? s.root_bound() : 0.0;
    if (s.has_values()) {
        r.has_solution = true;
        r.objective = s.objective_value();
        r.chosen = chosen_nodes(s, c);
    }
    return r;
}

/// Values of the covering part for the chosen nodes, written into a point
/// over the model's columns (a MIP start or a heuristic's proposal); the
/// other values are left as they are.
inline void start_network(std::vector<double>& start, const network_problem& np, const network_vars& c,
                          const std::vector<int>& chosen) {
    auto at = [&](var v) -> double& { return start[static_cast<std::size_t>(v.index())]; };
    std::vector<char> on(np.nodes, 0);
    for (int v : chosen) on[v] = 1, at(c.x[v]) = 1.0;
    std::vector<int> degree(np.nodes, 0);
    for (std::size_t e = 0; e < c.z.size(); ++e)
        if (on[np.registration[e].first] && on[np.registration[e].second]) {
            at(c.z[e]) = 1.0;
            ++degree[np.registration[e].first];
            ++degree[np.registration[e].second];
        }
    for (std::size_t v = 0; v < c.d.size(); ++v) at(c.d[v]) = degree[v] >= 2 ? 1.0 : 0.0;
    if (c.w.empty() || chosen.empty()) return;
    // Flow: a spanning tree of the chosen network towards the sink chosen[0].
    const int m = np.nodes;
    at(c.w[chosen[0]]) = 1.0;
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
    for (auto it = order.rbegin(); it != order.rend(); ++it) {
        const int v = *it;
        subtree[v] += 1.0;
        if (parent[v] < 0) continue;
        const int e = parent_edge[v];
        const bool forward = np.registration[e].first == v; // flow v -> parent
        at(c.f[2 * e + (forward ? 0 : 1)]) = subtree[v];
        subtree[parent[v]] += subtree[v];
    }
}

/// Options of one level's solve.
struct level_options {
    limits lim{};
    logger log{};
    unsigned seed = 0;
    bool zero_half_cuts = false; ///< the cover level's mip_options::zero_half_cuts (plan_options::zero_half_cuts)
};

inline solve_options solve_options_for(const level_options& o) {
    solve_options so;
    so.mip.lim = o.lim;
    so.mip.log = o.log;
    if (o.seed) so.mip.seed = o.seed;
    return so;
}

} // namespace scanplan::scan::detail
