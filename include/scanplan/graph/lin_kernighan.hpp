// lin_kernighan: Lin-Kernighan local search (sequences of 2-opt moves, neighbour lists, don't-look
// bits) and Chained Lin-Kernighan with double-bridge kicks, for TSP start tours (Applegate et al.).
#pragma once

#include "tour_heuristics.hpp"

#include <algorithm>
#include <cstdint>
#include <functional>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

namespace scanplan::graph {

struct lin_kernighan_options {
    int max_depth = 50;          ///< most 2-opt moves in one LK move
    int breadth[3] = {5, 3, 1};  ///< alternatives tried at levels 1, 2 and deeper (backtracking)
    int kick_span = 50;          ///< double-bridge kicks: each of the three cut points within this many tour positions of the first (0: anywhere)
};

namespace detail {

/// Tour as an array with positions; 2-opt moves by reversing the shorter side.
struct lk_tour {
    std::vector<int> tour, pos;
    int n = 0;
    explicit lk_tour(std::vector<int> t) : tour(std::move(t)), pos(tour.size()), n(static_cast<int>(tour.size())) {
        for (int k = 0; k < n; ++k) pos[tour[k]] = k;
    }
    int next(int c) const { return tour[pos[c] + 1 == n ? 0 : pos[c] + 1]; }
    int prev(int c) const { return tour[pos[c] == 0 ? n - 1 : pos[c] - 1]; }
    /// Reverses the run from a forward to b, or the run after b forward to before a (the same cyclic tour).
    void reverse_path(int a, int b) {
        int from = pos[a], len = (pos[b] - pos[a] + n) % n + 1;
        if (2 * len > n) from = pos[b] + 1, len = n - len;
        for (int k = 0; k < len / 2; ++k) {
            const int i = (from + k) % n, j = (from + len - 1 - k) % n;
            std::swap(tour[i], tour[j]);
            pos[tour[i]] = i;
            pos[tour[j]] = j;
        }
    }
    /// Removes tour edges (p, q), (r, s) and adds (p, r), (q, s); q and s must lie on the same side of p and r
    /// (q = next p and s = next r, or q = prev p and s = prev r).
    void move(int p, int q, int r, int s) {
        if (next(p) == q) reverse_path(q, r);
        else reverse_path(p, s);
    }
};

} // namespace detail

/// Lin-Kernighan local search on a closed tour (a permutation of 0..n-1), starting from the cities
/// of `dirty` (don't-look bits: a city is searched again only when an improving move touched it).
/// An LK move from t1 removes a tour edge (t1, t2) and then repeatedly adds an edge (t2, t3), t3
/// among t2's `near` cities, and removes (t3, t4), t4 the neighbour of t3 that closes the tour
/// with (t4, t1) (a 2-opt move); t4 becomes t2. Gain criterion: the removed minus the added
/// lengths of the open path must stay above the best closed gain found so far; an added edge is
/// never removed and a removed edge never added again in the same move; at most
/// `max_depth` steps, `breadth` alternatives at the first two levels (backtracking) and one
/// after. The move is cut back to its best closed tour and kept when that gains more than
/// `min_gain`. Or-opt moves (improve_tour_around) then run on the same cities; both repeat
/// until neither improves. The tour never gets longer.
template <class Distance>
void lin_kernighan_around(std::vector<int>& tour_vec, const Distance& d, const std::vector<std::vector<int>>& near,
                          const std::vector<int>& dirty, const lin_kernighan_options& lo = {}, double min_gain = 1e-9) {
    const int n = static_cast<int>(tour_vec.size());
    if (n < 5) return;
    std::vector<int> start_dirty = dirty;
    for (int round = 0; round < 20; ++round) {
        detail::lk_tour T(std::move(tour_vec));
        std::vector<char> queued(n, 0);
        std::vector<int> queue;
        auto push = [&](int c) {
            if (!queued[c]) queued[c] = 1, queue.push_back(c);
        };
        for (int c : start_dirty) push(c);
        std::vector<int> touched; // cities of the improving moves, for the Or-opt pass
        struct step { int t1, t2, t3, t4; };
        std::vector<step> log;
        std::vector<std::pair<int, int>> added, removed;
        auto same = [](std::pair<int, int> e, int a, int b) { return (e.first == a && e.second == b) || (e.first == b && e.second == a); };
        auto in = [&](const std::vector<std::pair<int, int>>& es, int a, int b) {
            for (auto e : es)
                if (same(e, a, b)) return true;
            return false;
        };
        int t1 = -1;
        double best_gain = 0.0;
        std::size_t best_steps = 0;
        // Extends the open path t1 .. t2 (removed minus added so far: g). Returns true when an improving
        // closed tour was found (the log then holds it and maybe more steps).
        std::function<bool(int, int, double)> search = [&](int level, int t2, double g) -> bool {
            struct cand { double score; int t3, t4; };
            cand cands[16];
            int nc = 0;
            const bool t1_after = T.next(t2) == t1;
            for (int t3 : near[t2]) {
                const double g1 = g - d(t2, t3);
                if (g1 <= best_gain + min_gain) break; // near is nearest first: no later t3 passes
                if (t3 == t1 || t3 == T.next(t2) || t3 == T.prev(t2)) continue;
                const int t4 = t1_after ? T.next(t3) : T.prev(t3);
                if (t4 == t2 || t4 == t1) continue;
                if (in(added, t3, t4) || in(removed, t2, t3)) continue;
                const double score = d(t3, t4) - d(t2, t3);
                if (nc < 16) cands[nc++] = {score, t3, t4};
            }
            std::sort(cands, cands + nc, [](const cand& a, const cand& b) { return a.score > b.score; });
            const int width = std::min(nc, lo.breadth[std::min(level - 1, 2)]);
            for (int k = 0; k < width; ++k) {
                const int t3 = cands[k].t3, t4 = cands[k].t4;
                const double g1 = g - d(t2, t3) + d(t3, t4);
                T.move(t2, t1, t3, t4); // adds (t2, t3) and (t1, t4)
                log.push_back({t1, t2, t3, t4});
                added.emplace_back(t2, t3);
                removed.emplace_back(t3, t4);
                const double closed = g1 - d(t4, t1);
                if (closed > best_gain + min_gain) {
                    best_gain = closed;
                    best_steps = log.size();
                }
                if (level < lo.max_depth) search(level + 1, t4, g1);
                if (best_gain > min_gain) return true;
                T.move(t2, t3, t1, t4); // undo: adds (t2, t1) and (t3, t4) back
                log.pop_back();
                added.pop_back();
                removed.pop_back();
            }
            return false;
        };
        while (!queue.empty()) {
            const int a = queue.back();
            queue.pop_back();
            queued[a] = 0;
            bool improved = false;
            for (int t2 : {T.next(a), T.prev(a)}) {
                t1 = a;
                best_gain = 0.0;
                best_steps = 0;
                log.clear();
                added.clear();
                removed.assign({{t1, t2}});
                if (!search(1, t2, d(t1, t2))) continue;
                while (log.size() > best_steps) { // cut back to the best closed tour
                    const step s = log.back();
                    T.move(s.t2, s.t3, s.t1, s.t4);
                    log.pop_back();
                }
                for (const step& s : log)
                    for (int c : {s.t1, s.t2, s.t3, s.t4}) push(c), touched.push_back(c);
                improved = true;
                break;
            }
            if (improved) push(a);
        }
        tour_vec = std::move(T.tour);
        // Or-opt (and 2-opt) moves around the cities LK touched (or all the dirty ones in the first round).
        std::vector<int> around = round == 0 ? start_dirty : touched;
        if (round == 0) around.insert(around.end(), touched.begin(), touched.end());
        const double before = tour_length(tour_vec, d);
        improve_tour_around(tour_vec, d, near, around, min_gain);
        const double after = tour_length(tour_vec, d);
        if (after >= before - min_gain) break;
        // Or-opt changed the tour: LK again from the cities it started from and their tour neighbours.
        start_dirty.clear();
        std::vector<int> where(n);
        for (int k = 0; k < n; ++k) where[tour_vec[k]] = k;
        for (int c : around)
            for (int o : {n - 1, 0, 1}) start_dirty.push_back(tour_vec[(where[c] + o) % n]);
    }
}

/// Chained Lin-Kernighan (Applegate, Cook and Rohe's scheme): LK on the tour, then `kicks` times
/// a double-bridge kick on the best tour (segments A B C D become A C B D; with kick_span > 0
/// the three cut points lie within kick_span positions of each other, a local kick), LK around
/// the changed cities, the result kept when not longer. Stops early when `stop()` says so.
/// Every local optimum within `keep_within` (relative) of the best goes to `on_good_tour`.
/// Deterministic for a seed when not stopped. Returns the best length; `tour` is then the best
/// tour (never longer than the start).
template <class Distance>
double chained_lin_kernighan(std::vector<int>& tour, const Distance& d, int kicks, std::uint32_t seed,
                             const std::function<bool()>& stop = {}, double keep_within = 0.0,
                             const std::function<void(const std::vector<int>&)>& on_good_tour = {},
                             const lin_kernighan_options& lo = {}, int neighbours = 8) {
    const int n = static_cast<int>(tour.size());
    const double start_len = tour_length(tour, d);
    if (n < 5) return start_len;
    std::vector<int> all(n);
    std::iota(all.begin(), all.end(), 0);
    const std::vector<std::vector<int>> near = nearest_cities(n, d, neighbours);
    std::vector<int> trial = tour;
    lin_kernighan_around(trial, d, near, all, lo);
    double best = tour_length(trial, d);
    if (best < start_len) tour = trial;
    else best = start_len;
    if (on_good_tour) on_good_tour(tour);
    if (n < 8) return best;
    std::mt19937 rng(seed);
    for (int k = 0; k < kicks; ++k) {
        if (stop && (k & 15) == 0 && stop()) break;
        // Cut points c0 < c1 < c2 in 1..n-1 after rotating the tour by r.
        int c[3];
        const int r = std::uniform_int_distribution<int>(0, n - 1)(rng);
        if (lo.kick_span > 0 && 3 * lo.kick_span < n) {
            std::uniform_int_distribution<int> off(1, lo.kick_span);
            c[0] = off(rng);
            c[1] = c[0] + off(rng);
            c[2] = c[1] + off(rng);
        } else {
            std::uniform_int_distribution<int> cut(1, n - 1);
            c[0] = cut(rng), c[1] = cut(rng), c[2] = cut(rng);
            std::sort(c, c + 3);
            if (c[0] == c[1] || c[1] == c[2]) continue;
        }
        auto at = [&](int i) { return tour[(r + i) % n]; };
        trial.clear();
        for (int i = 0; i < c[0]; ++i) trial.push_back(at(i));    // A
        for (int i = c[1]; i < c[2]; ++i) trial.push_back(at(i)); // C
        for (int i = c[0]; i < c[1]; ++i) trial.push_back(at(i)); // B
        for (int i = c[2]; i < n; ++i) trial.push_back(at(i));    // D
        lin_kernighan_around(trial, d, near,
                             {at(c[0] - 1), at(c[0]), at(c[1] - 1), at(c[1]), at(c[2] - 1), at(c[2] % n), at(0), at(n - 1)}, lo);
        const double len = tour_length(trial, d);
        if (on_good_tour && len <= best * (1.0 + keep_within)) on_good_tour(trial);
        if (len <= best) {
            best = len;
            tour.swap(trial);
        }
    }
    return best;
}

} // namespace scanplan::graph
