// solve_plan: the scan-planning models over a scene's geometry. TwoStep: the
// fewest standpoints with a registrable network, then the shortest tour over them.
#pragma once

#include "../core/limits.hpp"
#include "../core/log.hpp"
#include "../core/status.hpp"
#include "../geometry/scene_geometry.hpp"
#include "../graph/bridge_separator.hpp"
#include "../graph/connectivity_separator.hpp"
#include "../graph/tsp.hpp"
#include "../lp/lp_problem.hpp"
#include "../mip/branch_and_cut.hpp"
#include "detail/induced_connectivity.hpp"
#include "plan.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::scan {

struct plan_options {
    std::string method = "twostep";     ///< twostep or onestep (localsearch, ls+onestep: not yet)
    std::string formulation = "default"; ///< default or paper (not yet distinguished for twostep)
    int redundancy = 1;                  ///< 1 connected, 2 after-pruning-2-edge-connected
    bool closed_tour = true;
    limits lim{};
    logger log{};
    unsigned seed = 0;
};

namespace detail {

/// Coverage rows after preprocessing: identical rows merged, rows implied by
/// a row whose observers are a subset dropped.
inline std::vector<std::vector<int>> reduced_coverage(const geometry::scene_geometry& g) {
    std::vector<std::vector<int>> rows;
    for (const auto& s : g.segments) rows.push_back(s.observers); // observers are sorted
    for (const auto& f : g.floor_faces) rows.push_back(f.observers);
    for (auto& r : rows) {
        std::sort(r.begin(), r.end());
        r.erase(std::unique(r.begin(), r.end()), r.end());
    }
    std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
        return a.size() != b.size() ? a.size() < b.size() : a < b;
    });
    rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
    std::vector<std::vector<int>> kept;
    for (const auto& r : rows) {
        bool dominated = false; // some kept (smaller) row is a subset of r: r is implied
        for (const auto& k : kept)
            if (k.size() <= r.size() && std::includes(r.begin(), r.end(), k.begin(), k.end())) {
                dominated = true;
                break;
            }
        if (!dominated) kept.push_back(r);
    }
    return kept;
}

} // namespace detail

