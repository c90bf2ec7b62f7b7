// Gomory mixed-integer cuts read off the optimal simplex tableau: one per
// fractional basic integer column, mapped back to the model's columns.
#pragma once

#include "../../core/tolerances.hpp"
#include "../../lp/simplex.hpp"
#include "../cut.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace scanplan::mip::detail {

/// Cuts of the form g'x >= h, valid for the whole problem (they use only
/// global row and column bounds present in the LP when called at the root).
inline std::vector<cut> gomory_cuts(const lp::simplex_solver& lp, const std::vector<char>& is_int, int max_cuts,
                                    const tolerances& tol) {
    constexpr double min_fraction = 0.01;     // skip rows whose basic value is nearly integral
    constexpr double max_dynamism = 1e6;      // largest |g| / smallest |g| kept
    constexpr double coefficient_floor = 1e-9;
    constexpr double max_density = 0.5;       // at most this fraction of the columns (plus 10)
    const int n = lp.num_cols(), m = lp.num_rows();
    struct row_choice {
        int pos;
        double frac;
    };
    std::vector<row_choice> rows;
    for (int r = 0; r < m; ++r) {
        const int k = lp.basic_variable(r);
        if (k >= n || !is_int[k]) continue;
        const double v = lp.variable_value(k);
        const double f = v - std::floor(v);
        if (f < min_fraction || f > 1 - min_fraction) continue;
        rows.push_back({r, std::abs(0.5 - f)});
    }
    std::sort(rows.begin(), rows.end(), [](const row_choice& a, const row_choice& b) { return a.frac < b.frac; });
    if (static_cast<int>(rows.size()) > max_cuts) rows.resize(max_cuts);

    std::vector<double> coef, g(n), w(m);
    std::vector<cut> out;
    for (const row_choice& rc : rows) {
        lp.tableau_row(rc.pos, coef);
        const int k = lp.basic_variable(rc.pos);
        const double f0 = lp.variable_value(k) - std::floor(lp.variable_value(k));
        // In t_j >= 0 (distance from the active bound): x_k + sum a'_j t_j = const,
        // a'_j = coef_j at a lower bound, -coef_j at an upper bound.
        std::fill(g.begin(), g.end(), 0.0);
        std::fill(w.begin(), w.end(), 0.0);
        bool uses_rows = false;
        double rhs = 1.0; // sum pi_j t_j >= 1, rewritten in x below
        bool usable = true;
        for (int j = 0; j < n + m && usable; ++j) {
            const double a = coef[j];
            if (a == 0.0 || lp.is_basic(j)) continue;
            const auto st = lp.variable_status(j);
            const double lo = lp.variable_lower(j), up = lp.variable_upper(j);
            if (lo == up) continue; // fixed: t_j = 0 always
            double sign, bound;
            if (st == lp::basis_status::at_lower) {
                sign = 1.0;
                bound = lo;
            } else if (st == lp::basis_status::at_upper) {
                sign = -1.0;
                bound = up;
            } else {
                usable = false; // a free nonbasic variable: no Gomory cut from this row
                break;
            }
            if (!std::isfinite(bound)) {
                usable = false;
                break;
            }
            const double ap = sign * a;
            double pi;
            if (j < n && is_int[j]) {
                const double fj = ap - std::floor(ap);
                pi = fj <= f0 ? fj / f0 : (1 - fj) / (1 - f0);
            } else {
                pi = ap > 0 ? ap / f0 : -ap / (1 - f0);
            }
            if (pi == 0.0) continue;
            // t_j = sign * (v_j - bound): pi t_j = pi sign v_j - pi sign bound.
            rhs += pi * sign * bound;
            if (j < n) {
                g[j] += pi * sign;
            } else { // a row activity: v_j = a_i x
                w[j - n] += pi * sign;
                uses_rows = true;
            }
        }
        if (!usable) continue;
        if (uses_rows) lp.add_row_combination(w, g);
        cut c;
        double gmax = 0.0, gmin = lp::inf;
        for (int j = 0; j < n; ++j)
            if (std::abs(g[j]) > coefficient_floor) {
                c.index.push_back(j);
                c.value.push_back(g[j]);
                gmax = std::max(gmax, std::abs(g[j]));
                gmin = std::min(gmin, std::abs(g[j]));
            }
        if (c.index.empty() || gmax / gmin > max_dynamism) continue;
        if (static_cast<double>(c.index.size()) > max_density * n + 10) continue; // dense rows slow every LP
        c.lower = rhs;
        c.upper = lp::inf;
        for (double& v : c.value)
            if (std::abs(v) < tol.zero) v = 0.0;
        out.push_back(std::move(c));
    }
    return out;
}

} // namespace scanplan::mip::detail
