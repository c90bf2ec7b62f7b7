// A greedy plan for the covering level: cover the rows, connect the chosen
// standpoints through the registrability graph, then drop the redundant ones.
#pragma once

#include "../../graph/algorithms.hpp"
#include "../../mip/heuristics.hpp"
#include "network_model.hpp"

#include <algorithm>
#include <memory>
#include <numeric>
#include <optional>
#include <span>
#include <vector>

namespace scanplan::scan::detail {

/// Greedy covering guided by weights (an LP solution, or all ones): picks
/// the node that covers the most uncovered rows (times 1 + weight, doubled
/// when it is registrable with a chosen node), joins the components of the
/// chosen network by shortest paths in the registrability graph, then drops
/// chosen nodes (lowest weight first) while coverage and connectivity hold.
/// Returns the chosen nodes ascending, or empty when it finds none.
/// Connectivity only (redundancy 1); callers check stronger properties.
inline std::vector<int> greedy_cover(const network_problem& np, std::span<const double> weight) {
    const int m = np.nodes;
    auto is_fixed = [&](int v) { return !np.fixed.empty() && np.fixed[v]; };
    auto is_banned = [&](int v) { return !np.banned.empty() && np.banned[v] && !is_fixed(v); };
    std::vector<std::vector<int>> rows_of(m), adj(m);
    for (std::size_t r = 0; r < np.rows.size(); ++r)
        for (int v : np.rows[r]) rows_of[v].push_back(static_cast<int>(r));
    for (auto [a, b] : np.registration) adj[a].push_back(b), adj[b].push_back(a);
    std::vector<int> cover(np.rows.size(), 0), gain(m, 0);
    std::vector<char> on(m, 0), near(m, 0);
    for (int v = 0; v < m; ++v) gain[v] = static_cast<int>(rows_of[v].size());
    int chosen_count = 0;
    auto choose = [&](int v) {
        if (on[v]) return;
        on[v] = 1;
        ++chosen_count;
        for (int w : adj[v]) near[w] = 1;
        for (int r : rows_of[v])
            if (cover[r]++ == 0)
                for (int w : np.rows[r]) --gain[w];
    };
    for (int v = 0; v < m; ++v)
        if (is_fixed(v)) choose(v);
    auto w_of = [&](int v) { return v < static_cast<int>(weight.size()) ? std::clamp(weight[v], 0.0, 1.0) : 1.0; };
    while (true) {
        int best = -1;
        double best_score = 0.0;
        for (int v = 0; v < m; ++v) {
            if (on[v] || is_banned(v) || gain[v] <= 0) continue;
            const double score = gain[v] * (1.0 + w_of(v)) * ((chosen_count == 0 || near[v]) ? 2.0 : 1.0);
            if (score > best_score) best_score = score, best = v;
        }
        if (best < 0) break;
        choose(best);
    }
    for (std::size_t r = 0; r < np.rows.size(); ++r)
        if (cover[r] == 0) return {}; // a row no allowed node covers
    // Join the components: shortest path (in nodes) from the first component to any other chosen node.
    auto component_of_first = [&]() {
        std::vector<char> seen(m, 0);
        int s = -1;
        for (int v = 0; v < m && s < 0; ++v)
            if (on[v]) s = v;
        if (s < 0) return seen;
        std::vector<int> q{s};
        seen[s] = 1;
        for (std::size_t h = 0; h < q.size(); ++h)
            for (int w : adj[q[h]])
                if (on[w] && !seen[w]) seen[w] = 1, q.push_back(w);
        return seen;
    };
    for (int round = 0; round < m; ++round) {
        const auto comp = component_of_first();
        int in_comp = 0;
        for (int v = 0; v < m; ++v) in_comp += comp[v];
        if (in_comp == chosen_count) break;
        std::vector<int> parent(m, -2), q;
        for (int v = 0; v < m; ++v)
            if (comp[v]) parent[v] = -1, q.push_back(v);
        int hit = -1;
        for (std::size_t h = 0; h < q.size() && hit < 0; ++h)
            for (int w : adj[q[h]]) {
                if (parent[w] != -2 || is_banned(w)) continue;
                parent[w] = q[h];
                if (on[w]) {
                    hit = w;
                    break;
                }
                q.push_back(w);
            }
        if (hit < 0) return {}; // the chosen nodes cannot be joined
        for (int v = parent[hit]; v >= 0 && !comp[v]; v = parent[v]) choose(v);
    }
    // Drop redundant nodes, lowest weight first.
    std::vector<int> order;
    for (int v = 0; v < m; ++v)
        if (on[v] && !is_fixed(v)) order.push_back(v);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return w_of(a) < w_of(b); });
    for (int v : order) {
        bool needed = false;
        for (int r : rows_of[v])
            if (cover[r] == 1) {
                needed = true;
                break;
            }
        if (needed) continue;
        on[v] = 0;
        --chosen_count;
        const auto comp = component_of_first();
        int in_comp = 0;
        for (int u = 0; u < m; ++u) in_comp += comp[u];
        if (in_comp != chosen_count) {
            on[v] = 1;
            ++chosen_count;
            continue;
        }
        for (int r : rows_of[v]) --cover[r];
    }
    std::vector<int> out;
    for (int v = 0; v < m; ++v)
        if (on[v]) out.push_back(v);
    return out;
}

