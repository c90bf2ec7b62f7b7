// Internal: shared pieces of the graph separators: node-set membership,
// delta(S) rows over edge columns, argument checks on edges and points.
#pragma once

#include "../../core/error.hpp"
#include "../../mip/cut.hpp"
#include "boost_graphs.hpp"

#include <algorithm>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::graph::detail {

/// 0/1 membership vector of S among nodes 0..n-1 (throws on a bad index).
inline std::vector<char> membership(int n, std::span<const int> S, const char* where) {
    std::vector<char> in(static_cast<std::size_t>(n), 0);
    for (int v : S) {
        check_node(n, v, where);
        in[v] = 1;
    }
    return in;
}

/// Checks node indices and rejects self-loops (they cross no cut and have no place in these models).
inline void check_edges(int n, std::span<const std::pair<int, int>> edges, const char* where) {
    check_node_count(n, where);
    for (const auto& [u, v] : edges) {
        check_node(n, u, where);
        check_node(n, v, where);
        if (u == v)
            throw invalid_argument("graph.self_loop", std::string(where).append(": self-loop at ").append(label("node", u)));
    }
}

/// Throws unless every column index fits a point of `size` values.
inline void check_point(std::size_t size, int max_column, const char* where) {
    if (max_column >= 0 && static_cast<std::size_t>(max_column) >= size)
        throw invalid_argument("graph.point_size", std::string(where).append(": the point has ")
                                                       .append(std::to_string(size))
                                                       .append(" values, the separator uses column ")
                                                       .append(std::to_string(max_column)));
}

/// Appends coef * z(delta(S)) to c: every edge with exactly one end in S.
template <class ColumnOf>
void append_delta(std::span<const std::pair<int, int>> edges, ColumnOf column_of, const std::vector<char>& in, double coef,
                  mip::cut& c) {
    for (std::size_t k = 0; k < edges.size(); ++k)
        if (in[edges[k].first] != in[edges[k].second]) {
            c.index.push_back(column_of(static_cast<int>(k)));
            c.value.push_back(coef);
        }
}

/// Sorted copy of a node set, duplicates removed.
inline std::vector<int> sorted_set(std::span<const int> S) {
    std::vector<int> s(S.begin(), S.end());
    std::sort(s.begin(), s.end());
    s.erase(std::unique(s.begin(), s.end()), s.end());
    return s;
}

} // namespace scanplan::graph::detail
