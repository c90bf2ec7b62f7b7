// Tour heuristics for the symmetric TSP: nearest-neighbour construction, 2-opt and
// Or-opt improvement, iterated local search with double-bridge kicks. For incumbents and MIP starts.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <numeric>
#include <random>
#include <vector>

namespace scanplan::graph {

/// Length of the closed tour under distance d(i, j).
template <class Distance>
double tour_length(const std::vector<int>& tour, const Distance& d) {
    double s = 0.0;
    for (std::size_t k = 0; k < tour.size(); ++k) s += d(tour[k], tour[(k + 1) % tour.size()]);
    return s;
}

/// Greedy nearest-neighbour tour from `start`. O(n^2).
template <class Distance>
std::vector<int> nearest_neighbour_tour(int n, const Distance& d, int start = 0) {
    std::vector<int> tour;
    std::vector<char> used(n, 0);
    int cur = start;
    for (int k = 0; k < n; ++k) {
        tour.push_back(cur);
        used[cur] = 1;
        int next = -1;
        double best = 0;
        for (int j = 0; j < n; ++j)
            if (!used[j] && (next < 0 || d(cur, j) < best)) {
                best = d(cur, j);
                next = j;
            }
        if (next < 0) break;
        cur = next;
    }
    return tour;
}

/// Improves a closed tour in place with 2-opt and Or-opt (segments of 1-3
/// cities) until no move gains more than `min_gain`. Returns the final length.
template <class Distance>
double improve_tour(std::vector<int>& tour, const Distance& d, double min_gain = 1e-9) {
    const int n = static_cast<int>(tour.size());
    if (n < 4) return tour_length(tour, d);
    bool improved = true;
    while (improved) {
        improved = false;
        // 2-opt: replace (a,b),(c,e) by (a,c),(b,e), reversing b..c.
        for (int i = 0; i < n - 1; ++i) {
            for (int k = i + 2; k < n; ++k) {
                if (i == 0 && k == n - 1) continue;
                const int a = tour[i], b = tour[i + 1], c = tour[k], e = tour[(k + 1) % n];
                const double gain = d(a, b) + d(c, e) - d(a, c) - d(b, e);
                if (gain > min_gain) {
                    std::reverse(tour.begin() + i + 1, tour.begin() + k + 1);
                    improved = true;
                }
            }
        }
        // Or-opt: move a segment of length 1..3 elsewhere (either orientation).
        for (int len = 1; len <= 3 && !improved; ++len) {
            for (int i = 0; i < n && !improved; ++i) {
                // segment tour[i..i+len-1] (cyclic), with neighbours p (before) and q (after)
                const int p = tour[(i - 1 + n) % n], s0 = tour[i], s1 = tour[(i + len - 1) % n],
                          q = tour[(i + len) % n];
                const double remove_gain = d(p, s0) + d(s1, q) - d(p, q);
                for (int j = 0; j < n && !improved; ++j) {
                    // insert between tour[j] and tour[j+1], both outside the segment
                    bool inside = false;
                    for (int t = -1; t < len; ++t)
                        if ((i + t + n) % n == j) inside = true;
                    if (inside) continue;
                    const int u = tour[j], v = tour[(j + 1) % n];
                    const double fwd = d(u, s0) + d(s1, v) - d(u, v);
                    const double rev = d(u, s1) + d(s0, v) - d(u, v);
                    const double add = std::min(fwd, rev);
                    if (remove_gain - add > min_gain) {
                        std::vector<int> seg;
                        for (int t = 0; t < len; ++t) seg.push_back(tour[(i + t) % n]);
                        if (rev < fwd) std::reverse(seg.begin(), seg.end());
                        std::vector<int> rest;
                        for (int t = 0; t < n; ++t) {
                            const int pos = (i + len + t) % n; // start after the segment
                            if (rest.size() == static_cast<std::size_t>(n - len)) break;
                            rest.push_back(tour[pos]);
                        }
                        std::vector<int> next;
                        for (int city : rest) {
                            next.push_back(city);
                            if (city == u) next.insert(next.end(), seg.begin(), seg.end());
                        }
                        tour = std::move(next);
                        improved = true;
                    }
                }
            }
        }
    }
    return tour_length(tour, d);
}

/// Each city's `k` nearest other cities, nearest first. O(n^2 log k).
template <class Distance>
std::vector<std::vector<int>> nearest_cities(int n, const Distance& d, int k) {
    std::vector<std::vector<int>> near(n);
    std::vector<int> others;
    for (int i = 0; i < n; ++i) {
        others.clear();
        for (int j = 0; j < n; ++j)
            if (j != i) others.push_back(j);
        const int m = std::min<int>(k, static_cast<int>(others.size()));
        std::partial_sort(others.begin(), others.begin() + m, others.end(), [&](int a, int b) { return d(i, a) < d(i, b); });
        near[i].assign(others.begin(), others.begin() + m);
    }
    return near;
}

/// 2-opt and Or-opt (segments of 1-3 cities) moves at the cities of `dirty` whose new edge
/// joins a city to one of its `near` cities (don't-look bits: a city is looked at again only
/// when a move changed one of its tour edges), until none of them has such a move gaining
/// more than `min_gain`. After a local change (a kick) the work follows the change.
/// `tour` must be a permutation of 0..n-1.
template <class Distance>
void improve_tour_around(std::vector<int>& tour, const Distance& d, const std::vector<std::vector<int>>& near,
                         const std::vector<int>& dirty, double min_gain = 1e-9) {
    const int n = static_cast<int>(tour.size());
    if (n < 5) return;
    std::vector<int> pos(n);
    for (int k = 0; k < n; ++k) pos[tour[k]] = k;
    std::vector<char> queued(n, 0);
    std::vector<int> queue;
    auto push = [&](int c) {
        if (!queued[c]) queued[c] = 1, queue.push_back(c);
    };
    for (int c : dirty) push(c);
    auto next = [&](int c) { return tour[(pos[c] + 1) % n]; };
    auto prev = [&](int c) { return tour[(pos[c] + n - 1) % n]; };
    // Replaces tour edges (x, y = next x) and (c, e = next c) by (x, c) and (y, e): the run
    // y .. c reversed, or the run e .. x (the same cyclic tour), whichever is shorter.
    auto apply_two_opt = [&](int x, int y, int c, int e) {
        int from = pos[y], len = (pos[c] - pos[y] + n) % n + 1;
        if (2 * len > n) from = pos[e], len = n - len;
        for (int k = 0; k < len / 2; ++k) {
            const int i = (from + k) % n, j = (from + len - 1 - k) % n;
            std::swap(tour[i], tour[j]);
            pos[tour[i]] = i;
            pos[tour[j]] = j;
        }
        for (int v : {x, y, c, e}) push(v);
    };
    // 2-opt moves that give city a the new edge (a, c), c near a, from either tour edge of a.
    auto two_opt = [&](int a) -> bool {
        const int sa = next(a), pa = prev(a);
        for (int c : near[a]) {
            const double dac = d(a, c);
            if (dac >= d(a, sa) && dac >= d(pa, a)) break; // no gain left on either side
            const int sc = next(c), pc = prev(c);
            if (c != sa && sc != a && d(a, sa) + d(c, sc) - dac - d(sa, sc) > min_gain) {
                apply_two_opt(a, sa, c, sc);
                return true;
            }
            if (c != pa && pc != a && d(pa, a) + d(pc, c) - dac - d(pa, pc) > min_gain) {
                apply_two_opt(pc, c, pa, a);
                return true;
            }
        }
        return false;
    };
    // Or-opt: the run of `len` cities from s0 moves between u and v = next(u), either way
    // round, where u or v is near an end of the run.
    auto or_opt = [&](int s0, int len) -> bool {
        if (len + 3 > n) return false;
        const int i = pos[s0];
        const int s1 = tour[(i + len - 1) % n], p = prev(s0), q = tour[(i + len) % n];
        const double removed = d(p, s0) + d(s1, q) - d(p, q);
        if (removed <= min_gain) return false;
        auto inside = [&](int c) { return (pos[c] - i + n) % n < len; };
        for (int end : {s0, s1})
            for (int w : near[end])
                for (int u : {prev(w), w}) {
                    const int v = next(u);
                    if (inside(u) || inside(v)) continue; // also skips (p, s0) and (s1, q)
                    const double fwd = d(u, s0) + d(s1, v) - d(u, v), rev = d(u, s1) + d(s0, v) - d(u, v);
                    if (removed - std::min(fwd, rev) <= min_gain) continue;
                    std::vector<int> moved;
                    for (int t = 0; t < len; ++t) moved.push_back(tour[(i + t) % n]);
                    if (rev < fwd) std::reverse(moved.begin(), moved.end());
                    std::vector<int> rebuilt;
                    rebuilt.reserve(n);
                    for (int t = 0; t < n - len; ++t) {
                        const int city = tour[(i + len + t) % n];
                        rebuilt.push_back(city);
                        if (city == u) rebuilt.insert(rebuilt.end(), moved.begin(), moved.end());
                    }
                    tour.swap(rebuilt);
                    for (int t = 0; t < n; ++t) pos[tour[t]] = t;
                    for (int c : {p, q, s0, s1, u, v}) push(c);
                    return true;
                }
        return false;
    };
    while (!queue.empty()) {
        const int a = queue.back();
        queue.pop_back();
        queued[a] = 0;
        bool moved = two_opt(a);
        for (int len = 1; len <= 3 && !moved; ++len) moved = or_opt(a, len);
        if (moved) push(a);
    }
}

/// Iterated local search: `kicks` times, a double-bridge move (three random cut points,
/// segments A B C D become A C B D) on the best tour, improved around its eight changed
/// cities (improve_tour_around with each city's 10 nearest), kept when shorter. Stops early when `stop()` says so.
/// Every local optimum within `keep_within` (relative) of the best length seen so far goes to
/// `on_good_tour` (e.g. to collect a core of edges). Deterministic for a seed when not
/// stopped. Returns the best length; `tour` is then the best tour.
template <class Distance>
double iterated_local_search(std::vector<int>& tour, const Distance& d, int kicks, std::uint32_t seed,
                             const std::function<bool()>& stop = {}, double keep_within = 0.0,
                             const std::function<void(const std::vector<int>&)>& on_good_tour = {}) {
    const int n = static_cast<int>(tour.size());
    std::vector<int> all(n);
    std::iota(all.begin(), all.end(), 0);
    const std::vector<std::vector<int>> near = nearest_cities(n, d, 10);
    improve_tour(tour, d);
    improve_tour_around(tour, d, near, all);
    double best = tour_length(tour, d);
    if (on_good_tour) on_good_tour(tour);
    if (n < 8) return best;
    std::mt19937 rng(seed);
    std::vector<int> trial(tour.size());
    for (int k = 0; k < kicks; ++k) {
        if (stop && (k & 15) == 0 && stop()) break;
        std::uniform_int_distribution<int> cut(1, n - 1);
        int c[3] = {cut(rng), cut(rng), cut(rng)};
        std::sort(c, c + 3);
        if (c[0] == c[1] || c[1] == c[2]) continue;
        trial.clear();
        trial.insert(trial.end(), tour.begin(), tour.begin() + c[0]);        // A
        trial.insert(trial.end(), tour.begin() + c[1], tour.begin() + c[2]); // C
        trial.insert(trial.end(), tour.begin() + c[0], tour.begin() + c[1]); // B
        trial.insert(trial.end(), tour.begin() + c[2], tour.end());          // D
        improve_tour_around(trial, d, near,
                            {tour[c[0] - 1], tour[c[0]], tour[c[1] - 1], tour[c[1]], tour[c[2] - 1], tour[c[2]],
                             tour[0], tour[n - 1]});
        const double len = tour_length(trial, d);
        if (on_good_tour && len <= best * (1.0 + keep_within)) on_good_tour(trial);
        if (len < best - 1e-9) {
            best = len;
            tour.swap(trial);
        }
    }
    return best;
}

} // namespace scanplan::graph
