// Clique cuts: the conflict graph of binary literals (x_j or 1 - x_j that no row lets be 1 together), kept as
// one clique per row side, and a greedy separation that grows a clique of LP-positive literals across rows.
#pragma once

#include "../../lp/lp_problem.hpp"
#include "../cut.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <span>
#include <unordered_set>
#include <vector>

namespace scanplan::mip::detail {

/// Literal 2j is x_j, literal 2j+1 is 1 - x_j (binary columns only).
class clique_separator {
public:
    clique_separator() = default;
    /// Row cliques of p under the global bounds lo, up: for each row side  sum a_k x_k <= b, the binaries
    /// whose rise from the row's minimum activity (|a_k|, literal x_k for a_k > 0, 1 - x_k for a_k < 0) exceeds
    /// the slack b - min activity for any two of them.
    clique_separator(const lp::lp_problem& p, std::span<const double> lo, std::span<const double> up,
                     std::span<const char> is_int) {
        const int n = p.num_cols(), m = p.num_rows();
        lit_cliques_.assign(2 * static_cast<std::size_t>(n), {});
        std::vector<std::vector<std::pair<int, double>>> rows(m);
        for (int j = 0; j < n; ++j)
            for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k)
                rows[p.matrix.index[k]].push_back({j, p.matrix.value[k]});
        auto binary = [&](int j) { return is_int[j] && lo[j] == 0.0 && up[j] == 1.0; };
        std::vector<std::pair<double, int>> w; // (rise, literal)
        for (int i = 0; i < m; ++i) {
            for (int side = 0; side < 2; ++side) {
                const double sg = side == 0 ? 1.0 : -1.0;
                const double b = side == 0 ? p.row_upper[i] : -p.row_lower[i];
                if (!std::isfinite(b)) continue;
                double minact = 0.0;
                bool finite = true;
                w.clear();
                for (const auto& [j, a0] : rows[i]) {
                    const double a = sg * a0;
                    const double l = lo[j], u = up[j];
                    const double c = a > 0 ? l : u;
                    if (!std::isfinite(c)) {
                        finite = false;
                        break;
                    }
                    minact += a * c;
                    if (binary(j) && a != 0.0) w.push_back({std::abs(a), a > 0 ? 2 * j : 2 * j + 1});
                }
                if (!finite || w.size() < 2) continue;
                const double slack = b - minact;
                const double margin = 1e-7 * (1.0 + std::abs(b)) + 1e-9 * std::abs(minact);
                std::sort(w.begin(), w.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
                std::size_t t = 1; // the first t+1 literals: any two rise by more than the slack
                while (t < w.size() && w[t - 1].first + w[t].first > slack + margin) ++t;
                if (t < 2 || !(w[0].first + w[1].first > slack + margin)) continue;
                std::vector<int> c;
                for (std::size_t k = 0; k < t; ++k) c.push_back(w[k].second);
                std::sort(c.begin(), c.end());
                const int id = static_cast<int>(cliques_.size());
                for (int lit : c) lit_cliques_[lit].push_back(id);
                cliques_.push_back(std::move(c));
            }
        }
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

    /// Cuts  sum of the clique's literals <= 1  violated by x by more than min_violation, from greedy cliques
    /// seeded at each fractional literal (largest value first) and grown by its neighbours of largest value.
    std::vector<cut> separate(std::span<const double> x, int max_cuts) const {
        constexpr double min_violation = 1e-4;
        constexpr double positive = 1e-6;
        std::vector<cut> cuts;
        if (cliques_.empty()) return cuts;
        const int nlit = static_cast<int>(lit_cliques_.size());
        auto val = [&](int lit) { return (lit & 1) ? 1.0 - x[lit >> 1] : x[lit >> 1]; };
        std::vector<int> seeds;
        for (int lit = 0; lit < nlit; ++lit) {
            const double v = val(lit);
            if (!lit_cliques_[lit].empty() && v > positive && v < 1.0 - positive) seeds.push_back(lit);
        }
        std::stable_sort(seeds.begin(), seeds.end(), [&](int a, int b) { return val(a) > val(b); });
        std::unordered_set<std::uint64_t> seen;
        std::vector<char> mark(static_cast<std::size_t>(nlit), 0);
        std::vector<int> cand, members;
        for (int s : seeds) {
            if (static_cast<int>(cuts.size()) >= max_cuts) break;
            cand.clear();
            for (int c : lit_cliques_[s])
                for (int lit : cliques_[c])
                    if (lit != s && !mark[lit] && val(lit) > positive) {
                        mark[lit] = 1;
                        cand.push_back(lit);
                    }
            for (int lit : cand) mark[lit] = 0;
            std::stable_sort(cand.begin(), cand.end(), [&](int a, int b) { return val(a) > val(b); });
            members.assign(1, s);
            double sum = val(s);
            for (int v : cand) {
                if ((v ^ 1) == s) continue;
                bool ok = true;
                for (int u : members)
                    if ((u ^ 1) == v || !adjacent(u, v)) {
                        ok = false;
                        break;
                    }
                if (!ok) continue;
                members.push_back(v);
                sum += val(v);
            }
            if (members.size() < 2 || sum <= 1.0 + min_violation) continue;
            std::sort(members.begin(), members.end());
            std::uint64_t h = 1469598103934665603ull;
            for (int lit : members) h = (h ^ static_cast<std::uint64_t>(lit)) * 1099511628211ull;
            if (!seen.insert(h).second) continue;
            cut c;
            double rhs = 1.0;
            for (int lit : members) {
                c.index.push_back(lit >> 1);
                if (lit & 1) {
                    c.value.push_back(-1.0);
                    rhs -= 1.0;
                } else {
                    c.value.push_back(1.0);
                }
            }
            c.upper = rhs;
            cuts.push_back(std::move(c));
        }
        return cuts;
    }

private:
    std::vector<std::vector<int>> cliques_;     ///< sorted literals
    std::vector<std::vector<int>> lit_cliques_; ///< literal -> cliques holding it
};

} // namespace scanplan::mip::detail
