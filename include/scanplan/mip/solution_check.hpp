// The independent check of a candidate solution against the problem itself:
// bounds, integrality and every row, with tolerances scaled by magnitude.
#pragma once

#include "../core/tolerances.hpp"
#include "../lp/lp_problem.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace scanplan::mip {

/// Does x satisfy p's column bounds and rows within `feasibility` (relative to
/// 1 + |value|), and is every integer column within `integrality` of an integer?
inline bool satisfies_problem(const lp::lp_problem& p, const std::vector<char>& is_int, const std::vector<double>& x,
                              double feasibility, double integrality) {
    const int n = p.num_cols();
    if (static_cast<int>(x.size()) != n) return false;
    for (int j = 0; j < n; ++j) {
        const double s = 1.0 + std::abs(x[j]);
        if (!std::isfinite(x[j]) || x[j] < p.col_lower[j] - feasibility * s || x[j] > p.col_upper[j] + feasibility * s)
            return false;
        if (is_int[j] && std::abs(x[j] - std::round(x[j])) > integrality) return false;
    }
    std::vector<double> ax(p.num_rows(), 0.0);
    for (int j = 0; j < n; ++j)
        if (x[j] != 0.0)
            for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k) ax[p.matrix.index[k]] += p.matrix.value[k] * x[j];
    for (int i = 0; i < p.num_rows(); ++i) {
        const double s = 1.0 + std::max(std::abs(p.row_lower[i]) < lp::inf ? std::abs(p.row_lower[i]) : 0.0,
                                        std::abs(p.row_upper[i]) < lp::inf ? std::abs(p.row_upper[i]) : 0.0);
        if (ax[i] < p.row_lower[i] - feasibility * s || ax[i] > p.row_upper[i] + feasibility * s) return false;
    }
    return true;
}

/// c'x + offset of p at x (x of p's size).
inline double objective_at(const lp::lp_problem& p, const std::vector<double>& x) {
    double z = p.objective_offset;
    for (int j = 0; j < p.num_cols(); ++j) z += p.cost[j] * x[j];
    return z;
}

/// True when every feasible point has an integral objective: only integer
/// columns have costs, and those are whole numbers (lets the search prune
/// nodes that cannot be 1 better).
inline bool has_integral_objective(const lp::lp_problem& p, const std::vector<char>& is_int) {
    for (int j = 0; j < p.num_cols(); ++j) {
        const double c = p.cost[j];
        if (c != 0.0 && (!is_int[j] || std::abs(c - std::round(c)) > 1e-12)) return false;
    }
    return true;
}

} // namespace scanplan::mip
