// Plain-data graph algorithms for the separators: connected components,
// global, s-t and vertex minimum cuts, bridges. Boost.Graph inside, std types outside.
#pragma once

#include "../core/error.hpp"
#include "../core/tolerances.hpp"
#include "detail/boost_graphs.hpp"
#include "detail/bridges.hpp"
#include "detail/max_flow.hpp"

#include <boost/graph/connected_components.hpp>
#include <boost/graph/one_bit_color_map.hpp>
#include <boost/graph/stoer_wagner_min_cut.hpp>

#include <algorithm>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace scanplan::graph {

/// An undirected edge {u, v} with weight (or capacity) w.
struct weighted_edge {
    int u;
    int v;
    double w;
};

/// A cut: its weight and one shore (node indices, ascending).
struct cut_side {
    double value;
    std::vector<int> side;
};

/// Connected components of the graph on nodes 0..n-1 with the edges whose
/// weight is > threshold. Every node is in exactly one component (isolated
/// nodes are singletons). Components are ordered by their smallest node and
/// each lists its nodes ascending.
inline std::vector<std::vector<int>> components(int n, std::span<const weighted_edge> edges, double threshold) {
    detail::check_node_count(n, "graph::components");
    detail::undirected_graph g(static_cast<std::size_t>(n));
    for (const weighted_edge& e : edges) {
        detail::check_node(n, e.u, "graph::components");
        detail::check_node(n, e.v, "graph::components");
        if (e.w > threshold && e.u != e.v) boost::add_edge(e.u, e.v, e.w, g);
    }
    std::vector<int> comp(static_cast<std::size_t>(n), -1);
    const int count = n == 0 ? 0 : boost::connected_components(g, comp.data());
    // Renumber by smallest node (boost numbers in discovery order, which is
    // the same for vecS, but the contract should not depend on it).
    std::vector<int> renumber(static_cast<std::size_t>(count), -1);
    std::vector<std::vector<int>> out;
    out.reserve(static_cast<std::size_t>(count));
    for (int v = 0; v < n; ++v) {
        int& r = renumber[comp[v]];
        if (r < 0) {
            r = static_cast<int>(out.size());
            out.emplace_back();
        }
        out[r].push_back(v);
    }
    return out;
}

/// Weight of the edges with exactly one end in the set marked by `in_side`.
inline double cut_weight(std::span<const weighted_edge> edges, const std::vector<char>& in_side) {
    double s = 0.0;
    for (const weighted_edge& e : edges)
        if (in_side[e.u] != in_side[e.v]) s += e.w;
    return s;
}

/// Exact global minimum cut (Stoer-Wagner) of the graph on nodes 0..n-1
/// (n >= 2, weights >= 0, parallel edges add up, self-loops are ignored).
/// `side` is the shore not containing node 0: non-empty and not all nodes.
/// A disconnected graph gives value 0 and the nodes outside node 0's component.
inline cut_side global_min_cut(int n, std::span<const weighted_edge> edges) {
    if (n < 2) throw invalid_argument("graph.min_cut_size", "graph::global_min_cut: needs at least two nodes");
    for (const weighted_edge& e : edges) {
        detail::check_node(n, e.u, "graph::global_min_cut");
        detail::check_node(n, e.v, "graph::global_min_cut");
        detail::check_weight(e.w, "graph::global_min_cut");
    }
    std::vector<char> in_side(static_cast<std::size_t>(n), 0);
    const auto comps = components(n, edges, -std::numeric_limits<double>::infinity());
    if (comps.size() > 1) {
        cut_side c{0.0, {}};
        for (std::size_t k = 1; k < comps.size(); ++k) c.side.insert(c.side.end(), comps[k].begin(), comps[k].end());
        std::sort(c.side.begin(), c.side.end());
        return c;
    }
    detail::undirected_graph g(static_cast<std::size_t>(n));
    for (const weighted_edge& e : edges)
        if (e.u != e.v) boost::add_edge(e.u, e.v, e.w, g);
    auto parity = boost::make_one_bit_color_map(static_cast<std::size_t>(n), boost::get(boost::vertex_index, g));
    boost::stoer_wagner_min_cut(g, boost::get(boost::edge_weight, g), boost::parity_map(parity));
    cut_side c{0.0, {}};
    const bool zero_parity = boost::get(parity, 0);
    for (int v = 0; v < n; ++v)
        if (boost::get(parity, static_cast<std::size_t>(v)) != zero_parity) {
            c.side.push_back(v);
            in_side[v] = 1;
        }
    c.value = cut_weight(edges, in_side); // the weight of the reported shore, exactly
    return c;
}