/// TwoStep. Level 1: min sum x_p s.t. every coverage row is met, the fixed
/// standpoints are chosen, and the chosen standpoints induce a connected
/// registrability subgraph (vertex-cut lazy constraints); with redundancy 2
/// also edge variables z (z_pq = x_p x_q linearized) and the paper's bridge
/// cuts (eq. 15) so the network is after-pruning-2-edge-connected. Level 2:
/// the exact shortest closed (or open) tour over the chosen standpoints with
/// geodesic distances.
inline plan solve_two_step(const geometry::scene_geometry& g, const plan_options& opt) {
    deadline clock(opt.lim);
    plan out;
    out.method = "twostep";
    out.closed_tour = opt.closed_tour;
    out.redundancy = opt.redundancy;
    const int n = static_cast<int>(g.candidates.size());
    if (opt.redundancy < 1 || opt.redundancy > 2)
        throw invalid_argument("scan.redundancy", "redundancy " + std::to_string(opt.redundancy) +
                                                      " is not supported (1 or 2)");
    if (n == 0) {
        out.status = termination::infeasible;
        out.reason = "the scene has no candidate standpoints";
        return out;
    }
    const auto rows = detail::reduced_coverage(g);
    std::vector<std::pair<int, int>> edges;
    for (const auto& e : g.registrability) edges.emplace_back(std::min(e.p, e.q), std::max(e.p, e.q));

    lp::lp_problem p;
    for (int v = 0; v < n; ++v)
        p.add_column(1.0, 0.0, 1.0, {}, {}, std::string("x").append(std::to_string(v)), lp::var_kind::integer);
    for (int f : g.fixed) p.col_lower[f] = 1.0;
    std::vector<lp::triplet> t;
    for (const auto& r : rows) {
        const int i = static_cast<int>(p.row_lower.size());
        p.row_lower.push_back(1.0);
        p.row_upper.push_back(lp::inf);
        for (int v : r) t.push_back({i, v, 1.0});
    }
    std::vector<int> edge_cols;
    if (opt.redundancy == 2) { // z_e with z <= x_p, z <= x_q, z >= x_p + x_q - 1
        for (std::size_t e = 0; e < edges.size(); ++e) {
            edge_cols.push_back(static_cast<int>(p.cost.size()));
            p.cost.push_back(0.0);
            p.col_lower.push_back(0.0);
            p.col_upper.push_back(1.0);
            p.col_kind.push_back(lp::var_kind::integer);
            p.col_names.push_back(std::string("z").append(std::to_string(e)));
        }
        for (std::size_t e = 0; e < edges.size(); ++e) {
            const auto [a, b] = edges[e];
            const int z = edge_cols[e];
            for (int end : {a, b}) {
                const int i = static_cast<int>(p.row_lower.size());
                p.row_lower.push_back(-lp::inf);
                p.row_upper.push_back(0.0);
                t.push_back({i, z, 1.0});
                t.push_back({i, end, -1.0});
            }
            const int i = static_cast<int>(p.row_lower.size());
            p.row_lower.push_back(-lp::inf);
            p.row_upper.push_back(1.0);
            t.push_back({i, a, 1.0});
            t.push_back({i, b, 1.0});
            t.push_back({i, z, -1.0});
        }
    }
    p.row_names.assign(p.row_lower.size(), {});
    p.matrix = lp::csc_matrix::from_triplets(static_cast<int>(p.row_lower.size()), static_cast<int>(p.cost.size()), t);

    mip::mip_options mo;
    mo.lim = opt.lim;
    mo.log = opt.log;
    mo.seed = opt.seed ? opt.seed : mo.seed;
    mip::branch_and_cut<> bc(p, mo);
    detail::induced_connectivity connected(n, edges);
    bc.add_separator(connected);
    std::optional<graph::bridge_separator> bridges;
    if (opt.redundancy == 2) bc.add_separator(bridges.emplace(n, edges, edge_cols));
    const termination t1 = bc.solve();
    out.nodes += bc.statistics().nodes;
    out.bound_standpoints = std::isfinite(bc.bound()) ? bc.bound() : 0.0;
    if (!bc.has_solution()) {
        out.status = t1;
        if (t1 == termination::infeasible)
            out.reason = "no set of candidates covers every coverable wall with a connected" +
                         std::string(opt.redundancy == 2 ? ", after-pruning-2-edge-connected" : "") +
                         " registration network";
        out.time_s = clock.elapsed_s();
        return out;
    }
    const auto& x = bc.solution();
    std::vector<int> chosen;
    for (int v = 0; v < n; ++v)
        if (x[v] > 0.5) chosen.push_back(v);
    out.gap = bc.gap();
    // Registration network: every registrability edge between chosen standpoints.
    std::vector<char> on(n, 0);
    for (int v : chosen) on[v] = 1;
    for (const auto& e : g.registrability)
        if (on[e.p] && on[e.q])
            out.registration.push_back({std::min(e.p, e.q), std::max(e.p, e.q), e.wall_overlap, e.floor_overlap});

    // Level 2: exact tour over the chosen standpoints (a dummy city at distance 0 opens it).
    const int k = static_cast<int>(chosen.size());
    const bool open = !opt.closed_tour;
    const int cities = k + (open ? 1 : 0);
    auto d = [&](int i, int j) -> double {
        if (i == j) return 0.0;
        if (open && (i == k || j == k)) return 0.0;
        return g.routes(chosen[i], chosen[j]);
    };
    for (int i = 0; i < k; ++i)
        for (int j = i + 1; j < k; ++j)
            if (!(d(i, j) < geometry::geodesic_routes::unreachable)) {
                out.status = termination::infeasible;
                out.standpoints.clear();
                out.reason = "standpoints " + std::to_string(chosen[i]) + " and " + std::to_string(chosen[j]) +
                             " cannot be reached from each other inside the routable region";
                out.time_s = clock.elapsed_s();
                return out;
            }
    graph::tsp_options to;
    to.lim = opt.lim;
    to.lim.time_limit_s = std::max(0.0, opt.lim.time_limit_s - clock.elapsed_s());
    to.log = opt.log;
    const graph::tsp_result r = graph::solve_tsp(cities, d, to);
    out.nodes += r.nodes;
    std::vector<int> order = r.tour;
    if (open) { // rotate so the dummy is last, then drop it
        const auto it = std::find(order.begin(), order.end(), k);
        std::rotate(order.begin(), it + 1, order.end());
        order.pop_back();
    }
    for (int c : order) out.standpoints.push_back(chosen[c]);
    out.tour_length = 0.0;
    for (std::size_t s = 0; s + 1 < out.standpoints.size(); ++s)
        out.tour_length += g.routes(out.standpoints[s], out.standpoints[s + 1]);
    if (opt.closed_tour && out.standpoints.size() > 1)
        out.tour_length += g.routes(out.standpoints.back(), out.standpoints.front());
    out.bound_tour_length = r.bound;
    out.status = (t1 == termination::optimal && r.status == termination::optimal) ? termination::optimal
                 : is_limit(t1) ? t1 : r.status;
    out.optimal = out.status == termination::optimal;
    out.time_s = clock.elapsed_s();
    return out;
}

