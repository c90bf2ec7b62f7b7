// Clique cuts: the conflict graph of binary literals (x_j or 1 - x_j that no row lets be 1 together), kept as
// one clique per row side, and a separation (greedy and exact per seed) whose cliques are lifted to maximal ones.
#pragma once

#include "../../lp/lp_problem.hpp"
#include "../cut.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <span>
#include <unordered_set>
#include <vector>

namespace scanplan::mip::detail {

/// The vertex set (a bit mask) of a clique of maximum total weight in a graph of at most 64 vertices with
/// adjacency masks adj and weights w >= 0, by branch-and-bound (bound: the weight so far plus that of the
/// candidates left), lowest vertex first: with weights in decreasing order the heavy cliques come early.
/// After max_nodes nodes the best clique so far.
inline std::uint64_t heaviest_clique(std::span<const std::uint64_t> adj, std::span<const double> w, int max_nodes) {
    const int k = static_cast<int>(adj.size());
    std::uint64_t best_set = 0, current = 0;
    double best = 0.0;
    int nodes = 0;
    auto mass = [&](std::uint64_t m) {
        double t = 0.0;
        for (; m; m &= m - 1) t += w[std::countr_zero(m)];
        return t;
    };
    auto expand = [&](auto&& self, std::uint64_t p, double weight) -> void {
        if (weight > best) {
            best = weight;
            best_set = current;
        }
        while (p) {
            if (++nodes > max_nodes) return;
            if (weight + mass(p) <= best) return;
            const int v = std::countr_zero(p);
            p &= p - 1;
            current |= std::uint64_t{1} << v;
            self(self, p & adj[v], weight + w[v]);
            current &= ~(std::uint64_t{1} << v);
        }
    };
    expand(expand, k >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << k) - 1, 0.0);
    return best_set;
}

