// simplex_solver: a bounded revised simplex (primal phases 1 and 2, and dual)
// on sparse data, incremental (add rows/columns, change bounds, resolve warm).
#pragma once

#include "../core/error.hpp"
#include "../core/limits.hpp"
#include "../core/status.hpp"
#include "../core/tolerances.hpp"
#include "basis.hpp"
#include "detail/basis_factor.hpp"
#include "detail/scaling.hpp"
#include "lp_problem.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::lp {

enum class simplex_algorithm {
    automatic, ///< dual simplex when the basis is dual feasible (after bound flips), else primal
    primal,    ///< primal simplex only (phase 1 and 2)
};

struct simplex_options {
    tolerances tol{};
    limits lim{};
    simplex_algorithm algorithm = simplex_algorithm::automatic;
    bool scale = true;
    int refactor_interval = 100; ///< basis updates between fresh LU factorizations
    int stall_before_perturbation = 30; ///< degenerate primal steps in a row before costs are perturbed
    unsigned seed = 20240611u;           ///< seed of the cost perturbation (same seed, same pivots)
};

struct simplex_statistics {
    std::int64_t iterations = 0; ///< pivots and primal bound flips of the last solve()
    std::int64_t primal_iterations = 0;
    std::int64_t dual_iterations = 0;
    std::int64_t bound_flips = 0;
    std::int64_t factorizations = 0;
    std::int64_t basis_repairs = 0;
    double seconds = 0.0;
};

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
    explicit simplex_solver(const lp_problem& p, simplex_options options = {}) : opt_(std::move(options)) { load(p); }

    simplex_options& options() { return opt_; }
    const simplex_options& options() const { return opt_; }

    /// Replaces the problem; the basis becomes the slack basis.
    void load(const lp_problem& p) {
        p.validate();
        n_ = p.num_cols();
        m_ = p.num_rows();
        sense_ = p.sense == objective_sense::maximize ? -1.0 : 1.0;
        offset_ = p.objective_offset;
        col_.assign(static_cast<std::size_t>(n_), {});
        for (int j = 0; j < n_; ++j)
            for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k)
                if (std::abs(p.matrix.value[k]) > 0.0) col_[j].emplace_back(p.matrix.index[k], p.matrix.value[k]);
        if (opt_.scale)
            detail::geometric_scaling(col_, m_, rowscale_, colscale_);
        else {
            rowscale_.assign(m_, 1.0);
            colscale_.assign(n_, 1.0);
        }
        for (int j = 0; j < n_; ++j)
            for (auto& [i, v] : col_[j]) v *= rowscale_[i] * colscale_[j];
        const auto total = static_cast<std::size_t>(n_ + m_);
        lo_.resize(total);
        up_.resize(total);
        cost_.assign(total, 0.0);
        for (int j = 0; j < n_; ++j) {
            lo_[j] = p.col_lower[j] / colscale_[j];
            up_[j] = p.col_upper[j] / colscale_[j];
            cost_[j] = sense_ * p.cost[j] * colscale_[j];
        }
        for (int i = 0; i < m_; ++i) {
            lo_[n_ + i] = p.row_lower[i] * rowscale_[i];
            up_[n_ + i] = p.row_upper[i] * rowscale_[i];
        }
        rows_valid_ = false;
        slack_basis();
        status_ = termination::not_solved;
    }

    int num_rows() const { return m_; }
    int num_cols() const { return n_; }

    // ---- incremental changes ------------------------------------------------

    /// Appends the row lower <= sum vals[k] x[cols[k]] <= upper; its logical
    /// enters the basis, so the current basis stays valid and dual feasible.
    int add_row(double lower, double upper, std::span<const int> cols, std::span<const double> vals) {
        if (cols.size() != vals.size()) throw invalid_argument("simplex.add_row", "cols and vals differ in length");
        if (std::isnan(lower) || std::isnan(upper) || lower == inf || upper == -inf)
            throw invalid_argument("simplex.add_row", "invalid row bounds");
        double amin = HUGE_VAL, amax = 0.0;
        for (std::size_t k = 0; k < cols.size(); ++k) {
            if (cols[k] < 0 || cols[k] >= n_)
                throw invalid_argument("simplex.add_row", "column " + std::to_string(cols[k]) + " out of range");
            if (!std::isfinite(vals[k])) throw invalid_argument("simplex.add_row", "non-finite coefficient");
            const double a = std::abs(vals[k]) * colscale_[cols[k]];
            if (a > 0) {
                amin = std::min(amin, a);
                amax = std::max(amax, a);
            }
        }
        const double r = opt_.scale ? detail::geometric_factor(amin, amax) : 1.0;
        const int i = m_;
        for (std::size_t k = 0; k < cols.size(); ++k)
            if (vals[k] != 0.0) col_[cols[k]].emplace_back(i, vals[k] * colscale_[cols[k]] * r);
        rows_valid_ = false;
        rowscale_.push_back(r);
        lo_.push_back(lower * r);
        up_.push_back(upper * r);
        cost_.push_back(0.0);
        stat_.push_back(basis_status::basic);
        x_.push_back(0.0);
        d_.push_back(0.0);
        devex_.push_back(1.0);
        head_.push_back(n_ + m_);
        dse_.push_back(1.0);
        ++m_;
        need_refactor_ = true;
        return i;
    }

    /// Removes rows whose logical is basic (slack rows: their removal keeps
    /// the basis valid). Returns the new index of every old row (-1 when removed).
    /// Throws invalid_argument for a row whose logical is nonbasic.
    std::vector<int> remove_slack_rows(std::span<const int> rows) {
        std::vector<char> gone(m_, 0);
        for (int i : rows) {
            if (i < 0 || i >= m_) throw invalid_argument("simplex.index", "row " + std::to_string(i) + " out of range");
            if (stat_[n_ + i] != basis_status::basic)
                throw invalid_argument("simplex.remove_rows", "row " + std::to_string(i) + " is not slack (its logical is nonbasic)");
            gone[i] = 1;
        }
        std::vector<int> map(m_, -1);
        int next = 0;
        for (int i = 0; i < m_; ++i)
            if (!gone[i]) map[i] = next++;
        if (next == m_) return map;
        for (auto& column : col_) {
            std::size_t w = 0;
            for (auto [i, a] : column)
                if (!gone[i]) column[w++] = {map[i], a};
            column.resize(w);
        }
        auto compact_vars = [&](auto& v) {
            std::size_t w = static_cast<std::size_t>(n_);
            for (int i = 0; i < m_; ++i)
                if (!gone[i]) v[w++] = v[static_cast<std::size_t>(n_ + i)];
            v.resize(w);
        };
        compact_vars(lo_);
        compact_vars(up_);
        compact_vars(cost_);
        compact_vars(stat_);
        compact_vars(x_);
        compact_vars(d_);
        compact_vars(devex_);
        if (work_cost_.size() == static_cast<std::size_t>(n_ + m_)) compact_vars(work_cost_);
        std::vector<int> head;
        std::vector<double> dse;
        for (int k = 0; k < m_; ++k) {
            const int j = head_[k];
            if (j >= n_ && gone[j - n_]) continue;
            head.push_back(j >= n_ ? n_ + map[j - n_] : j);
            dse.push_back(k < static_cast<int>(dse_.size()) ? dse_[k] : 1.0);
        }
        head_ = std::move(head);
        dse_ = std::move(dse);
        std::vector<double> rs;
        for (int i = 0; i < m_; ++i)
            if (!gone[i]) rs.push_back(rowscale_[i]);
        rowscale_ = std::move(rs);
        vec y(next);
        for (int i = 0; i < m_; ++i)
            if (!gone[i]) y[map[i]] = y_[i];
        y_ = std::move(y);
        m_ = next;
        need_refactor_ = true;
        rows_valid_ = false;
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
            if (rows[k] < 0 || rows[k] >= m_)
                throw invalid_argument("simplex.add_column", "row " + std::to_string(rows[k]) + " out of range");
            if (!std::isfinite(vals[k])) throw invalid_argument("simplex.add_column", "non-finite coefficient");
            const double a = std::abs(vals[k]) * rowscale_[rows[k]];
            if (a > 0) {
                amin = std::min(amin, a);
                amax = std::max(amax, a);
            }
        }
        const double s = opt_.scale ? detail::geometric_factor(amin, amax) : 1.0;
        std::vector<std::pair<int, double>> column;
        for (std::size_t k = 0; k < rows.size(); ++k)
            if (vals[k] != 0.0) column.emplace_back(rows[k], vals[k] * rowscale_[rows[k]] * s);
        const int j = n_;
        col_.push_back(std::move(column));
        rows_valid_ = false;
        colscale_.push_back(s);
        auto at = [j](auto& v) { return v.begin() + j; };
        lo_.insert(at(lo_), lower / s);
        up_.insert(at(up_), upper / s);
        cost_.insert(at(cost_), sense_ * c * s);
        stat_.insert(at(stat_), basis_status::at_lower);
        x_.insert(at(x_), 0.0);
        d_.insert(at(d_), 0.0);
        devex_.insert(at(devex_), 1.0);
        for (int& h : head_)
            if (h >= n_) ++h;
        ++n_;
        place_nonbasic(j);
        return j;
    }

    void set_col_bounds(int j, double lower, double upper) {
        check_col(j);
        if (std::isnan(lower) || std::isnan(upper) || lower == inf || upper == -inf)
            throw invalid_argument("simplex.bounds", "invalid bounds on column " + std::to_string(j));
        lo_[j] = lower / colscale_[j];
        up_[j] = upper / colscale_[j];
        if (stat_[j] != basis_status::basic) place_nonbasic(j, stat_[j]);
    }

    void set_row_bounds(int i, double lower, double upper) {
        if (i < 0 || i >= m_) throw invalid_argument("simplex.index", "row " + std::to_string(i) + " out of range");
        if (std::isnan(lower) || std::isnan(upper) || lower == inf || upper == -inf)
            throw invalid_argument("simplex.bounds", "invalid bounds on row " + std::to_string(i));
        lo_[n_ + i] = lower * rowscale_[i];
        up_[n_ + i] = upper * rowscale_[i];
        if (stat_[n_ + i] != basis_status::basic) place_nonbasic(n_ + i, stat_[n_ + i]);
    }

    void set_cost(int j, double c) {
        check_col(j);
        if (!std::isfinite(c)) throw invalid_argument("simplex.cost", "non-finite cost");
        cost_[j] = sense_ * c * colscale_[j];
    }

    double col_lower(int j) const { return lo_[j] * colscale_[j]; }
    double col_upper(int j) const { return up_[j] * colscale_[j]; }
    double row_lower(int i) const { return lo_[n_ + i] / rowscale_[i]; }
    double row_upper(int i) const { return up_[n_ + i] / rowscale_[i]; }
    double cost(int j) const { return sense_ * cost_[j] / colscale_[j]; }

    // ---- basis ----------------------------------------------------------------

    basis get_basis() const {
        basis b;
        b.col_status.assign(stat_.begin(), stat_.begin() + n_);
        b.row_status.assign(stat_.begin() + n_, stat_.end());
        return b;
    }

    /// Installs a basis (e.g. a snapshot taken with get_basis()). Statuses that
    /// name an infinite bound are moved to a finite one.
    void set_basis(const basis& b) {
        if (static_cast<int>(b.col_status.size()) != n_ || static_cast<int>(b.row_status.size()) != m_)
            throw invalid_argument("simplex.basis_size", "basis has " + std::to_string(b.col_status.size()) +
                                                             " columns and " + std::to_string(b.row_status.size()) +
                                                             " rows, the problem " + std::to_string(n_) + " and " +
                                                             std::to_string(m_));
        if (b.basic_count() != m_)
            throw invalid_argument("simplex.basis_count", "basis has " + std::to_string(b.basic_count()) +
                                                              " basic variables, expected " + std::to_string(m_));
        std::copy(b.col_status.begin(), b.col_status.end(), stat_.begin());
        std::copy(b.row_status.begin(), b.row_status.end(), stat_.begin() + n_);
        head_.clear();
        for (int j = 0; j < n_ + m_; ++j) {
            if (stat_[j] == basis_status::basic)
                head_.push_back(j);
            else
                place_nonbasic(j, stat_[j]);
        }
        need_refactor_ = true;
        std::fill(dse_.begin(), dse_.end(), 1.0);
    }

    // ---- tableau access (for cutting planes) ------------------------------------

    /// Variable basic at basis position `position`: j < num_cols() is column j,
    /// num_cols() + i is the logical of row i (its value is the row activity).
    int basic_variable(int position) const { return head_[position]; }
    bool is_basic(int var) const { return stat_[var] == basis_status::basic; }
    basis_status variable_status(int var) const { return stat_[var]; }

    /// Row `position` of the simplex tableau in unscaled variables:
    /// v_k + sum_j coef[j] v_j = 0 over nonbasic j, where v is the vector of
    /// the num_cols() columns followed by the num_rows() row activities and k
    /// the basic variable; coef has num_cols() + num_rows() entries (0 for basics).
    void tableau_row(int position, std::vector<double>& coef) const {
        vec rho = vec::Zero(m_);
        rho[position] = 1.0;
        factor_.btran(rho);
        coef.assign(static_cast<std::size_t>(n_ + m_), 0.0);
        const double sk = var_scale(head_[position]);
        for (int j = 0; j < n_ + m_; ++j) {
            if (stat_[j] == basis_status::basic) continue;
            const double a = dot_column(j, rho);
            if (a != 0.0) coef[j] = a * sk / var_scale(j);
        }
    }

    /// g_j += sum_i w_i a_ij over all rows (unscaled A); g has num_cols() entries.
    void add_row_combination(std::span<const double> w, std::vector<double>& g) const {
        for (int j = 0; j < n_; ++j) {
            double s = 0.0;
            for (auto [i, a] : col_[j])
                if (w[i] != 0.0) s += w[i] * a / rowscale_[i];
            if (s != 0.0) g[j] += s / colscale_[j];
        }
    }

    /// Value of variable `var` (column or row activity), unscaled.
    double variable_value(int var) const { return x_[var] * var_scale(var); }
    double variable_lower(int var) const { return lo_[var] * var_scale(var); }
    double variable_upper(int var) const { return up_[var] * var_scale(var); }

    // ---- solve ------------------------------------------------------------------

    termination solve() {
        const stopwatch clock;
        const budget time = opt_.lim.time;
        stats_ = {};
        work_cost_ = cost_;
        perturbed_ = false;
        try {
            status_ = run(time);
        } catch (const singular_basis&) {
            status_ = termination::numerical_error;
            need_refactor_ = true;
        }
        if (perturbed_) work_cost_ = cost_;
        stats_.seconds = clock.elapsed_s();
        return status_;
    }

    termination status() const { return status_; }
    const simplex_statistics& statistics() const { return stats_; }
    std::int64_t iterations() const { return stats_.iterations; }

    /// Objective value c'x + offset of the current point (optimal after an
    /// optimal solve), in the problem's own sense.
    double objective() const {
        double z = 0.0;
        for (int j = 0; j < n_; ++j) z += cost_[j] * x_[j];
        return sense_ * z + offset_;
    }

    std::vector<double> primal() const {
        std::vector<double> v(n_);
        for (int j = 0; j < n_; ++j) v[j] = x_[j] * colscale_[j];
        return v;
    }
    double primal(int j) const { return x_[j] * colscale_[j]; }

    std::vector<double> row_activity() const {
        std::vector<double> v(m_);
        for (int i = 0; i < m_; ++i) v[i] = x_[n_ + i] / rowscale_[i];
        return v;
    }

    /// Row duals y with reduced costs c - A'y, signed for the problem's sense
    /// (for a minimization, y_i >= 0 at an active lower row bound).
    std::vector<double> row_duals() const {
        std::vector<double> v(m_);
        for (int i = 0; i < m_; ++i) v[i] = sense_ * y_[i] * rowscale_[i];
        return v;
    }

    std::vector<double> reduced_costs() const {
        std::vector<double> v(n_);
        for (int j = 0; j < n_; ++j) v[j] = stat_[j] == basis_status::basic ? 0.0 : sense_ * d_[j] / colscale_[j];
        return v;
    }

