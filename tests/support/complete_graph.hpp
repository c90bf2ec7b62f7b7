// Edges of the complete graph K_n for the separator tests: the list in index order, the index
// of {u, v} in it, a cycle's weight added onto a point x over those edges, random tours.
#pragma once

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <utility>
#include <vector>

namespace scanplan::test {

/// Every edge {i, j}, i < j, of K_n, ordered by i then j.
inline std::vector<std::pair<int, int>> all_edges(int n) {
    std::vector<std::pair<int, int>> e;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) e.emplace_back(i, j);
    return e;
}

/// The position of edge {u, v} in all_edges(n).
inline int index_of(int n, int u, int v) {
    if (u > v) std::swap(u, v);
    return u * n - u * (u + 1) / 2 + (v - u - 1);
}

/// Adds w on the edges of the cycle through the nodes in `order` (closing back to the first).
inline void add_cycle(int n, const std::vector<int>& order, double w, std::vector<double>& x) {
    for (std::size_t k = 0; k < order.size(); ++k) x[index_of(n, order[k], order[(k + 1) % order.size()])] += w;
}

/// The nodes 0..n-1 in a random order (a random tour of K_n).
template <class Rng>
std::vector<int> random_order(int n, Rng& rng) {
    std::vector<int> perm(static_cast<std::size_t>(n));
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    return perm;
}

} // namespace scanplan::test
