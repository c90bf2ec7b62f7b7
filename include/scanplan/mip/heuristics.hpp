// Primal heuristics of the branch-and-cut search: the user heuristic callback, lock-based rounding and
// fractional diving (the pump and RENS/RINS have headers of their own); every proposal is checked by the driver.
#pragma once

#include "../core/status.hpp"
#include "../lp/basis.hpp"
#include "../lp/lp_problem.hpp"
#include "node_domain.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

namespace scanplan::mip {

/// What a user heuristic sees: the node's LP point and the incumbent.
struct heuristic_context {
    std::span<const double> lp_x;      ///< LP solution at the node
    std::span<const double> incumbent; ///< empty when there is none
    double incumbent_value;            ///< +inf (minimization) when there is none
    int depth;
};

/// A user heuristic proposes full solutions; the driver checks each one
/// against every row, bound, integrality and separator before accepting it.
using heuristic = std::function<void(const heuristic_context&, std::vector<std::vector<double>>& proposals)>;

/// Per column, the rows that rounding it down (up) may violate.
struct variable_locks {
    std::vector<int> down, up;
};

inline variable_locks compute_locks(const lp::lp_problem& p) {
    const int n = p.num_cols();
    variable_locks l{std::vector<int>(n, 0), std::vector<int>(n, 0)};
    for (int j = 0; j < n; ++j)
        for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k) {
            const int i = p.matrix.index[k];
            const double a = p.matrix.value[k];
            const bool has_lo = std::isfinite(p.row_lower[i]), has_up = std::isfinite(p.row_upper[i]);
            if ((a > 0 && has_lo) || (a < 0 && has_up)) ++l.down[j];
            if ((a > 0 && has_up) || (a < 0 && has_lo)) ++l.up[j];
        }
    return l;
}

/// Simple rounding: every fractional integer column rounded in a direction
/// that locks no row; nullopt when some column is locked both ways.
inline std::optional<std::vector<double>> lock_rounding(std::vector<double> x, const std::vector<char>& is_int,
                                                        const variable_locks& locks, double integrality_tol) {
    for (std::size_t j = 0; j < x.size(); ++j) {
        if (!is_int[j] || std::abs(x[j] - std::round(x[j])) <= integrality_tol) continue;
        if (locks.down[j] == 0)
            x[j] = std::floor(x[j]);
        else if (locks.up[j] == 0)
            x[j] = std::ceil(x[j]);
        else
            return std::nullopt;
    }
    return x;
}

/// How a dive picks the next column to fix.
enum class dive_rule {
    fractional, ///< the least fractional integer column, to its nearest integer
    up,         ///< the fractional column with the largest fractional part, rounded up (set partitioning: a 1)
};

/// Diving from LP point x: fix one fractional integer column (by `rule`) and
/// resolve, up to `max_depth` times, until the point is integral (then
/// `on_integral(point)`), or the LP is infeasible or no better than `cutoff`
/// after the column's other rounding was tried as well (one backtrack per step).
/// Restores the LP's bounds and basis.
template <class Lp, class SolveLp, class OnIntegral>
void fractional_dive(Lp& lp, node_domain& dom, std::vector<double> x, const std::vector<char>& is_int,
                     double integrality_tol, int max_depth, double cutoff, SolveLp&& solve_lp, OnIntegral&& on_integral,
                     dive_rule rule = dive_rule::fractional) {
    const lp::basis saved = lp.get_basis();
    const std::vector<double> lo0 = dom.lower(), up0 = dom.upper();
    const std::int64_t cap = std::max<std::int64_t>(1000, 5 * lp.num_rows());
    for (int step = 0; step < max_depth; ++step) {
        int best = -1;
        double best_score = -1.0;
        for (int j = 0; j < dom.num_cols(); ++j) {
            if (!is_int[j] || std::abs(x[j] - std::round(x[j])) <= integrality_tol) continue;
            const double f = x[j] - std::floor(x[j]);
            const double score = rule == dive_rule::up ? f : 1.0 - std::min(f, 1.0 - f);
            if (score > best_score) {
                best_score = score;
                best = j;
            }
        }
        if (best < 0) {
            on_integral(x);
            break;
        }
        const double first = rule == dive_rule::up ? std::ceil(x[best]) : std::round(x[best]);
        const double second = first > x[best] ? std::floor(x[best]) : std::ceil(x[best]);
        const double lo = dom.lo(best), up = dom.up(best);
        dom.set(lp, best, std::max(lo, first), std::min(up, first));
        termination t = solve_lp(cap);
        if (t != termination::optimal || lp.objective() >= cutoff) {
            if (is_limit(t)) break;
            dom.set(lp, best, std::max(lo, second), std::min(up, second)); // backtrack: the other side
            t = solve_lp(cap);
            if (t != termination::optimal || lp.objective() >= cutoff) break;
        }
        x = lp.primal();
    }
    for (int j = 0; j < dom.num_cols(); ++j) dom.set(lp, j, lo0[j], up0[j]);
    lp.set_basis(with_new_rows_basic(saved, lp.num_rows()));
}

} // namespace scanplan::mip
