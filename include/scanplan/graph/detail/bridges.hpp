// Internal: Tarjan's bridge finding by lowpoints, iterative (no recursion
// depth limit), skipping the parent edge by index so parallel edges work.
#pragma once

#include <algorithm>
#include <span>
#include <utility>
#include <vector>

namespace scanplan::graph::detail {

/// Indices of the bridges of the multigraph on nodes 0..n-1 (edges already
/// checked to be in range). Self-loops are never bridges. Sorted ascending.
inline std::vector<int> tarjan_bridges(int n, std::span<const std::pair<int, int>> edges) {
    std::vector<std::vector<std::pair<int, int>>> adj(static_cast<std::size_t>(n)); // (neighbour, edge)
    for (std::size_t k = 0; k < edges.size(); ++k) {
        const auto [u, v] = edges[k];
        if (u == v) continue;
        adj[u].emplace_back(v, static_cast<int>(k));
        adj[v].emplace_back(u, static_cast<int>(k));
    }
    std::vector<int> order(static_cast<std::size_t>(n), -1), low(static_cast<std::size_t>(n), 0);
    std::vector<int> result;
    struct frame {
        int node;
        int parent_edge;
        std::size_t next;
    };
    std::vector<frame> stack;
    int time = 0;
    for (int root = 0; root < n; ++root) {
        if (order[root] >= 0) continue;
        order[root] = low[root] = time++;
        stack.push_back({root, -1, 0});
        while (!stack.empty()) {
            frame& f = stack.back();
            if (f.next < adj[f.node].size()) {
                const auto [w, e] = adj[f.node][f.next++];
                if (e == f.parent_edge) continue;
                if (order[w] < 0) {
                    order[w] = low[w] = time++;
                    stack.push_back({w, e, 0});
                } else {
                    low[f.node] = std::min(low[f.node], order[w]);
                }
            } else {
                const frame done = f;
                stack.pop_back();
                if (!stack.empty()) {
                    const int parent = stack.back().node;
                    low[parent] = std::min(low[parent], low[done.node]);
                    if (low[done.node] > order[parent]) result.push_back(done.parent_edge);
                }
            }
        }
    }
    std::sort(result.begin(), result.end());
    return result;
}

} // namespace scanplan::graph::detail