/// Minimum s-t cut of the undirected graph on nodes 0..n-1 (each edge a
/// capacity w >= 0 both ways) by push-relabel max-flow. `side` is the
/// shore containing s (the nodes reachable from s in the residual network;
/// residuals up to tol.zero times the total capacity count as saturated);
/// `value` is the weight of the edges leaving it, which equals the max flow.
inline cut_side min_st_cut(int n, std::span<const weighted_edge> edges, int s, int t, const tolerances& tol = {}) {
    detail::check_node(n, s, "graph::min_st_cut");
    detail::check_node(n, t, "graph::min_st_cut");
    if (s == t) throw invalid_argument("graph.min_cut_terminals", "graph::min_st_cut: s and t are the same node");
    detail::flow_network g(static_cast<std::size_t>(n));
    double total = 0.0;
    for (const weighted_edge& e : edges) {
        detail::check_node(n, e.u, "graph::min_st_cut");
        detail::check_node(n, e.v, "graph::min_st_cut");
        detail::check_weight(e.w, "graph::min_st_cut");
        if (e.u != e.v) total += e.w;
    }
    const double scale = detail::flow_scale(total);
    for (const weighted_edge& e : edges) {
        const std::int64_t cap = detail::to_fixed(e.w, scale);
        if (e.u == e.v || cap == 0) continue;
        g.add_arc(e.u, e.v, cap);
        g.add_arc(e.v, e.u, cap);
    }
    g.max_flow(s, t);
    const double saturated = tol.zero * std::max(1.0, total) * scale;
    std::vector<char> in_side = g.residual_shore(s, saturated);
    // t reached only after numerical trouble: still an s-t cut, weighed exactly below.
    if (in_side[static_cast<std::size_t>(t)]) in_side = g.residual_shore(s, saturated, t);
    cut_side c{cut_weight(edges, in_side), {}};
    for (int v = 0; v < n; ++v)
        if (in_side[v]) c.side.push_back(v);
    return c;
}

/// A minimum-weight vertex separator of s and t: the set C (not holding s
/// or t) of least weight(C) whose removal leaves no s-t path. Node v costs
/// weight[v] >= 0; s and t are never cut. Max-flow on the split graph
/// (v_in -> v_out with capacity weight[v], edges as infinite arcs both ways).
/// Adjacent s and t cannot be separated: value is infinity, nodes empty.
struct vertex_cut {
    double value;
    std::vector<int> nodes; ///< the separator, ascending
};

inline vertex_cut min_vertex_cut(int n, std::span<const std::pair<int, int>> edges, std::span<const double> weight,
                                 int s, int t, const tolerances& tol = {}) {
    detail::check_node(n, s, "graph::min_vertex_cut");
    detail::check_node(n, t, "graph::min_vertex_cut");
    if (s == t) throw invalid_argument("graph.min_cut_terminals", "graph::min_vertex_cut: s and t are the same node");
    if (static_cast<int>(weight.size()) != n)
        throw invalid_argument("graph.weights", "graph::min_vertex_cut: one weight per node expected");
    for (const auto& [u, v] : edges) {
        detail::check_node(n, u, "graph::min_vertex_cut");
        detail::check_node(n, v, "graph::min_vertex_cut");
        if ((u == s && v == t) || (u == t && v == s)) return {std::numeric_limits<double>::infinity(), {}};
    }
    detail::flow_network g(static_cast<std::size_t>(2 * n));
    double total = 0.0;
    for (int v = 0; v < n; ++v) {
        detail::check_weight(weight[v], "graph::min_vertex_cut");
        total += weight[v];
    }
    const double scale = detail::flow_scale(total + 1.0);
    const std::int64_t big = detail::to_fixed(total + 1.0, scale) + 1; // more than any separator
    for (int v = 0; v < n; ++v) g.add_arc(2 * v, 2 * v + 1, (v == s || v == t) ? big : detail::to_fixed(weight[v], scale));
    for (const auto& [u, v] : edges) {
        if (u == v) continue;
        g.add_arc(2 * u + 1, 2 * v, big);
        g.add_arc(2 * v + 1, 2 * u, big);
    }
    const int source = 2 * s + 1, sink = 2 * t;
    g.max_flow(source, sink);
    const std::vector<char> reached = g.residual_shore(source, tol.zero * std::max(1.0, total) * scale, sink);
    // The separator: nodes whose in-copy is reached and whose out-copy is not.
    vertex_cut c{0.0, {}};
    for (int v = 0; v < n; ++v)
        if (v != s && v != t && reached[2 * v] && !reached[2 * v + 1]) {
            c.nodes.push_back(v);
            c.value += weight[v];
        }
    return c;
}

/// Indices (ascending) of the bridges of the undirected multigraph on nodes
/// 0..n-1: the edges whose removal disconnects their component. A doubled
/// edge is not a bridge; self-loops never are.
inline std::vector<int> bridges(int n, std::span<const std::pair<int, int>> edges) {
    detail::check_node_count(n, "graph::bridges");
    for (const auto& [u, v] : edges) {
        detail::check_node(n, u, "graph::bridges");
        detail::check_node(n, v, "graph::bridges");
    }
    return detail::tarjan_bridges(n, edges);
}

} // namespace scanplan::graph
