// Internal: builds Boost.Graph adjacency lists from scanplan's plain edge
// lists (undirected weighted graphs, flow networks), with index checks.
#pragma once

#include "../../core/error.hpp"

#include <boost/graph/adjacency_list.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

namespace scanplan::graph::detail {

/// Undirected multigraph with a double weight per edge (for Stoer-Wagner
/// and connected components).
using undirected_graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS, boost::no_property,
                                               boost::property<boost::edge_weight_t, double>>;

using flow_traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;

/// Capacities in fixed point (integers): Boost's push-relabel checks flow
/// conservation with exact equality, which doubles break by rounding.
struct flow_arc {
    std::int64_t capacity = 0;
    std::int64_t residual = 0;
    flow_traits::edge_descriptor reverse{};
};

/// The fixed-point scale for capacities summing to `total`: the sum maps to
/// 2^46, leaving room for excesses of many arcs in 64 bits.
inline double flow_scale(double total) { return 70368744177664.0 / std::max(total, 1e-300); }
inline std::int64_t to_fixed(double capacity, double scale) { return static_cast<std::int64_t>(std::llround(capacity * scale)); }
/// Directed flow network: every arc has a reverse arc of capacity 0.
using flow_graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property, flow_arc>;

inline std::string label(const char* what, long long value) {
    std::string s(what);
    s.append(" ").append(std::to_string(value));
    return s;
}

inline void check_node_count(int n, const char* where) {
    if (n < 0) throw invalid_argument("graph.node_count", std::string(where).append(": negative node count"));
}

inline void check_node(int n, int v, const char* where) {
    if (v < 0 || v >= n)
        throw invalid_argument("graph.node_index", std::string(where).append(": ").append(label("node", v))
                                                       .append(" outside 0..").append(std::to_string(n - 1)));
}

inline void check_weight(double w, const char* where) {
    if (!std::isfinite(w) || w < 0.0)
        throw invalid_argument("graph.edge_weight",
                               std::string(where).append(": edge weights must be finite and non-negative"));
}

} // namespace scanplan::graph::detail
