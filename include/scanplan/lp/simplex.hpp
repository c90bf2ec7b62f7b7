// simplex_solver: a bounded revised simplex (primal phases 1 and 2, and dual)
// on sparse data, incremental (add rows/columns, change bounds, resolve warm).
#pragma once

#include "../core/budget.hpp"
#include "../core/error.hpp"
#include "../core/limits.hpp"
#include "../core/status.hpp"
#include "../core/tolerances.hpp"
#include "basis.hpp"
#include "detail/basis_factor.hpp"
#include "detail/scaling.hpp"
#include "detail/simplex_basis.hpp"
#include "detail/simplex_driver.hpp"
#include "detail/simplex_state.hpp"
#include "lp_problem.hpp"
#include "simplex_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::lp {

/// Revised simplex over  min/max c'x  s.t.  row_lower <= Ax <= row_upper,
/// col_lower <= x <= col_upper  (integrality is ignored here).
///
/// Internally the rows get logical variables r = Ax, so every variable is
/// bounded the same way and a basis is any m of the n + m columns of [A -I].
/// Compute, status, query: `solve()` then `status()`, `objective()`, `primal()`...
/// Between solves the problem may change; the next solve starts from the
/// current basis (dual simplex after bound changes and new rows).
class simplex_solver {
public:
    simplex_solver() = default;
    explicit simplex_solver(const lp_problem& p, simplex_options options = {}) {
        st_.opt = std::move(options);
        load(p);
    }

    simplex_options& options() { return st_.opt; }
    const simplex_options& options() const { return st_.opt; }