private:
    using vec = Eigen::VectorXd;
    struct singular_basis {}; ///< thrown inside solve() when a basis cannot be repaired

    // ---- row access: a row-wise copy of the structural matrix, rebuilt after changes
    void ensure_rows() {
        if (rows_valid_ && static_cast<int>(row_.size()) == m_) return;
        row_.assign(static_cast<std::size_t>(m_), {});
        row_nnz_ = 0;
        for (int j = 0; j < n_; ++j)
            for (auto [i, a] : col_[j]) row_[i].emplace_back(j, a), ++row_nnz_;
        rows_valid_ = true;
    }

    // ---- column access (structural j < n_, logical n_ + i is -e_i) -----------
    double dot_column(int j, const vec& v) const {
        if (j >= n_) return -v[j - n_];
        double s = 0.0;
        for (auto [i, a] : col_[j]) s += a * v[i];
        return s;
    }
    void add_column_to(int j, double scale, vec& v) const {
        if (j >= n_) {
            v[j - n_] -= scale;
            return;
        }
        for (auto [i, a] : col_[j]) v[i] += scale * a;
    }
    vec column(int j) const {
        vec v = vec::Zero(m_);
        add_column_to(j, 1.0, v);
        return v;
    }

    /// Unscaled value = var_scale * internal value.
    double var_scale(int j) const { return j < n_ ? colscale_[j] : 1.0 / rowscale_[j - n_]; }

    void check_col(int j) const {
        if (j < 0 || j >= n_) throw invalid_argument("simplex.index", "column " + std::to_string(j) + " out of range");
    }
    bool is_fixed(int j) const { return lo_[j] == up_[j]; }
    bool is_boxed(int j) const { return std::isfinite(lo_[j]) && std::isfinite(up_[j]); }

    /// Puts nonbasic variable j on a bound consistent with `want` (or the
    /// nearest finite one), and sets its value.
    void place_nonbasic(int j, basis_status want = basis_status::at_lower) {
        const bool has_lo = std::isfinite(lo_[j]), has_up = std::isfinite(up_[j]);
        basis_status s;
        if (want == basis_status::at_upper && has_up)
            s = basis_status::at_upper;
        else if (want == basis_status::at_lower && has_lo)
            s = basis_status::at_lower;
        else if (stat_[j] == basis_status::at_upper && has_up)
            s = basis_status::at_upper;
        else if (has_lo)
            s = basis_status::at_lower;
        else if (has_up)
            s = basis_status::at_upper;
        else
            s = basis_status::at_zero;
        if (is_fixed(j)) s = basis_status::at_lower;
        stat_[j] = s;
        x_[j] = s == basis_status::at_lower ? lo_[j] : s == basis_status::at_upper ? up_[j] : 0.0;
    }

    void slack_basis() {
        const auto total = static_cast<std::size_t>(n_ + m_);
        stat_.assign(total, basis_status::at_lower);
        x_.assign(total, 0.0);
        d_.assign(total, 0.0);
        devex_.assign(total, 1.0);
        y_ = vec::Zero(m_);
        head_.resize(m_);
        for (int j = 0; j < n_; ++j) {
            stat_[j] = basis_status::at_lower;
            place_nonbasic(j, std::abs(lo_[j]) <= std::abs(up_[j]) ? basis_status::at_lower : basis_status::at_upper);
        }
        for (int i = 0; i < m_; ++i) {
            stat_[n_ + i] = basis_status::basic;
            head_[i] = n_ + i;
        }
        dse_.assign(m_, 1.0);
        need_refactor_ = true;
    }

    // ---- factorization ----------------------------------------------------------
    void refactor() {
        ++stats_.factorizations;
        auto build = [&] {
            std::vector<Eigen::Triplet<double>> t;
            for (int k = 0; k < m_; ++k) {
                const int j = head_[k];
                if (j >= n_)
                    t.emplace_back(j - n_, k, -1.0);
                else
                    for (auto [i, a] : col_[j]) t.emplace_back(i, k, a);
            }
            detail::basis_factor::sparse b(m_, m_);
            b.setFromTriplets(t.begin(), t.end());
            b.makeCompressed();
            return b;
        };
        auto b = build();
        if (!factor_.factorize(b, factor_accuracy)) {
            // Singular basis: keep a maximal independent set, fill with logicals.
            ++stats_.basis_repairs;
            auto [keep, rows] = detail::basis_factor::independent_columns(b, singular_threshold);
            std::vector<char> kept(m_, 0);
            for (int k : keep) kept[k] = 1;
            std::size_t next = 0;
            for (int k = 0; k < m_; ++k) {
                if (kept[k]) continue;
                const int out = head_[k];
                stat_[out] = basis_status::at_lower;
                place_nonbasic(out, std::abs(x_[out] - lo_[out]) <= std::abs(x_[out] - up_[out])
                                        ? basis_status::at_lower
                                        : basis_status::at_upper);
                const int in = n_ + rows[next++];
                head_[k] = in;
                stat_[in] = basis_status::basic;
            }
            std::fill(dse_.begin(), dse_.end(), 1.0);
            b = build();
            if (!factor_.factorize(b, factor_accuracy)) throw singular_basis{};
        }
        need_refactor_ = false;
    }

    void compute_primal() {
        vec rhs = vec::Zero(m_);
        for (int j = 0; j < n_ + m_; ++j)
            if (stat_[j] != basis_status::basic && x_[j] != 0.0) add_column_to(j, -x_[j], rhs);
        factor_.ftran(rhs);
        for (int i = 0; i < m_; ++i) x_[head_[i]] = rhs[i];
    }

    void compute_duals(const std::vector<double>& c) {
        vec cb(m_);
        for (int i = 0; i < m_; ++i) cb[i] = c[head_[i]];
        factor_.btran(cb);
        y_ = cb;
        for (int j = 0; j < n_ + m_; ++j) d_[j] = stat_[j] == basis_status::basic ? 0.0 : c[j] - dot_column(j, y_);
    }

    double primal_infeasibility(int j) const {
        const double t = opt_.tol.primal_feasibility;
        if (x_[j] < lo_[j] - t) return lo_[j] - x_[j];
        if (x_[j] > up_[j] + t) return x_[j] - up_[j];
        return 0.0;
    }
    bool primal_feasible() const {
        for (int i = 0; i < m_; ++i)
            if (primal_infeasibility(head_[i]) > 0.0) return false;
        return true;
    }
    /// Dual infeasibility of nonbasic j (0 when its reduced cost has the right sign).
    double dual_infeasibility(int j) const {
        const double t = opt_.tol.dual_feasibility;
        if (stat_[j] == basis_status::basic || is_fixed(j)) return 0.0;
        const double dj = d_[j];
        switch (stat_[j]) {
        case basis_status::at_lower: return dj < -t ? -dj : 0.0;
        case basis_status::at_upper: return dj > t ? dj : 0.0;
        case basis_status::at_zero: return std::abs(dj) > t ? std::abs(dj) : 0.0;
        default: return 0.0;
        }
    }
    bool dual_feasible() const {
        for (int j = 0; j < n_ + m_; ++j)
            if (dual_infeasibility(j) > 0.0) return false;
        return true;
    }
    /// Moves boxed nonbasic variables to the bound their reduced cost prefers;
    /// returns true if any moved (the primal values then need recomputing).
    bool flip_to_dual_feasible() {
        bool moved = false;
        for (int j = 0; j < n_ + m_; ++j) {
            if (stat_[j] == basis_status::basic || !is_boxed(j) || dual_infeasibility(j) == 0.0) continue;
            place_nonbasic(j, d_[j] < 0 ? basis_status::at_upper : basis_status::at_lower);
            moved = true;
        }
        return moved;
    }

    termination limit_reached(const budget& time) const {
        if (stats_.iterations >= opt_.lim.iteration_limit) return termination::iteration_limit;
        if (time.stop_requested()) return termination::interrupted;
        if (time.expired()) return termination::time_limit; // every iteration: one can take seconds on large LPs
        return termination::not_solved;
    }

    // ---- driver -------------------------------------------------------------------
    termination run(const budget& time) {
        for (int j = 0; j < n_ + m_; ++j) // crossed bounds: infeasible before any pivot
            if (lo_[j] > up_[j] + opt_.tol.primal_feasibility) return termination::infeasible;
        if (need_refactor_ || !factor_.valid() || factor_.size() != m_) refactor();
        compute_primal();
        for (int round = 0; round < max_rounds; ++round) {
            compute_duals(work_cost_);
            bool pf = primal_feasible();
            bool df = dual_feasible();
            if (pf && df) {
                if (!perturbed_) return termination::optimal;
                perturbed_ = false; // drop the perturbation and reoptimize with true costs
                work_cost_ = cost_;
                continue;
            }
            if (!df && opt_.algorithm != simplex_algorithm::primal && flip_to_dual_feasible()) {
                compute_primal();
                pf = primal_feasible();
                df = dual_feasible();
            }
            termination t;
            if (df && !pf && opt_.algorithm != simplex_algorithm::primal)
                t = dual(time);
            else
                t = primal(time);
            if (t != termination::optimal) {
                if (t == termination::infeasible || t == termination::unbounded || is_limit(t)) {
                    compute_duals(work_cost_);
                    return t;
                }
                return t;
            }
            refactor(); // verify on a fresh factorization
            compute_primal();
        }
        return termination::numerical_error;
    }

    // ---- primal simplex (phase 1: minimize the sum of infeasibilities) -------------
    termination primal(const budget& time) {
        std::fill(devex_.begin(), devex_.end(), 1.0);
        dse_valid_ = false;
        const double ptol = opt_.tol.primal_feasibility;
        const double pivtol = opt_.tol.pivot;
        std::vector<double> phase_cost(n_ + m_, 0.0);
        bool verified = false;
        int degenerate_run = 0;
        for (;;) {
            if (auto t = limit_reached(time); t != termination::not_solved) return t;
            if (factor_.updates() >= opt_.refactor_interval) {
                refactor();
                compute_primal();
            }
            bool phase1 = false;
            for (int i = 0; i < m_; ++i)
                if (primal_infeasibility(head_[i]) > 0.0) {
                    phase1 = true;
                    break;
                }
            if (phase1) {
                std::fill(phase_cost.begin(), phase_cost.end(), 0.0);
                for (int i = 0; i < m_; ++i) {
                    const int j = head_[i];
                    if (x_[j] < lo_[j] - ptol)
                        phase_cost[j] = -1.0;
                    else if (x_[j] > up_[j] + ptol)
                        phase_cost[j] = 1.0;
                }
                compute_duals(phase_cost);
            } else {
                compute_duals(work_cost_);
            }
            // Pricing (Devex).
            int q = -1;
            double best = 0.0;
            for (int j = 0; j < n_ + m_; ++j) {
                const double inf_j = dual_infeasibility(j);
                if (inf_j <= 0.0) continue;
                const double score = inf_j * inf_j / devex_[j];
                if (score > best) {
                    best = score;
                    q = j;
                }
            }
            if (q < 0) {
                if (!phase1) return termination::optimal;
                if (!verified) {
                    refactor();
                    compute_primal();
                    verified = true;
                    continue;
                }
                return termination::infeasible;
            }
            const double dir = d_[q] < 0 ? 1.0 : -1.0;
            vec alpha = column(q);
            factor_.ftran(alpha);

            // Harris ratio test, pass 1.
            double theta_max = inf;
            auto bound_for = [&](int i, double rate, double& bound) -> bool {
                const int j = head_[i];
                const double xv = x_[j];
                if (rate < 0) {
                    if (phase1 && xv > up_[j] + ptol)
                        bound = up_[j];
                    else if (phase1 && xv < lo_[j] - ptol)
                        return false;
                    else
                        bound = lo_[j];
                } else {
                    if (phase1 && xv < lo_[j] - ptol)
                        bound = lo_[j];
                    else if (phase1 && xv > up_[j] + ptol)
                        return false;
                    else
                        bound = up_[j];
                }
                return std::isfinite(bound);
            };
            for (int i = 0; i < m_; ++i) {
                if (std::abs(alpha[i]) <= pivtol) continue;
                const double rate = -dir * alpha[i];
                double bound;
                if (!bound_for(i, rate, bound)) continue;
                const double xv = x_[head_[i]];
                const double relaxed = rate < 0 ? (xv - bound + ptol) / -rate : (bound - xv + ptol) / rate;
                theta_max = std::min(theta_max, relaxed);
            }
            const double range = up_[q] - lo_[q];
            if (!std::isfinite(theta_max) && !std::isfinite(range)) {
                if (!verified) {
                    refactor();
                    compute_primal();
                    verified = true;
                    continue;
                }
                if (phase1) return termination::numerical_error;
                return termination::unbounded;
            }
            verified = false;
            int r = -1;
            double theta = 0.0, leave_bound = 0.0;
            if (range <= theta_max) {
                theta = range;
            } else {
                double best_alpha = 0.0;
                for (int i = 0; i < m_; ++i) {
                    if (std::abs(alpha[i]) <= pivtol) continue;
                    const double rate = -dir * alpha[i];
                    double bound;
                    if (!bound_for(i, rate, bound)) continue;
                    const double xv = x_[head_[i]];
                    const double exact = rate < 0 ? (xv - bound) / -rate : (bound - xv) / rate;
                    if (exact <= theta_max && std::abs(alpha[i]) > best_alpha) {
                        best_alpha = std::abs(alpha[i]);
                        r = i;
                        theta = std::max(exact, 0.0);
                        leave_bound = bound;
                    }
                }
            }
            // Perturb costs against stalling on degenerate vertices.
            degenerate_run = theta == 0.0 ? degenerate_run + 1 : 0;
            if (!phase1 && !perturbed_ && degenerate_run > opt_.stall_before_perturbation) perturb_costs();

            ++stats_.iterations;
            ++stats_.primal_iterations;
            x_[q] += dir * theta;
            if (theta != 0.0)
                for (int i = 0; i < m_; ++i) x_[head_[i]] -= dir * theta * alpha[i];
            if (r < 0) { // bound flip of the entering variable
                ++stats_.bound_flips;
                place_nonbasic(q, dir > 0 ? basis_status::at_upper : basis_status::at_lower);
                continue;
            }
            // Devex reference weights from the pivot row.
            const int leaving = head_[r];
            const double pivot = alpha[r];
            vec rho = vec::Zero(m_);
            rho[r] = 1.0;
            factor_.btran(rho);
            const double wq = devex_[q];
            for (int j = 0; j < n_ + m_; ++j) {
                if (stat_[j] == basis_status::basic || j == q) continue;
                const double a = dot_column(j, rho) / pivot;
                devex_[j] = std::max(devex_[j], a * a * wq);
            }
            devex_[leaving] = std::max(wq / (pivot * pivot), 1.0);
            if (devex_[leaving] > devex_reset) std::fill(devex_.begin(), devex_.end(), 1.0);

            stat_[leaving] = leave_bound == lo_[leaving] ? basis_status::at_lower : basis_status::at_upper;
            x_[leaving] = leave_bound;
            head_[r] = q;
            stat_[q] = basis_status::basic;
            factor_.update(r, alpha, opt_.tol.zero);
        }
    }

    void perturb_costs() {
        perturbed_ = true;
        std::mt19937 rng(opt_.seed + static_cast<unsigned>(stats_.iterations));
        std::uniform_real_distribution<double> u(0.5, 1.0);
        for (int j = 0; j < n_; ++j) {
            const double mag = perturbation * (1.0 + std::abs(cost_[j])) * u(rng);
            switch (stat_[j]) {
            case basis_status::at_lower: work_cost_[j] += mag; break;
            case basis_status::at_upper: work_cost_[j] -= mag; break;
            case basis_status::basic: work_cost_[j] += (u(rng) < 0.75 ? mag : -mag); break;
            default: break;
            }
        }
    }

    // ---- dual simplex with dual steepest edge and a bound-flipping ratio test ------
    termination dual(const budget& time) {
        if (!dse_valid_ || static_cast<int>(dse_.size()) != m_) dse_.assign(m_, 1.0);
        dse_valid_ = true;
        const double dtol = opt_.tol.dual_feasibility, pivtol = opt_.tol.pivot;
        bool verified = false;
        struct candidate {
            int j;
            double ratio, harris, abs_t;
        };
        std::vector<candidate> cands;
        std::vector<double> arow(n_ + m_, 0.0);
        std::vector<int> touched;           // the columns arow holds this iteration
        std::vector<char> in_row(n_, 0);
        for (;;) {
            if (auto t = limit_reached(time); t != termination::not_solved) return t;
            if (factor_.updates() >= opt_.refactor_interval) {
                refactor();
                compute_primal();
                compute_duals(work_cost_);
            }
            // Leaving row: largest infeasibility^2 / weight.
            int r = -1;
            double best = 0.0;
            for (int i = 0; i < m_; ++i) {
                const double inf_i = primal_infeasibility(head_[i]);
                if (inf_i <= 0.0) continue;
                const double score = inf_i * inf_i / dse_[i];
                if (score > best) {
                    best = score;
                    r = i;
                }
            }
            if (r < 0) return termination::optimal;
            const int leaving = head_[r];
            const bool to_lower = x_[leaving] < lo_[leaving];
            const double s = to_lower ? 1.0 : -1.0;
            const double delta = to_lower ? lo_[leaving] - x_[leaving] : x_[leaving] - up_[leaving];
            vec rho = vec::Zero(m_);
            rho[r] = 1.0;
            factor_.btran(rho);
            cands.clear();
            // Pivot row alpha_r = rho^T [A -I] on the nonbasic columns: row-wise
            // over the rows rho touches when that is cheaper (rho is often sparse).
            touched.clear();
            {
                ensure_rows();
                std::size_t work = 0;
                for (int i = 0; i < m_; ++i)
                    if (rho[i] != 0.0) work += row_[i].size() + 1;
                if (2 * work < row_nnz_ + static_cast<std::size_t>(m_)) {
                    for (int i = 0; i < m_; ++i) {
                        const double ri = rho[i];
                        if (ri == 0.0) continue;
                        for (auto [j, a] : row_[i]) {
                            if (!in_row[j]) in_row[j] = 1, arow[j] = 0.0, touched.push_back(j);
                            arow[j] += ri * a;
                        }
                        arow[n_ + i] = -ri;
                        touched.push_back(n_ + i);
                    }
                    for (int j : touched)
                        if (j < n_) in_row[j] = 0;
                } else {
                    for (int j = 0; j < n_ + m_; ++j)
                        if (stat_[j] != basis_status::basic) arow[j] = dot_column(j, rho), touched.push_back(j);
                }
            }
            for (int j : touched) {
                if (stat_[j] == basis_status::basic) continue;
                if (is_fixed(j)) continue;
                const double t = -s * arow[j];
                const double dj = d_[j];
                if (stat_[j] == basis_status::at_lower && t > pivtol)
                    cands.push_back({j, std::max(dj, 0.0) / t, (dj + dtol) / t, t});
                else if (stat_[j] == basis_status::at_upper && t < -pivtol)
                    cands.push_back({j, std::min(dj, 0.0) / t, (dj - dtol) / t, -t});
                else if (stat_[j] == basis_status::at_zero && std::abs(t) > pivtol)
                    cands.push_back({j, std::abs(dj) / std::abs(t), (std::abs(dj) + dtol) / std::abs(t), std::abs(t)});
            }
            auto recheck = [&]() -> bool {
                if (verified) return false;
                refactor();
                compute_primal();
                compute_duals(work_cost_);
                verified = true;
                return true;
            };
            if (cands.empty()) {
                if (recheck()) continue;
                return termination::infeasible;
            }
            // Walk the breakpoints: pass (flip) whole Harris groups of boxed
            // variables while the dual objective keeps improving. Each group
            // (the remaining candidates whose ratio is within the smallest
            // Harris bound among them) is partitioned to the front in one
            // scan; usually only one or two groups are looked at.
            double slope = delta;
            std::size_t k = 0, flips_end = 0;
            int q = -1;
            double q_ratio = 0.0;
            while (k < cands.size()) {
                double bound = inf;
                for (std::size_t g = k; g < cands.size(); ++g) bound = std::min(bound, cands[g].harris);
                auto mid = std::partition(cands.begin() + static_cast<std::ptrdiff_t>(k), cands.end(),
                                          [bound](const candidate& c) { return c.ratio <= bound; });
                std::size_t e = static_cast<std::size_t>(mid - cands.begin());
                if (e == k) { // cannot happen with consistent tolerances; keep progress
                    auto first = std::min_element(cands.begin() + static_cast<std::ptrdiff_t>(k), cands.end(),
                                                  [](const candidate& a, const candidate& b) { return a.ratio < b.ratio; });
                    std::iter_swap(cands.begin() + static_cast<std::ptrdiff_t>(k), first);
                    e = k + 1;
                }
                double drop = 0.0;
                for (std::size_t g = k; g < e; ++g) {
                    const int j = cands[g].j;
                    drop += cands[g].abs_t * (is_boxed(j) ? up_[j] - lo_[j] : inf);
                }
                // Pass the group only if the leaving row stays clearly infeasible after its flips.
                const bool passable = std::isfinite(drop) && slope - drop > opt_.tol.primal_feasibility;
                if (passable && e < cands.size()) {
                    slope -= drop;
                    k = e;
                    flips_end = e;
                    continue;
                }
                if (passable) break; // every breakpoint passed and the row is still infeasible
                double best_t = 0.0;
                for (std::size_t g = k; g < e; ++g)
                    if (cands[g].abs_t > best_t) {
                        best_t = cands[g].abs_t;
                        q = cands[g].j;
                        q_ratio = cands[g].ratio;
                    }
                break;
            }
            if (q < 0) {
                if (recheck()) continue;
                return termination::infeasible;
            }
            vec alpha = column(q);
            factor_.ftran(alpha);
            if (std::abs(alpha[r]) <= pivtol || std::abs(alpha[r] - arow[q]) > pivot_mismatch * (1.0 + std::abs(alpha[r]))) {
                if (factor_.updates() == 0 && verified) return termination::numerical_error;
                refactor();
                compute_primal();
                compute_duals(work_cost_);
                verified = true;
                continue;
            }
            verified = false;
            // Bound flips of the passed breakpoints.
            if (flips_end > 0) {
                vec change = vec::Zero(m_);
                for (std::size_t g = 0; g < flips_end; ++g) {
                    const int j = cands[g].j;
                    const double old = x_[j];
                    place_nonbasic(j, stat_[j] == basis_status::at_lower ? basis_status::at_upper : basis_status::at_lower);
                    add_column_to(j, x_[j] - old, change);
                    ++stats_.bound_flips;
                }
                factor_.ftran(change);
                for (int i = 0; i < m_; ++i) x_[head_[i]] -= change[i];
            }
            // Primal step: the leaving variable goes to its violated bound.
            const double bound = to_lower ? lo_[leaving] : up_[leaving];
            const double theta_p = (x_[leaving] - bound) / alpha[r];
            for (int i = 0; i < m_; ++i) x_[head_[i]] -= theta_p * alpha[i];
            x_[q] += theta_p;
            // Dual step.
            double theta_d = -s * q_ratio;
            if (stat_[q] == basis_status::at_zero) theta_d = d_[q] / arow[q];
            for (int j : touched)
                if (stat_[j] != basis_status::basic) d_[j] -= theta_d * arow[j];
            d_[leaving] = -theta_d;
            d_[q] = 0.0;
            // Dual steepest-edge weights.
            vec tau = rho;
            factor_.ftran(tau);
            const double wr = rho.squaredNorm();
            const double ar = alpha[r];
            for (int i = 0; i < m_; ++i) {
                if (i == r || alpha[i] == 0.0) continue;
                const double ratio = alpha[i] / ar;
                dse_[i] = std::max({dse_[i] - 2.0 * ratio * tau[i] + ratio * ratio * wr, ratio * ratio, min_weight});
            }
            dse_[r] = std::max(wr / (ar * ar), min_weight);

            ++stats_.iterations;
            ++stats_.dual_iterations;
            stat_[leaving] = to_lower ? basis_status::at_lower : basis_status::at_upper;
            if (is_fixed(leaving)) stat_[leaving] = basis_status::at_lower;
            x_[leaving] = bound;
            head_[r] = q;
            stat_[q] = basis_status::basic;
            factor_.update(r, alpha, opt_.tol.zero);
        }
    }

    static constexpr double factor_accuracy = 1e-6;
    static constexpr double singular_threshold = 1e-9;
    static constexpr double pivot_mismatch = 1e-6;
    static constexpr double perturbation = 1e-7;
    static constexpr double devex_reset = 1e6;
    static constexpr double min_weight = 1e-8;
    static constexpr int max_rounds = 20;

    simplex_options opt_{};
    int n_ = 0, m_ = 0;
    std::vector<std::vector<std::pair<int, double>>> col_;
    std::vector<std::vector<std::pair<int, double>>> row_; ///< row-wise col_ (valid when rows_valid_)
    std::size_t row_nnz_ = 0;
    bool rows_valid_ = false;
    std::vector<double> lo_, up_, cost_, work_cost_;
    std::vector<double> colscale_, rowscale_;
    double sense_ = 1.0, offset_ = 0.0;

    std::vector<basis_status> stat_;
    std::vector<int> head_;
    std::vector<double> x_, d_, devex_, dse_;
    vec y_;
    detail::basis_factor factor_;
    bool need_refactor_ = true;
    bool dse_valid_ = false;
    bool perturbed_ = false;

    termination status_ = termination::not_solved;
    simplex_statistics stats_{};
};

} // namespace scanplan::lp
