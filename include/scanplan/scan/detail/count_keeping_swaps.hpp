// TwoStep's tie-break among plans of the fewest standpoints: one-for-one swaps of a standpoint
// for a candidate that keep every row covered and the network as asked, while the route gets shorter.
#pragma once

#include "../../core/limits.hpp"
#include "../../graph/algorithms.hpp"
#include "../../graph/tour_heuristics.hpp"
#include "network_model.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

namespace scanplan::scan::detail {

/// Is the set `on` (membership over np's nodes) a network of np's kind:
/// every row has a chosen node, fixed nodes are chosen, banned ones are not,
/// the chosen nodes' registration network is connected and, for redundancy
/// k >= 2, its nodes of degree >= 2 induce a k-edge-connected graph (or are
/// at most one). `adj` is the registration graph's adjacency over all nodes.
inline bool is_network_plan(const network_problem& np, const std::vector<std::vector<int>>& adj,
                            const std::vector<char>& on) {
    const int m = np.nodes;
    for (int v = 0; v < m; ++v) {
        if (!np.fixed.empty() && np.fixed[v] && !on[v]) return false;
        if (!np.banned.empty() && np.banned[v] && on[v] && (np.fixed.empty() || !np.fixed[v])) return false;
    }
    for (const auto& row : np.rows)
        if (std::none_of(row.begin(), row.end(), [&](int v) { return on[v] != 0; })) return false;
    std::vector<int> chosen;
    for (int v = 0; v < m; ++v)
        if (on[v]) chosen.push_back(v);
    if (chosen.empty()) return false;
    std::vector<char> seen(static_cast<std::size_t>(m), 0);
    std::vector<int> queue{chosen.front()};
    seen[chosen.front()] = 1;
    for (std::size_t h = 0; h < queue.size(); ++h)
        for (int u : adj[queue[h]])
            if (on[u] && !seen[u]) seen[u] = 1, queue.push_back(u);
    if (queue.size() != chosen.size()) return false;
    if (np.redundancy < 2) return true;
    std::vector<int> degree(static_cast<std::size_t>(m), 0), local(static_cast<std::size_t>(m), -1);
    for (int v : chosen)
        for (int u : adj[v]) degree[v] += on[u] ? 1 : 0;
    int core = 0;
    for (int v : chosen)
        if (degree[v] >= 2) local[v] = core++;
    if (core <= 1) return true;
    std::vector<graph::weighted_edge> links;
    for (auto [a, b] : np.registration)
        if (local[a] >= 0 && local[b] >= 0) links.push_back({local[a], local[b], 1.0});
    return graph::global_min_cut(core, links).value >= np.redundancy - 0.5;
}

/// A plan of as many standpoints with a route no longer: from `route` (the
/// chosen nodes in route order, a plan of np), repeatedly swaps one free
/// chosen node p for an unchosen node q when coverage and the network stay
/// as np asks (is_network_plan) and the route with p taken out and q put in
/// its cheapest place, then improved by 2-opt and Or-opt, is shorter; the
/// best such q for each p in turn, until a pass over the route changes
/// nothing or the time is up. dist(a, b) is the travel between nodes (an
/// open route is a closed one through a depot at distance 0 from all).
/// Returns the new route (the given one when no swap helps).
inline std::vector<int> shorter_route_by_swaps(const network_problem& np, std::vector<int> route, bool closed,
                                               const std::function<double(int, int)>& dist, const limits& lim) {
    const int m = np.nodes;
    if (route.size() < 2) return route;
    std::vector<std::vector<int>> adj(static_cast<std::size_t>(m)), rows_of(static_cast<std::size_t>(m));
    for (auto [a, b] : np.registration) adj[a].push_back(b), adj[b].push_back(a);
    for (std::size_t r = 0; r < np.rows.size(); ++r)
        for (int v : np.rows[r]) rows_of[v].push_back(static_cast<int>(r));
    std::vector<char> on(static_cast<std::size_t>(m), 0);
    for (int v : route) on[v] = 1;
    std::vector<int> cover(np.rows.size(), 0);
    for (int v : route)
        for (int r : rows_of[v]) ++cover[r];
    constexpr int depot = -1;
    auto d = [&](int a, int b) { return a == depot || b == depot ? 0.0 : dist(a, b); };
    std::vector<int> seq = route; // the route as a closed sequence (with the depot for an open one)
    if (!closed) seq.push_back(depot);
    auto length = [&](const std::vector<int>& s) {
        double t = 0.0;
        for (std::size_t i = 0; i < s.size(); ++i) t += d(s[i], s[(i + 1) % s.size()]);
        return t;
    };
    auto polish = [&](std::vector<int>& s) { // 2-opt and Or-opt over the sequence
        std::vector<int> perm(s.size());
        for (std::size_t i = 0; i < s.size(); ++i) perm[i] = static_cast<int>(i);
        graph::improve_tour(perm, [&](int i, int j) { return d(s[i], s[j]); });
        std::vector<int> out;
        for (int i : perm) out.push_back(s[i]);
        s = std::move(out);
    };
    double best = length(seq);
    if (!std::isfinite(best)) return route;
    auto is_fixed = [&](int v) { return !np.fixed.empty() && np.fixed[v]; };
    auto is_banned = [&](int v) { return !np.banned.empty() && np.banned[v] && !is_fixed(v); };
    std::vector<int> hits(static_cast<std::size_t>(m), 0);
    for (bool changed = true; changed && !lim.time.exhausted();) {
        changed = false;
        for (std::size_t pos = 0; pos < seq.size() && !lim.time.exhausted(); ++pos) {
            const int p = seq[pos];
            if (p == depot || is_fixed(p)) continue;
            // The rows only p covers: q must be in every one of them.
            std::vector<int> alone;
            for (int r : rows_of[p])
                if (cover[r] == 1) alone.push_back(r);
            std::fill(hits.begin(), hits.end(), 0);
            for (int r : alone)
                for (int v : np.rows[r]) ++hits[v];
            std::vector<int> rest; // the sequence without p
            for (std::size_t i = 0; i < seq.size(); ++i)
                if (i != pos) rest.push_back(seq[i]);
            const double without = length(rest);
            // Candidates q by the length of rest with q in its cheapest place, shortest first.
            std::vector<std::pair<double, std::pair<int, int>>> moves; // (length, (q, insert after))
            for (int q = 0; q < m; ++q) {
                if (on[q] || is_banned(q) || hits[q] != static_cast<int>(alone.size())) continue;
                if (std::none_of(adj[q].begin(), adj[q].end(), [&](int u) { return on[u] && u != p; })) continue;
                double cheapest = std::numeric_limits<double>::infinity();
                int after = -1;
                for (std::size_t i = 0; i < rest.size(); ++i) {
                    const int a = rest[i], b = rest[(i + 1) % rest.size()];
                    const double c = d(a, q) + d(q, b) - d(a, b);
                    if (c < cheapest) cheapest = c, after = static_cast<int>(i);
                }
                const double len = without + cheapest;
                if (after >= 0 && std::isfinite(len) && len < best - 1e-9 * std::max(1.0, best))
                    moves.push_back({len, {q, after}});
            }
            std::sort(moves.begin(), moves.end());
            for (const auto& [len, move] : moves) {
                const auto [q, after] = move;
                on[p] = 0, on[q] = 1;
                if (!is_network_plan(np, adj, on)) {
                    on[p] = 1, on[q] = 0;
                    continue;
                }
                std::vector<int> next = rest;
                next.insert(next.begin() + after + 1, q);
                polish(next);
                const double next_length = length(next);
                if (!(next_length < best - 1e-9 * std::max(1.0, best))) { // cannot happen: polish never lengthens
                    on[p] = 1, on[q] = 0;
                    continue;
                }
                for (int r : rows_of[p]) --cover[r];
                for (int r : rows_of[q]) ++cover[r];
                seq = std::move(next);
                best = next_length;
                changed = true;
                break;
            }
        }
    }
    if (!closed) { // rotate so the depot is last, then drop it
        const auto it = std::find(seq.begin(), seq.end(), depot);
        std::rotate(seq.begin(), it + 1, seq.end());
        seq.pop_back();
    }
    return seq;
}

} // namespace scanplan::scan::detail
