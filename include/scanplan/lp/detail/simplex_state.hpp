// simplex_state: the data every part of lp::simplex_solver works on (scaled problem,
// basis, primal and dual values, weights, factor, counts) and its elementwise queries.
#pragma once

#include "../../core/limits.hpp"
#include "../../core/status.hpp"
#include "../basis.hpp"
#include "../lp_problem.hpp"
#include "../simplex_options.hpp"
#include "basis_factor.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <cstddef>
#include <utility>
#include <vector>

namespace scanplan::lp::detail {

using vec = Eigen::VectorXd;

/// The internal, scaled problem over the n structurals and the m logicals
/// r = Ax (variable n + i is the logical of row i, its column is -e_i), and
/// the simplex's state on it. The parts of the simplex (basis management,
/// pricing, ratio tests, bound flips, the phase loops) are free functions over it.
struct simplex_state {
    simplex_options opt{};
    int n = 0, m = 0;
    std::vector<std::vector<std::pair<int, double>>> col;
    std::vector<std::vector<std::pair<int, double>>> row; ///< row-wise col (valid when rows_valid)
    std::size_t row_nnz = 0;
    bool rows_valid = false;
    std::vector<double> lo, up, cost, work_cost;
    std::vector<double> colscale, rowscale;
    double sense = 1.0, offset = 0.0;

    std::vector<basis_status> stat;
    std::vector<int> head;
    std::vector<double> x, d, devex, dse;
    vec y;
    basis_factor factor;
    bool need_refactor = true;
    bool dse_valid = false;
    bool perturbed = false;

    termination status = termination::not_solved;
    simplex_statistics stats{};

    // ---- row access: a row-wise copy of the structural matrix, rebuilt after changes
    void ensure_rows() {
        if (rows_valid && static_cast<int>(row.size()) == m) return;
        row.assign(static_cast<std::size_t>(m), {});
        row_nnz = 0;
        for (int j = 0; j < n; ++j)
            for (auto [i, a] : col[j]) row[i].emplace_back(j, a), ++row_nnz;
        rows_valid = true;
    }

    // ---- column access (structural j < n, logical n + i is -e_i) -----------
    double dot_column(int j, const vec& v) const {
        if (j >= n) return -v[j - n];
        double s = 0.0;
        for (auto [i, a] : col[j]) s += a * v[i];
        return s;
    }
    void add_column_to(int j, double scale, vec& v) const {
        if (j >= n) {
            v[j - n] -= scale;
            return;
        }
        for (auto [i, a] : col[j]) v[i] += scale * a;
    }
    /// ||a_j||^2 of the column of variable j (1 for a logical).
    double column_squared_norm(int j) const {
        if (j >= n) return 1.0;
        double s = 0.0;
        for (auto [i, a] : col[j]) s += a * a;
        return s;
    }
    vec column(int j) const {
        vec v = vec::Zero(m);
        add_column_to(j, 1.0, v);
        return v;
    }

    /// Unscaled value = var_scale * internal value.
    double var_scale(int j) const { return j < n ? colscale[j] : 1.0 / rowscale[j - n]; }

    bool is_fixed(int j) const { return lo[j] == up[j]; }
    bool is_boxed(int j) const { return std::isfinite(lo[j]) && std::isfinite(up[j]); }

    /// Puts nonbasic variable j on a bound consistent with `want` (or the
    /// nearest finite one), and sets its value.
    void place_nonbasic(int j, basis_status want = basis_status::at_lower) {
        const bool has_lo = std::isfinite(lo[j]), has_up = std::isfinite(up[j]);
        basis_status s;
        if (want == basis_status::at_upper && has_up)
            s = basis_status::at_upper;
        else if (want == basis_status::at_lower && has_lo)
            s = basis_status::at_lower;
        else if (stat[j] == basis_status::at_upper && has_up)
            s = basis_status::at_upper;
        else if (has_lo)
            s = basis_status::at_lower;
        else if (has_up)
            s = basis_status::at_upper;
        else
            s = basis_status::at_zero;
        if (is_fixed(j)) s = basis_status::at_lower;
        stat[j] = s;
        x[j] = s == basis_status::at_lower ? lo[j] : s == basis_status::at_upper ? up[j] : 0.0;
    }

    /// The slack basis: every logical basic, every structural on its bound nearer zero.
    void slack_basis() {
        const auto total = static_cast<std::size_t>(n + m);
        stat.assign(total, basis_status::at_lower);
        x.assign(total, 0.0);
        d.assign(total, 0.0);
        devex.assign(total, 1.0);
        y = vec::Zero(m);
        head.resize(m);
        for (int j = 0; j < n; ++j) {
            stat[j] = basis_status::at_lower;
            place_nonbasic(j, std::abs(lo[j]) <= std::abs(up[j]) ? basis_status::at_lower : basis_status::at_upper);
        }
        for (int i = 0; i < m; ++i) {
            stat[n + i] = basis_status::basic;
            head[i] = n + i;
        }
        dse.assign(m, 1.0);
        need_refactor = true;
    }

    // ---- feasibility ------------------------------------------------------------
    double primal_infeasibility(int j) const {
        const double t = opt.tol.primal_feasibility;
        if (x[j] < lo[j] - t) return lo[j] - x[j];
        if (x[j] > up[j] + t) return x[j] - up[j];
        return 0.0;
    }
    bool primal_feasible() const {
        for (int i = 0; i < m; ++i)
            if (primal_infeasibility(head[i]) > 0.0) return false;
        return true;
    }
    /// Dual infeasibility of nonbasic j (0 when its reduced cost has the right sign).
    double dual_infeasibility(int j) const {
        const double t = opt.tol.dual_feasibility;
        if (stat[j] == basis_status::basic || is_fixed(j)) return 0.0;
        const double dj = d[j];
        switch (stat[j]) {
        case basis_status::at_lower: return dj < -t ? -dj : 0.0;
        case basis_status::at_upper: return dj > t ? dj : 0.0;
        case basis_status::at_zero: return std::abs(dj) > t ? std::abs(dj) : 0.0;
        default: return 0.0;
        }
    }
    bool dual_feasible() const {
        for (int j = 0; j < n + m; ++j)
            if (dual_infeasibility(j) > 0.0) return false;
        return true;
    }

    termination limit_reached(const budget& time) const {
        if (stats.iterations >= opt.lim.iteration_limit) return termination::iteration_limit;
        if (time.stop_requested()) return termination::interrupted;
        if (time.expired()) return termination::time_limit; // every iteration: one can take seconds on large LPs
        return termination::not_solved;
    }
};

} // namespace scanplan::lp::detail