    /// Replaces the problem; the basis becomes the slack basis.
    void load(const lp_problem& p) {
        p.validate();
        st_.n = p.num_cols();
        st_.m = p.num_rows();
        st_.sense = p.sense == objective_sense::maximize ? -1.0 : 1.0;
        st_.offset = p.objective_offset;
        st_.col.assign(static_cast<std::size_t>(st_.n), {});
        for (int j = 0; j < st_.n; ++j)
            for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k)
                if (std::abs(p.matrix.value[k]) > 0.0) st_.col[j].emplace_back(p.matrix.index[k], p.matrix.value[k]);
        if (st_.opt.scale)
            detail::geometric_scaling(st_.col, st_.m, st_.rowscale, st_.colscale);
        else {
            st_.rowscale.assign(st_.m, 1.0);
            st_.colscale.assign(st_.n, 1.0);
        }
        for (int j = 0; j < st_.n; ++j)
            for (auto& [i, v] : st_.col[j]) v *= st_.rowscale[i] * st_.colscale[j];
        const auto total = static_cast<std::size_t>(st_.n + st_.m);
        st_.lo.resize(total);
        st_.up.resize(total);
        st_.cost.assign(total, 0.0);
        for (int j = 0; j < st_.n; ++j) {
            st_.lo[j] = p.col_lower[j] / st_.colscale[j];
            st_.up[j] = p.col_upper[j] / st_.colscale[j];
            st_.cost[j] = st_.sense * p.cost[j] * st_.colscale[j];
        }
        for (int i = 0; i < st_.m; ++i) {
            st_.lo[st_.n + i] = p.row_lower[i] * st_.rowscale[i];
            st_.up[st_.n + i] = p.row_upper[i] * st_.rowscale[i];
        }
        st_.rows_valid = false;
        st_.slack_basis();
        st_.status = termination::not_solved;
    }

    int num_rows() const { return st_.m; }
    int num_cols() const { return st_.n; }

    // ---- incremental changes ------------------------------------------------

    /// Appends the row lower <= sum vals[k] x[cols[k]] <= upper; its logical
    /// enters the basis, so the current basis stays valid and dual feasible.
    int add_row(double lower, double upper, std::span<const int> cols, std::span<const double> vals) {
        if (cols.size() != vals.size()) throw invalid_argument("simplex.add_row", "cols and vals differ in length");
        if (std::isnan(lower) || std::isnan(upper) || lower == inf || upper == -inf)
            throw invalid_argument("simplex.add_row", "invalid row bounds");
        double amin = HUGE_VAL, amax = 0.0;
        for (std::size_t k = 0; k < cols.size(); ++k) {
            if (cols[k] < 0 || cols[k] >= st_.n)
                throw invalid_argument("simplex.add_row", "column " + std::to_string(cols[k]) + " out of range");
            if (!std::isfinite(vals[k])) throw invalid_argument("simplex.add_row", "non-finite coefficient");
            const double a = std::abs(vals[k]) * st_.colscale[cols[k]];
            if (a > 0) {
                amin = std::min(amin, a);
                amax = std::max(amax, a);
            }
        }
        const double r = st_.opt.scale ? detail::geometric_factor(amin, amax) : 1.0;
        const int i = st_.m;
        for (std::size_t k = 0; k < cols.size(); ++k)
            if (vals[k] != 0.0) st_.col[cols[k]].emplace_back(i, vals[k] * st_.colscale[cols[k]] * r);
        st_.rows_valid = false;
        st_.rowscale.push_back(r);
        st_.lo.push_back(lower * r);
        st_.up.push_back(upper * r);
        st_.cost.push_back(0.0);
        st_.stat.push_back(basis_status::basic);
        st_.x.push_back(0.0);
        st_.d.push_back(0.0);
        st_.devex.push_back(1.0);
        st_.head.push_back(st_.n + st_.m);
        st_.dse.push_back(1.0);
        ++st_.m;
        st_.need_refactor = true;
        return i;
    }

    /// Removes rows whose logical is basic (slack rows: their removal keeps
    /// the basis valid). Returns the new index of every old row (-1 when removed).
    /// Throws invalid_argument for a row whose logical is nonbasic.
    std::vector<int> remove_slack_rows(std::span<const int> rows) {
        std::vector<char> gone(st_.m, 0);
        for (int i : rows) {
            if (i < 0 || i >= st_.m) throw invalid_argument("simplex.index", "row " + std::to_string(i) + " out of range");
            if (st_.stat[st_.n + i] != basis_status::basic)
                throw invalid_argument("simplex.remove_rows", "row " + std::to_string(i) + " is not slack (its logical is nonbasic)");
            gone[i] = 1;
        }
        std::vector<int> map(st_.m, -1);
        int next = 0;
        for (int i = 0; i < st_.m; ++i)
            if (!gone[i]) map[i] = next++;
        if (next == st_.m) return map;
        for (auto& column : st_.col) {
            std::size_t w = 0;
            for (auto [i, a] : column)
                if (!gone[i]) column[w++] = {map[i], a};
            column.resize(w);
        }
        auto compact_vars = [&](auto& v) {
            std::size_t w = static_cast<std::size_t>(st_.n);
            for (int i = 0; i < st_.m; ++i)
                if (!gone[i]) v[w++] = v[static_cast<std::size_t>(st_.n + i)];
            v.resize(w);
        };
        compact_vars(st_.lo);
        compact_vars(st_.up);
        compact_vars(st_.cost);
        compact_vars(st_.stat);
        compact_vars(st_.x);
        compact_vars(st_.d);
        compact_vars(st_.devex);
        if (st_.work_cost.size() == static_cast<std::size_t>(st_.n + st_.m)) compact_vars(st_.work_cost);
        std::vector<int> head;
        std::vector<double> dse;
        for (int k = 0; k < st_.m; ++k) {
            const int j = st_.head[k];
            if (j >= st_.n && gone[j - st_.n]) continue;
            head.push_back(j >= st_.n ? st_.n + map[j - st_.n] : j);
            dse.push_back(k < static_cast<int>(st_.dse.size()) ? st_.dse[k] : 1.0);
        }
        st_.head = std::move(head);
        st_.dse = std::move(dse);
        std::vector<double> rs;
        for (int i = 0; i < st_.m; ++i)
            if (!gone[i]) rs.push_back(st_.rowscale[i]);
        st_.rowscale = std::move(rs);
        vec y(next);
        for (int i = 0; i < st_.m; ++i)
            if (!gone[i]) y[map[i]] = st_.y[i];
        st_.y = std::move(y);
        st_.m = next;
        st_.need_refactor = true;
        st_.rows_valid = false;
        return map;
    }

    /// Appends a column, nonbasic at its lower bound (its upper one when the
    /// lower is infinite, zero when free).
    int add_column(double c, double lower, double upper, std::span<const int> rows = {},
                   std::span<const double> vals = {}) {
        if (rows.size() != vals.size()) throw invalid_argument("simplex.add_column", "rows and vals differ in length");
        if (std::isnan(lower) || std::isnan(upper) || lower == inf || upper == -inf || !std::isfinite(c))
            throw invalid_argument("simplex.add_column", "invalid bounds or cost");
        double amin = HUGE_VAL, amax = 0.0;
        for (std::size_t k = 0; k < rows.size(); ++k) {
            if (rows[k] < 0 || rows[k] >= st_.m)
                throw invalid_argument("simplex.add_column", "row " + std::to_string(rows[k]) + " out of range");
            if (!std::isfinite(vals[k])) throw invalid_argument("simplex.add_column", "non-finite coefficient");
            const double a = std::abs(vals[k]) * st_.rowscale[rows[k]];
            if (a > 0) {
                amin = std::min(amin, a);
                amax = std::max(amax, a);
            }
        }
        const double s = st_.opt.scale ? detail::geometric_factor(amin, amax) : 1.0;
        std::vector<std::pair<int, double>> column;
        for (std::size_t k = 0; k < rows.size(); ++k)
            if (vals[k] != 0.0) column.emplace_back(rows[k], vals[k] * st_.rowscale[rows[k]] * s);
        const int j = st_.n;
        st_.col.push_back(std::move(column));
        st_.rows_valid = false;
        st_.colscale.push_back(s);
        auto at = [j](auto& v) { return v.begin() + j; };
        st_.lo.insert(at(st_.lo), lower / s);
        st_.up.insert(at(st_.up), upper / s);
        st_.cost.insert(at(st_.cost), st_.sense * c * s);
        st_.stat.insert(at(st_.stat), basis_status::at_lower);
        st_.x.insert(at(st_.x), 0.0);
        st_.d.insert(at(st_.d), 0.0);
        st_.devex.insert(at(st_.devex), 1.0);
        for (int& h : st_.head)
            if (h >= st_.n) ++h;
        ++st_.n;
        st_.place_nonbasic(j);
        return j;
    }

    void set_col_bounds(int j, double lower, double upper) {
        check_col(j);
        if (std::isnan(lower) || std::isnan(upper) || lower == inf || upper == -inf)
            throw invalid_argument("simplex.bounds", "invalid bounds on column " + std::to_string(j));
        st_.lo[j] = lower / st_.colscale[j];
        st_.up[j] = upper / st_.colscale[j];
        if (st_.stat[j] != basis_status::basic) st_.place_nonbasic(j, st_.stat[j]);
    }

    void set_row_bounds(int i, double lower, double upper) {
        if (i < 0 || i >= st_.m) throw invalid_argument("simplex.index", "row " + std::to_string(i) + " out of range");
        if (std::isnan(lower) || std::isnan(upper) || lower == inf || upper == -inf)
            throw invalid_argument("simplex.bounds", "invalid bounds on row " + std::to_string(i));
        st_.lo[st_.n + i] = lower * st_.rowscale[i];
        st_.up[st_.n + i] = upper * st_.rowscale[i];
        if (st_.stat[st_.n + i] != basis_status::basic) st_.place_nonbasic(st_.n + i, st_.stat[st_.n + i]);
    }

    void set_cost(int j, double c) {
        check_col(j);
        if (!std::isfinite(c)) throw invalid_argument("simplex.cost", "non-finite cost");
        st_.cost[j] = st_.sense * c * st_.colscale[j];
    }

    double col_lower(int j) const { return st_.lo[j] * st_.colscale[j]; }
    double col_upper(int j) const { return st_.up[j] * st_.colscale[j]; }
    double row_lower(int i) const { return st_.lo[st_.n + i] / st_.rowscale[i]; }
    double row_upper(int i) const { return st_.up[st_.n + i] / st_.rowscale[i]; }
    double cost(int j) const { return st_.sense * st_.cost[j] / st_.colscale[j]; }

    // ---- basis ----------------------------------------------------------------

    basis get_basis() const {
        basis b;
        b.col_status.assign(st_.stat.begin(), st_.stat.begin() + st_.n);
        b.row_status.assign(st_.stat.begin() + st_.n, st_.stat.end());
        return b;
    }

    /// Installs a basis (e.g. a snapshot taken with get_basis()). Statuses that
    /// name an infinite bound are moved to a finite one.
    void set_basis(const basis& b) {
        if (static_cast<int>(b.col_status.size()) != st_.n || static_cast<int>(b.row_status.size()) != st_.m)
            throw invalid_argument("simplex.basis_size", "basis has " + std::to_string(b.col_status.size()) +
                                                             " columns and " + std::to_string(b.row_status.size()) +
                                                             " rows, the problem " + std::to_string(st_.n) + " and " +
                                                             std::to_string(st_.m));
        if (b.basic_count() != st_.m)
            throw invalid_argument("simplex.basis_count", "basis has " + std::to_string(b.basic_count()) +
                                                              " basic variables, expected " + std::to_string(st_.m));
        std::copy(b.col_status.begin(), b.col_status.end(), st_.stat.begin());
        std::copy(b.row_status.begin(), b.row_status.end(), st_.stat.begin() + st_.n);
        st_.head.clear();
        for (int j = 0; j < st_.n + st_.m; ++j) {
            if (st_.stat[j] == basis_status::basic)
                st_.head.push_back(j);
            else
                st_.place_nonbasic(j, st_.stat[j]);
        }
        st_.need_refactor = true;
        std::fill(st_.dse.begin(), st_.dse.end(), 1.0);
    }

    // ---- tableau access (for cutting planes) ------------------------------------

    /// Variable basic at basis position `position`: j < num_cols() is column j,
    /// num_cols() + i is the logical of row i (its value is the row activity).
    int basic_variable(int position) const { return st_.head[position]; }
    bool is_basic(int var) const { return st_.stat[var] == basis_status::basic; }
    basis_status variable_status(int var) const { return st_.stat[var]; }

    /// Row `position` of the simplex tableau in unscaled variables:
    /// v_k + sum_j coef[j] v_j = 0 over nonbasic j, where v is the vector of
    /// the num_cols() columns followed by the num_rows() row activities and k
    /// the basic variable; coef has num_cols() + num_rows() entries (0 for basics).
    void tableau_row(int position, std::vector<double>& coef) const {
        const vec rho = detail::btran_unit(st_, position);
        coef.assign(static_cast<std::size_t>(st_.n + st_.m), 0.0);
        const double sk = st_.var_scale(st_.head[position]);
        for (int j = 0; j < st_.n + st_.m; ++j) {
            if (st_.stat[j] == basis_status::basic) continue;
            const double a = st_.dot_column(j, rho);
            if (a != 0.0) coef[j] = a * sk / st_.var_scale(j);
        }
    }

    /// g_j += sum_i w_i a_ij over all rows (unscaled A); g has num_cols() entries.
    void add_row_combination(std::span<const double> w, std::vector<double>& g) const {
        for (int j = 0; j < st_.n; ++j) {
            double s = 0.0;
            for (auto [i, a] : st_.col[j])
                if (w[i] != 0.0) s += w[i] * a / st_.rowscale[i];
            if (s != 0.0) g[j] += s / st_.colscale[j];
        }
    }

    /// Value of variable `var` (column or row activity), unscaled.
    double variable_value(int var) const { return st_.x[var] * st_.var_scale(var); }
    double variable_lower(int var) const { return st_.lo[var] * st_.var_scale(var); }
    double variable_upper(int var) const { return st_.up[var] * st_.var_scale(var); }

    // ---- solve ------------------------------------------------------------------

    termination solve() {
        const stopwatch clock;
        const budget time = st_.opt.lim.time;
        st_.stats = {};
        st_.work_cost = st_.cost;
        st_.perturbed = false;
        const tolerances tol = st_.opt.tol; // run_simplex may tighten them for its unscaled check
        try {
            st_.status = detail::run_simplex(st_, time);
        } catch (const detail::singular_basis&) {
            st_.status = termination::numerical_error;
            st_.need_refactor = true;
        } catch (const detail::factor_interrupted&) {
            st_.status = time.stop_requested() ? termination::interrupted : termination::time_limit;
            st_.need_refactor = true;
        }
        st_.opt.tol = tol;
        if (st_.perturbed) st_.work_cost = st_.cost;
        st_.stats.seconds = clock.elapsed_s();
        return st_.status;
    }

    termination status() const { return st_.status; }
    const simplex_statistics& statistics() const { return st_.stats; }
    std::int64_t iterations() const { return st_.stats.iterations; }

    /// Objective value c'x + offset of the current point (optimal after an
    /// optimal solve), in the problem's own sense.
    double objective() const {
        double z = 0.0;
        for (int j = 0; j < st_.n; ++j) z += st_.cost[j] * st_.x[j];
        return st_.sense * z + st_.offset;
    }

    std::vector<double> primal() const {
        std::vector<double> v(st_.n);
        for (int j = 0; j < st_.n; ++j) v[j] = st_.x[j] * st_.colscale[j];
        return v;
    }
    double primal(int j) const { return st_.x[j] * st_.colscale[j]; }

    std::vector<double> row_activity() const {
        std::vector<double> v(st_.m);
        for (int i = 0; i < st_.m; ++i) v[i] = st_.x[st_.n + i] / st_.rowscale[i];
        return v;
    }

    /// Row duals y with reduced costs c - A'y, signed for the problem's sense
    /// (for a minimization, y_i >= 0 at an active lower row bound).
    std::vector<double> row_duals() const {
        std::vector<double> v(st_.m);
        for (int i = 0; i < st_.m; ++i) v[i] = st_.sense * st_.y[i] * st_.rowscale[i];
        return v;
    }

    std::vector<double> reduced_costs() const {
        std::vector<double> v(st_.n);
        for (int j = 0; j < st_.n; ++j) v[j] = st_.stat[j] == basis_status::basic ? 0.0 : st_.sense * st_.d[j] / st_.colscale[j];
        return v;
    }

    /// The internal state (scaled problem, basis, pricing weights, factor): for tests and
    /// diagnostics that check the simplex's invariants; not an interface to build on.
    const detail::simplex_state& internal_state() const { return st_; }

private:
    using vec = detail::vec;

    void check_col(int j) const {
        if (j < 0 || j >= st_.n) throw invalid_argument("simplex.index", "column " + std::to_string(j) + " out of range");
    }

    detail::simplex_state st_; ///< the problem, the basis and the counts; the simplex's parts work on it
};

} // namespace scanplan::lp