/// A greedy plan whose registration network is after-pruning-k-edge-
/// connected (k = np.redundancy >= 2): greedy_cover, then while the network
/// with its pendant nodes pruned has a cut of fewer than k links (for k = 2
/// a bridge; else a minimum cut of the pruned network), add the candidate
/// registrable with both sides of it that has the most links to them (or
/// two registrable candidates, one per side), which adds a path across the
/// cut. Returns empty when it gets stuck.
inline std::vector<int> greedy_redundant_cover(const network_problem& np, std::span<const double> weight) {
    std::vector<int> chosen = greedy_cover(np, weight);
    if (chosen.empty()) return chosen;
    const int m = np.nodes, k = np.redundancy;
    auto is_fixed = [&](int v) { return !np.fixed.empty() && np.fixed[v]; };
    auto is_banned = [&](int v) { return !np.banned.empty() && np.banned[v] && !is_fixed(v); };
    std::vector<std::vector<int>> adj(m);
    for (auto [a, b] : np.registration) adj[a].push_back(b), adj[b].push_back(a);
    std::vector<char> on(m, 0);
    for (int v : chosen) on[v] = 1;
    // The two sides (membership over all nodes) of a cut of the pruned network with fewer than k links, if any.
    auto deficient_cut = [&]() -> std::optional<std::pair<std::vector<char>, std::vector<char>>> {
        std::vector<int> degree(m, 0);
        std::vector<std::pair<int, int>> induced, kept;
        for (auto [a, b] : np.registration)
            if (on[a] && on[b]) induced.emplace_back(a, b), ++degree[a], ++degree[b];
        for (auto [a, b] : induced)
            if (degree[a] >= 2 && degree[b] >= 2) kept.emplace_back(a, b);
        std::vector<char> A(m, 0), B(m, 0);
        if (k == 2) {
            const auto br = graph::bridges(m, kept);
            if (br.empty()) return std::nullopt;
            std::vector<graph::weighted_edge> rest;
            for (std::size_t e = 0; e < kept.size(); ++e)
                if (static_cast<int>(e) != br.front()) rest.push_back({kept[e].first, kept[e].second, 1.0});
            for (const auto& c : graph::components(m, rest, 0.5)) {
                if (std::binary_search(c.begin(), c.end(), kept[br.front()].first))
                    for (int v : c) A[v] = 1;
                if (std::binary_search(c.begin(), c.end(), kept[br.front()].second))
                    for (int v : c) B[v] = 1;
            }
            return std::pair{std::move(A), std::move(B)};
        }
        std::vector<int> core, local(m, -1);
        for (int v = 0; v < m; ++v)
            if (on[v] && degree[v] >= 2) local[v] = static_cast<int>(core.size()), core.push_back(v);
        if (core.size() < 2) return std::nullopt;
        std::vector<graph::weighted_edge> w;
        for (auto [a, b] : kept) w.push_back({local[a], local[b], 1.0});
        const graph::cut_side c = graph::global_min_cut(static_cast<int>(core.size()), w);
        if (c.value >= k - 0.5) return std::nullopt;
        for (int v : core) B[v] = 1;
        for (int i : c.side) A[core[i]] = 1, B[core[i]] = 0;
        return std::pair{std::move(A), std::move(B)};
    };
    auto links_to = [&](int w, const std::vector<char>& side) {
        return static_cast<int>(std::count_if(adj[w].begin(), adj[w].end(), [&](int u) { return side[u] != 0; }));
    };
    for (int round = 0;; ++round) {
        const auto cut = deficient_cut();
        if (!cut) break;
        if (round == m) return {}; // m repairs and still a deficient cut
        const auto& [A, B] = *cut;
        int pick = -1, pick_links = 0;
        for (int w = 0; w < m; ++w) {
            if (on[w] || is_banned(w)) continue;
            const int a = links_to(w, A), b = links_to(w, B);
            if (a > 0 && b > 0 && a + b > pick_links) pick = w, pick_links = a + b;
        }
        if (pick >= 0) {
            on[pick] = 1;
            continue;
        }
        int p1 = -1, p2 = -1;
        for (int w = 0; w < m && p1 < 0; ++w) {
            if (on[w] || is_banned(w) || !links_to(w, A)) continue;
            for (int u : adj[w])
                if (!on[u] && !is_banned(u) && links_to(u, B)) {
                    p1 = w, p2 = u;
                    break;
                }
        }
        if (p1 < 0) return {};
        on[p1] = on[p2] = 1;
    }
    std::vector<int> out;
    for (int v = 0; v < m; ++v)
        if (on[v]) out.push_back(v);
    return out;
}

/// greedy_cover as a branch-and-cut heuristic for the covering level of
/// the model whose network part is `nv` (node columns first, num_columns in
/// all): proposes the greedy plan of the node LP's x when it has fewer
/// nodes than the incumbent; runs on the first 50 calls and then every 20th.
inline mip::heuristic greedy_cover_heuristic(const network_problem& np, const network_vars& nv, int num_columns) {
    auto calls = std::make_shared<long>(0);
    return [np, nv, num_columns, calls](const mip::heuristic_context& ctx, std::vector<std::vector<double>>& out) {
        const long k = (*calls)++;
        if (k >= 50 && k % 20 != 0) return;
        const auto chosen = greedy_cover(np, ctx.lp_x.first(static_cast<std::size_t>(np.nodes)));
        if (chosen.empty()) return;
        int free_count = 0;
        for (int v : chosen) free_count += (np.fixed.empty() || !np.fixed[v]) ? 1 : 0;
        if (!(free_count < ctx.incumbent_value - 0.5)) return;
        std::vector<double> x(static_cast<std::size_t>(num_columns), 0.0);
        start_network(x, np, nv, chosen);
        out.push_back(std::move(x));
    };
}

} // namespace scanplan::scan::detail