/// Literal 2j is x_j, literal 2j+1 is 1 - x_j (binary columns only).
class clique_separator {
public:
    clique_separator() = default;
    /// Row cliques of p under the global bounds lo, up: for each row side  sum a_k x_k <= b, the binaries
    /// whose rise from the row's minimum activity (|a_k|, literal x_k for a_k > 0, 1 - x_k for a_k < 0) exceeds
    /// the slack b - min activity for any two of them.
    clique_separator(const lp::lp_problem& p, std::span<const double> lo, std::span<const double> up,
                     std::span<const char> is_int) {
        const int n = p.num_cols();
        lit_cliques_.assign(2 * static_cast<std::size_t>(n), {});
        auto binary = [&](int j) { return is_int[j] && lo[j] == 0.0 && up[j] == 1.0; };
        std::vector<std::pair<double, int>> w; // (rise, literal)
        lp::for_each_upper_side(p, lp::rows_of(p), [&](int, std::span<const int> cols, std::span<const double> vals, double b) {
            double minact = 0.0;
            w.clear();
            for (std::size_t k = 0; k < cols.size(); ++k) {
                const int j = cols[k];
                const double a = vals[k];
                const double c = a > 0 ? lo[j] : up[j];
                if (!std::isfinite(c)) return;
                minact += a * c;
                if (binary(j) && a != 0.0) w.push_back({std::abs(a), a > 0 ? 2 * j : 2 * j + 1});
            }
            if (w.size() < 2) return;
            const double slack = b - minact;
            const double margin = 1e-7 * (1.0 + std::abs(b)) + 1e-9 * std::abs(minact);
            std::sort(w.begin(), w.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
            std::size_t t = 1; // the first t+1 literals: any two rise by more than the slack
            while (t < w.size() && w[t - 1].first + w[t].first > slack + margin) ++t;
            if (t < 2 || !(w[0].first + w[1].first > slack + margin)) return;
            std::vector<int> c;
            for (std::size_t k = 0; k < t; ++k) c.push_back(w[k].second);
            std::sort(c.begin(), c.end());
            const int id = static_cast<int>(cliques_.size());
            for (int lit : c) lit_cliques_[lit].push_back(id);
            cliques_.push_back(std::move(c));
        });
    }

    bool empty() const { return cliques_.empty(); }
    /// The row cliques, each as sorted literals (2j: x_j, 2j+1: 1 - x_j).
    const std::vector<std::vector<int>>& cliques() const { return cliques_; }

    /// Do literals u and v conflict (share a row clique)?
    bool adjacent(int u, int v) const {
        const auto& cu = lit_cliques_[u];
        const auto& cv = lit_cliques_[v];
        const auto& small = cu.size() <= cv.size() ? cu : cv;
        const int other = cu.size() <= cv.size() ? v : u;
        for (int c : small)
            if (std::binary_search(cliques_[c].begin(), cliques_[c].end(), other)) return true;
        return false;
    }

    /// Cuts  sum of the clique's literals <= 1  violated by x by more than min_violation. For each fractional
    /// literal s (largest value first), two cliques through s among its LP-positive neighbours: the greedy one
    /// (neighbours of largest value first) and one of maximum weight (a branch-and-bound over the
    /// clique_candidates neighbours of largest value, at most clique_search_nodes nodes). Each violated clique is
    /// lifted to a maximal one with the neighbours at 0 (they keep the violation and make the cut stronger);
    /// the max_cuts most violated distinct cliques are returned.
    std::vector<cut> separate(std::span<const double> x, int max_cuts) const {
        constexpr double min_violation = 1e-4;
        constexpr double positive = 1e-6;
        std::vector<cut> cuts;
        if (cliques_.empty() || max_cuts <= 0) return cuts;
        const int nlit = static_cast<int>(lit_cliques_.size());
        auto val = [&](int lit) { return (lit & 1) ? 1.0 - x[lit >> 1] : x[lit >> 1]; };
        std::vector<int> seeds;
        for (int lit = 0; lit < nlit; ++lit) {
            const double v = val(lit);
            if (!lit_cliques_[lit].empty() && v > positive && v < 1.0 - positive) seeds.push_back(lit);
        }
        std::stable_sort(seeds.begin(), seeds.end(), [&](int a, int b) { return val(a) > val(b); });
        std::unordered_set<std::uint64_t> seen;
        std::vector<std::pair<double, std::vector<int>>> found; // (violation, sorted literals)
        std::vector<char> mark(static_cast<std::size_t>(nlit), 0);
        std::vector<int> cand, members;
        auto record = [&](std::vector<int> c) {
            double sum = 0.0;
            for (int lit : c) sum += val(lit);
            if (c.size() < 2 || sum <= 1.0 + min_violation) return;
            std::sort(c.begin(), c.end());
            if (!seen.insert(hash_of(c)).second) return;
            found.push_back({sum - 1.0, std::move(c)});
        };
        for (int s : seeds) {
            cand.clear();
            for (int c : lit_cliques_[s])
                for (int lit : cliques_[c])
                    if (lit != s && lit != (s ^ 1) && !mark[lit] && val(lit) > positive) {
                        mark[lit] = 1;
                        cand.push_back(lit);
                    }
            for (int lit : cand) mark[lit] = 0;
            if (cand.empty()) continue;
            std::stable_sort(cand.begin(), cand.end(), [&](int a, int b) { return val(a) > val(b); });
            // Greedy: every candidate, largest value first, that conflicts with all members so far.
            members.assign(1, s);
            for (int v : cand) {
                bool ok = true;
                for (std::size_t k = 1; k < members.size() && ok; ++k) ok = adjacent(members[k], v);
                if (ok) members.push_back(v);
            }
            record(members);
            // Maximum weight over the leading candidates.
            if (cand.size() > clique_candidates) cand.resize(clique_candidates);
            record(max_weight_clique(s, cand, val));
        }
        std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
        seen.clear(); // two cliques may lift to the same one
        for (auto& [viol, c] : found) {
            if (static_cast<int>(cuts.size()) >= max_cuts) break;
            lift(c, val);
            if (!seen.insert(hash_of(c)).second) continue;
            cut ct;
            double rhs = 1.0;
            for (int lit : c) {
                ct.index.push_back(lit >> 1);
                if (lit & 1) {
                    ct.value.push_back(-1.0);
                    rhs -= 1.0;
                } else {
                    ct.value.push_back(1.0);
                }
            }
            ct.upper = rhs;
            cuts.push_back(std::move(ct));
        }
        return cuts;
    }

    /// At most this many neighbours (of largest LP value) enter the exact clique search of one seed.
    static constexpr std::size_t clique_candidates = 64;
    /// Nodes of the exact clique search of one seed before it keeps its best clique so far.
    static constexpr int clique_search_nodes = 2000;

private:
    static std::uint64_t hash_of(const std::vector<int>& sorted) {
        std::uint64_t h = 1469598103934665603ull;
        for (int lit : sorted) h = (h ^ static_cast<std::uint64_t>(lit)) * 1099511628211ull;
        return h;
    }

    /// A clique of maximum LP weight among s and its neighbours `cand` (at most 64, all adjacent to s).
    template <class Val>
    std::vector<int> max_weight_clique(int s, const std::vector<int>& cand, const Val& val) const {
        const int k = static_cast<int>(cand.size());
        std::vector<std::uint64_t> adj(static_cast<std::size_t>(k), 0);
        std::vector<double> w(static_cast<std::size_t>(k));
        for (int a = 0; a < k; ++a) {
            w[a] = val(cand[a]);
            for (int b = a + 1; b < k; ++b)
                if (adjacent(cand[a], cand[b])) {
                    adj[a] |= std::uint64_t{1} << b;
                    adj[b] |= std::uint64_t{1} << a;
                }
        }
        std::vector<int> out{s};
        for (std::uint64_t m = heaviest_clique(adj, w, clique_search_nodes); m; m &= m - 1)
            out.push_back(cand[std::countr_zero(m)]);
        return out;
    }

    /// Extends the sorted clique c to a maximal one: the neighbours of its member in the fewest row cliques
    /// that conflict with every member, largest LP value first; c stays sorted.
    template <class Val>
    void lift(std::vector<int>& c, const Val& val) const {
        int pivot = c[0];
        for (int lit : c)
            if (lit_cliques_[lit].size() < lit_cliques_[pivot].size()) pivot = lit;
        std::vector<int> cand;
        for (int q : lit_cliques_[pivot])
            for (int lit : cliques_[q])
                if (!std::binary_search(c.begin(), c.end(), lit)) cand.push_back(lit);
        std::sort(cand.begin(), cand.end());
        cand.erase(std::unique(cand.begin(), cand.end()), cand.end());
        std::stable_sort(cand.begin(), cand.end(), [&](int a, int b) { return val(a) > val(b); });
        const std::size_t original = c.size();
        for (int v : cand) {
            bool ok = true;
            for (int u : c)
                if (u == (v ^ 1) || !adjacent(u, v)) {
                    ok = false;
                    break;
                }
            if (ok) c.push_back(v);
        }
        if (c.size() != original) std::sort(c.begin(), c.end());
    }

private:
    std::vector<std::vector<int>> cliques_;     ///< sorted literals
    std::vector<std::vector<int>> lit_cliques_; ///< literal -> cliques holding it
};

} // namespace scanplan::mip::detail
