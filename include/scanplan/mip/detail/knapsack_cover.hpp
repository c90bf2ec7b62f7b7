// Lifted knapsack cover cuts: each side of a model row read as a 0/1 knapsack over its binary columns,
// a minimal cover separated at the LP point and sequentially up-lifted by an exact DP over the lifted values.
#pragma once

#include "../../lp/lp_problem.hpp"
#include "../cut.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>
#include <span>
#include <vector>

namespace scanplan::mip::detail {

/// One knapsack  sum_k weight[k] z_k <= capacity  with every weight > 0 over binary columns,
/// z_k = x_col[k], or 1 - x_col[k] when complemented[k]. It is a relaxation of one side of a
/// model row within the global bounds, so every point satisfying the row and the bounds satisfies it.
struct knapsack_row {
    std::vector<int> col;
    std::vector<double> weight;
    std::vector<char> complemented;
    double capacity = 0.0;
    /// Room for rounding in the safe direction: a set of items counts as a cover only if its weight
    /// exceeds capacity + slack, and as fitting if its weight is at most capacity + slack.
    double slack = 0.0;
};

/// Reads  sum_k a_k x_{cols[k]} <= rhs  as a knapsack. Binary columns (integer, bounds [0, 1]) stay,
/// complemented when a_k < 0; fixed columns move into rhs; every other column contributes its least
/// value a_k lo or a_k up over its bounds (so the row is relaxed, never tightened). Nothing when some
/// other column is unbounded in the direction that matters, when fewer than two binaries remain, when
/// the capacity is negative, or when all the weights fit (no cover exists).
inline std::optional<knapsack_row> knapsack_from_row(std::span<const int> cols, std::span<const double> vals,
                                                     double rhs, std::span<const double> lo,
                                                     std::span<const double> up, std::span<const char> is_int) {
    knapsack_row k;
    double cap = rhs, magnitude = std::abs(rhs);
    for (std::size_t t = 0; t < cols.size(); ++t) {
        const int j = cols[t];
        const double a = vals[t];
        if (a == 0.0) continue;
        if (lo[j] == up[j]) { // fixed
            cap -= a * lo[j];
            magnitude += std::abs(a * lo[j]);
        } else if (is_int[j] && lo[j] == 0.0 && up[j] == 1.0) {
            if (a > 0) {
                k.col.push_back(j);
                k.weight.push_back(a);
                k.complemented.push_back(0);
            } else { // a x = a - a (1 - x) = a + |a| z
                k.col.push_back(j);
                k.weight.push_back(-a);
                k.complemented.push_back(1);
                cap -= a;
            }
            magnitude += std::abs(a);
        } else {
            const double least = a > 0 ? a * lo[j] : a * up[j];
            if (!std::isfinite(least)) return std::nullopt;
            cap -= least;
            magnitude += std::abs(least);
        }
    }
    if (k.col.size() < 2) return std::nullopt;
    k.capacity = cap;
    k.slack = 1e-6 * std::max(1.0, std::abs(cap)) + 1e-9 * magnitude;
    if (cap < -k.slack) return std::nullopt; // the row alone is infeasible over the binaries: leave it to the LP
    double total = 0.0;
    for (double w : k.weight) total += w;
    if (total <= cap + k.slack) return std::nullopt;
    return k;
}

/// Every knapsack of the problem's rows: the upper side of each row as it stands, the lower side
/// negated (so >= rows and both sides of equality and ranged rows). `lo`, `up` are global bounds
/// (integer columns rounded), `is_int` the integrality of each column.
inline std::vector<knapsack_row> problem_knapsacks(const lp::lp_problem& p, std::span<const double> lo,
                                                   std::span<const double> up, std::span<const char> is_int) {
    std::vector<knapsack_row> out;
    lp::for_each_upper_side(p, lp::rows_of(p), [&](int, std::span<const int> cols, std::span<const double> vals, double rhs) {
        if (auto k = knapsack_from_row(cols, vals, rhs, lo, up, is_int)) out.push_back(std::move(*k));
    });
    return out;
}

/// A cover  sum_{k in cover} z_k <= |cover| - 1  of knapsack `k` at the point z* (item values in
/// [0, 1]): items taken greedily by (1 - z*_k) / weight_k until their weight exceeds capacity + slack,
/// then made minimal by dropping items, smallest z* first, while the rest is still a cover.
/// Empty when no cover exists.
inline std::vector<int> minimal_cover(const knapsack_row& k, std::span<const double> z) {
    const int n = static_cast<int>(k.col.size());
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
        const double ra = (1 - z[a]) / k.weight[a], rb = (1 - z[b]) / k.weight[b];
        return ra != rb ? ra < rb : a < b;
    });
    std::vector<int> cover;
    double w = 0.0;
    for (int t : order) {
        if (w > k.capacity + k.slack) break;
        cover.push_back(t);
        w += k.weight[t];
    }
    if (!(w > k.capacity + k.slack)) return {};
    std::vector<int> by_value = cover;
    std::sort(by_value.begin(), by_value.end(), [&](int a, int b) { return z[a] != z[b] ? z[a] < z[b] : a < b; });
    std::vector<char> dropped(n, 0);
    for (int t : by_value)
        if (w - k.weight[t] > k.capacity + k.slack) {
            w -= k.weight[t];
            dropped[t] = 1;
        }
    std::erase_if(cover, [&](int t) { return dropped[t] != 0; });
    return cover;
}