/// OneStep (the paper's hierarchical model). Level 1 is TwoStep's (its plan
/// is also the MIP start, so OneStep is never worse than TwoStep); level 2
/// minimizes the geodesic tour over tour-edge variables y_pq in {0, 1, 2}
/// for every reachable pair of candidates, with degree rows y(delta(p)) =
/// 2 x_p, the standpoint count held at its optimum, and generalized subtour
/// cuts y(delta(S)) >= 2 (x_i + x_j - 1) by max-flow; an open tour gets a
/// depot at distance 0 from every candidate. All pairs enter the LP, so the
/// model is limited to max_onestep_candidates candidates for now.
inline plan solve_one_step(const geometry::scene_geometry& g, const plan_options& opt) {
    constexpr int max_onestep_candidates = 250;
    deadline clock(opt.lim);
    const int n = static_cast<int>(g.candidates.size());
    if (n > max_onestep_candidates)
        throw invalid_argument("scan.too_large", "onestep puts every candidate pair in the LP and is limited to " +
                                                     std::to_string(max_onestep_candidates) + " candidates for now; this scene has " +
                                                     std::to_string(n) + " (use --method twostep or a coarser --grid-size)");
    plan two = solve_two_step(g, opt);
    two.method = "onestep";
    if (two.standpoints.size() <= 1 || two.status == termination::infeasible) return two;
    if (!(two.bound_standpoints >= static_cast<double>(two.standpoints.size()) - 0.5)) {
        two.optimal = false; // level 1 unproven: level 2 cannot be exact
        return two;
    }
    const int z1 = static_cast<int>(two.standpoints.size());
    const bool open = !opt.closed_tour;
    const int depot = open ? n : -1;
    const int tour_nodes = n + (open ? 1 : 0);

    // Level-1 columns and rows, then the depot column and the tour edges.
    const auto rows = detail::reduced_coverage(g);
    lp::lp_problem p;
    for (int v = 0; v < n; ++v) p.add_column(0.0, 0.0, 1.0, {}, {}, std::string("x").append(std::to_string(v)), lp::var_kind::integer);
    for (int f : g.fixed) p.col_lower[f] = 1.0;
    std::vector<lp::triplet> t;
    auto add_row = [&](double lo, double up) {
        p.row_lower.push_back(lo);
        p.row_upper.push_back(up);
        return static_cast<int>(p.row_lower.size()) - 1;
    };
    for (const auto& r : rows) {
        const int i = add_row(1.0, lp::inf);
        for (int v : r) t.push_back({i, v, 1.0});
    }
    { // the standpoint count stays at its optimum
        const int i = add_row(-lp::inf, static_cast<double>(z1));
        for (int v = 0; v < n; ++v) t.push_back({i, v, 1.0});
    }
    std::vector<std::pair<int, int>> reg;
    for (const auto& e : g.registrability) reg.emplace_back(std::min(e.p, e.q), std::max(e.p, e.q));
    std::vector<int> reg_cols;
    if (opt.redundancy == 2)
        for (std::size_t e = 0; e < reg.size(); ++e) {
            const auto [a, b] = reg[e];
            const int z = p.add_column(0.0, 0.0, 1.0, {}, {}, std::string("z").append(std::to_string(e)), lp::var_kind::integer);
            reg_cols.push_back(z);
            for (int end : {a, b}) {
                const int i = add_row(-lp::inf, 0.0);
                t.push_back({i, z, 1.0});
                t.push_back({i, end, -1.0});
            }
            const int i = add_row(-lp::inf, 1.0);
            t.push_back({i, a, 1.0});
            t.push_back({i, b, 1.0});
            t.push_back({i, z, -1.0});
        }
    std::vector<int> node_cols(n);
    for (int v = 0; v < n; ++v) node_cols[v] = v;
    if (open) node_cols.push_back(p.add_column(0.0, 1.0, 1.0, {}, {}, "depot", lp::var_kind::integer));
    std::vector<std::pair<int, int>> tour_edges;
    std::vector<int> tour_cols;
    for (int a = 0; a < tour_nodes; ++a)
        for (int b = a + 1; b < tour_nodes; ++b) {
            const double c = (a == depot || b == depot) ? 0.0 : g.routes(a, b);
            if (!(c < geometry::geodesic_routes::unreachable)) continue;
            tour_edges.emplace_back(a, b);
            tour_cols.push_back(p.add_column(c, 0.0, 2.0, {}, {}, {}, lp::var_kind::integer));
        }
    std::vector<int> degree_row(tour_nodes);
    for (int v = 0; v < tour_nodes; ++v) {
        degree_row[v] = add_row(0.0, 0.0);
        t.push_back({degree_row[v], node_cols[v], -2.0});
    }
    for (std::size_t e = 0; e < tour_edges.size(); ++e) {
        t.push_back({degree_row[tour_edges[e].first], tour_cols[e], 1.0});
        t.push_back({degree_row[tour_edges[e].second], tour_cols[e], 1.0});
    }
    p.row_names.assign(p.row_lower.size(), {});
    p.matrix = lp::csc_matrix::from_triplets(static_cast<int>(p.row_lower.size()), static_cast<int>(p.cost.size()), t);

    mip::mip_options mo;
    mo.lim = opt.lim;
    mo.lim.time_limit_s = std::max(0.0, opt.lim.time_limit_s - clock.elapsed_s());
    mo.log = opt.log;
    mo.seed = opt.seed ? opt.seed : mo.seed;
    mip::branch_and_cut<> bc(p, mo);
    detail::induced_connectivity connected(n, reg);
    bc.add_separator(connected);
    std::optional<graph::bridge_separator> bridges;
    if (opt.redundancy == 2) bc.add_separator(bridges.emplace(n, reg, reg_cols));
    graph::connectivity_separator tour(tour_nodes, tour_edges, node_cols, tour_cols, 2);
    bc.add_separator(tour);
    { // MIP start: the TwoStep plan
        std::vector<double> start(p.cost.size(), 0.0);
        std::vector<char> on(n, 0);
        for (int v : two.standpoints) start[v] = 1.0, on[v] = 1;
        for (std::size_t e = 0; e < reg_cols.size(); ++e)
            if (on[reg[e].first] && on[reg[e].second]) start[reg_cols[e]] = 1.0;
        if (open) start[node_cols[n]] = 1.0;
        std::vector<int> cyc = two.standpoints;
        if (open) cyc.push_back(depot);
        std::map<std::pair<int, int>, int> col_of;
        for (std::size_t e = 0; e < tour_edges.size(); ++e) col_of[tour_edges[e]] = tour_cols[e];
        for (std::size_t s = 0; s < cyc.size(); ++s) {
            const int a = cyc[s], b = cyc[(s + 1) % cyc.size()];
            const auto it = col_of.find({std::min(a, b), std::max(a, b)});
            if (it != col_of.end()) start[it->second] += 1.0;
        }
        bc.add_start(start);
    }
    const termination t2 = bc.solve();
    plan out = two;
    out.nodes += bc.statistics().nodes;
    out.bound_tour_length = std::isfinite(bc.bound()) ? bc.bound() : two.bound_tour_length;
    if (bc.has_solution()) {
        const auto& x = bc.solution();
        // Walk the tour (a multigraph: y = 2 is a two-standpoint tour).
        std::vector<std::vector<int>> adj(tour_nodes);
        for (std::size_t e = 0; e < tour_edges.size(); ++e)
            for (int k = 0; k < static_cast<int>(std::lround(x[tour_cols[e]])); ++k) {
                adj[tour_edges[e].first].push_back(tour_edges[e].second);
                adj[tour_edges[e].second].push_back(tour_edges[e].first);
            }
        int start_node = open ? depot : -1;
        for (int v = 0; v < n && start_node < 0; ++v)
            if (x[v] > 0.5) start_node = v;
        std::vector<int> order{start_node};
        int prev = -1, cur = start_node;
        while (true) {
            int next = -1;
            for (int w : adj[cur])
                if (w != prev || (adj[cur].size() == 2 && adj[cur][0] == adj[cur][1])) {
                    next = w;
                    break;
                }
            if (next < 0 || next == start_node) break;
            order.push_back(next);
            prev = cur;
            cur = next;
            if (order.size() > static_cast<std::size_t>(tour_nodes)) break;
        }
        if (open) order.erase(order.begin());
        out.standpoints = order;
        out.tour_length = 0.0;
        for (std::size_t s = 0; s + 1 < order.size(); ++s) out.tour_length += g.routes(order[s], order[s + 1]);
        if (opt.closed_tour && order.size() > 1) out.tour_length += g.routes(order.back(), order.front());
        std::vector<char> on(n, 0);
        for (int v : order) on[v] = 1;
        out.registration.clear();
        for (const auto& e : g.registrability)
            if (on[e.p] && on[e.q])
                out.registration.push_back({std::min(e.p, e.q), std::max(e.p, e.q), e.wall_overlap, e.floor_overlap});
    }
    out.status = t2;
    out.optimal = t2 == termination::optimal;
    out.gap = bc.gap();
    out.time_s = clock.elapsed_s();
    return out;
}

/// Dispatches on opt.method: twostep and onestep; localsearch and
/// ls+onestep throw invalid_argument("scan.method_unavailable") rather than
/// plan something else.
inline plan solve_plan(const geometry::scene_geometry& g, const plan_options& opt) {
    if (opt.method == "twostep") return solve_two_step(g, opt);
    if (opt.method == "onestep") return solve_one_step(g, opt);
    if (opt.method == "localsearch" || opt.method == "ls+onestep")
        throw invalid_argument("scan.method_unavailable",
                               "method '" + opt.method + "' is not implemented yet; use --method onestep or twostep");
    throw invalid_argument("scan.method", "unknown method '" + opt.method +
                                              "' (onestep, twostep, localsearch, ls+onestep)");
}

} // namespace scanplan::scan
