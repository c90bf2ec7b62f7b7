// Tour heuristics for the symmetric TSP: nearest-neighbour construction,
// 2-opt and Or-opt improvement. Used for incumbents and MIP starts.
#pragma once

#include <algorithm>
#include <cstddef>
#include <numeric>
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

} // namespace scanplan::graph