/// Sequential up-lifting of the cover inequality  sum_{k in cover} z_k <= |cover| - 1  over the other
/// items, in the order given. Returns a coefficient for every item of `k` (1 on the cover).
///
/// Lifting item t into a valid  sum alpha_k z_k <= r  (r = |cover| - 1) gives it the coefficient
/// r - max{ sum alpha_k z_k : sum weight_k z_k <= capacity - weight_t } over the items lifted so far. The
/// alphas are integers, so the maximum is exact by a DP over the value v = 0..r (and one bucket for
/// values above r) holding the least weight that reaches v. Weights that fit count as fitting up to
/// capacity + slack, which can only raise the maximum and so lower the coefficient: any coefficient in
/// [0, exact] keeps the inequality valid (dropping an item from a feasible set keeps it feasible).
inline std::vector<int> lift_cover(const knapsack_row& k, const std::vector<int>& cover, std::span<const int> order) {
    const int r = static_cast<int>(cover.size()) - 1;
    std::vector<int> alpha(k.col.size(), 0);
    std::vector<double> least(r + 2, lp::inf); // least[v]: least weight of a set of lifted value v (r + 1: above r)
    least[0] = 0.0;
    std::vector<double> cw;
    for (int t : cover) {
        alpha[t] = 1;
        cw.push_back(k.weight[t]);
    }
    std::sort(cw.begin(), cw.end());
    for (int v = 1; v <= r + 1; ++v) least[v] = least[v - 1] + cw[v - 1];
    for (int t : order) {
        if (alpha[t] != 0) continue; // on the cover
        const double room = k.capacity + k.slack - k.weight[t];
        int best = -1;
        for (int v = r + 1; v >= 0; --v)
            if (least[v] <= room) {
                best = v;
                break;
            }
        // best < 0: item t alone does not fit, so it is 0 at every feasible point and any coefficient
        // is valid; it gets r, as if nothing else could be 1 with it.
        const int a = best < 0 ? r : std::max(0, r - best);
        if (a == 0) continue;
        alpha[t] = a;
        for (int v = r + 1; v >= 0; --v) {
            if (least[v] == lp::inf) continue;
            const int nv = std::min(r + 1, v + a);
            least[nv] = std::min(least[nv], least[v] + k.weight[t]);
        }
    }
    return alpha;
}

/// The lifted cover cut of knapsack `k` at the LP point x (over all columns), in x: for a
/// complemented item alpha (1 - x) moves alpha into the right-hand side. Nothing when no cover
/// exists or the lifted cut is violated by at most `min_violation`.
inline std::optional<cut> lifted_cover_cut(const knapsack_row& k, std::span<const double> x, double min_violation) {
    const int n = static_cast<int>(k.col.size());
    std::vector<double> z(n);
    bool fractional = false;
    for (int t = 0; t < n; ++t) {
        const double v = std::clamp(x[k.col[t]], 0.0, 1.0);
        z[t] = k.complemented[t] ? 1 - v : v;
        fractional = fractional || (z[t] > 1e-9 && z[t] < 1 - 1e-9);
    }
    if (!fractional) return std::nullopt; // x satisfies the row, hence every cut from it, at 0/1 values
    const std::vector<int> cover = minimal_cover(k, z);
    if (cover.size() < 2) return std::nullopt; // a one-item cover fixes that item: left to the LP and presolve
    std::vector<int> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return z[a] > z[b]; });
    const std::vector<int> alpha = lift_cover(k, cover, order);
    cut c;
    double rhs = static_cast<double>(cover.size()) - 1.0, lhs = 0.0;
    for (int t = 0; t < n; ++t) {
        if (alpha[t] == 0) continue;
        lhs += alpha[t] * z[t];
        c.index.push_back(k.col[t]);
        if (k.complemented[t]) {
            c.value.push_back(-alpha[t]);
            rhs -= alpha[t];
        } else {
            c.value.push_back(alpha[t]);
        }
    }
    if (lhs - (static_cast<double>(cover.size()) - 1.0) <= min_violation) return std::nullopt;
    c.lower = -lp::inf;
    c.upper = rhs;
    return c;
}

/// The knapsacks of a problem and their separation: at most `max_cuts` lifted cover cuts, most
/// violated first (violation over the coefficient norm).
class knapsack_cover_separator {
public:
    knapsack_cover_separator() = default;
    knapsack_cover_separator(const lp::lp_problem& p, std::span<const double> lo, std::span<const double> up,
                             std::span<const char> is_int)
        : rows_(problem_knapsacks(p, lo, up, is_int)) {}

    const std::vector<knapsack_row>& rows() const { return rows_; }

    std::vector<cut> separate(std::span<const double> x, int max_cuts) const {
        constexpr double min_violation = 1e-4;
        std::vector<cut> cuts;
        std::vector<double> score;
        for (const knapsack_row& k : rows_)
            if (auto c = lifted_cover_cut(k, x, min_violation)) {
                score.push_back(c->efficacy(x));
                cuts.push_back(std::move(*c));
            }
        if (static_cast<int>(cuts.size()) <= max_cuts) return cuts;
        std::vector<int> order(cuts.size());
        std::iota(order.begin(), order.end(), 0);
        std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return score[a] > score[b]; });
        std::vector<cut> best;
        for (int t = 0; t < max_cuts; ++t) best.push_back(std::move(cuts[order[t]]));
        return best;
    }

private:
    std::vector<knapsack_row> rows_;
};

} // namespace scanplan::mip::detail
