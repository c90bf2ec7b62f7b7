// presolve: reductions of an LP before the simplex (empty, fixed, singleton, forcing, redundant,
// free-singleton, dominated, doubleton, duplicate rows and columns) with a postsolve stack and a warm re-solve.
#pragma once

#include "../core/status.hpp"
#include "../core/budget.hpp"
#include "basis.hpp"
#include "detail/basis_factor.hpp"
#include "detail/simplex_basis.hpp"
#include "lp_problem.hpp"
#include "simplex.hpp"
#include "simplex_options.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::lp {

/// What one presolve run did: how often each rule fired and what it removed.
struct presolve_statistics {
    int passes = 0;
    int empty_rows = 0;            ///< rows without nonzeros (after earlier removals)
    int empty_columns = 0;         ///< columns without nonzeros, set to their best bound
    int fixed_columns = 0;         ///< lower == upper, substituted into the rows
    int singleton_rows = 0;        ///< one nonzero: turned into bounds of its column
    int forcing_rows = 0;          ///< activity bounds meet a row bound: all its columns fixed
    int redundant_rows = 0;        ///< activity bounds inside the row bounds: dropped
    int redundant_sides = 0;       ///< one row bound implied by the activity bounds: made infinite
    int free_column_singletons = 0;         ///< free column with one nonzero: substituted out with its row
    int implied_free_column_singletons = 0; ///< the same when the row implies the column's bounds
    int dominated_columns = 0;     ///< cost and signs say a bound is optimal: fixed there
    int doubleton_equations = 0;   ///< a x + b y = c: y substituted out, its bounds moved to x
    int duplicate_rows = 0;        ///< a_k = lambda a_i: row k's bounds moved onto row i, row k dropped
    int duplicate_columns = 0;     ///< a_k = lambda a_j, c_k = lambda c_j: merged into x_j + lambda x_k
    int dominated_duplicate_columns = 0; ///< a_k = lambda a_j, c_k != lambda c_j: one of them fixed at a bound
    int rows_removed = 0;
    int columns_removed = 0;
    std::int64_t nonzeros_removed = 0;
    double seconds = 0.0;
};

enum class presolve_outcome {
    reduced,    ///< reduced() is equivalent to the original (it may be empty)
    infeasible, ///< a reduction found the problem infeasible (not trusted: solve the original)
    unbounded,  ///< a reduction found the problem unbounded if feasible (not trusted either)
};

inline const char* to_string(presolve_outcome o) {
    switch (o) {
    case presolve_outcome::reduced: return "reduced";
    case presolve_outcome::infeasible: return "infeasible";
    case presolve_outcome::unbounded: return "unbounded";
    }
    return "?";
}

struct presolve_options {
    int max_passes = 20;
    double feasibility_tol = 1e-9; ///< slack of the activity-bound and bound tests (relative to 1 + |bound|)
    double infeasible_tol = 1e-6;  ///< violation that counts as proved infeasible
    double pivot_ratio = 1e-3;     ///< a substituted singleton's |a| against the largest |a| of its row
    bool forcing_rows = true;
    bool column_singletons = true; ///< free and implied-free column singletons
    bool dominated_columns = true;
    bool doubleton_equations = true;
    bool duplicate_rows = true;    ///< parallel rows merged
    bool duplicate_columns = true; ///< parallel columns merged (proportional costs) or one fixed (dominance)
    double parallel_tol = 1e-12;   ///< relative tolerance of "a_k = lambda a_i" (and of c_k = lambda c_j)
};

/// Reduces an LP, keeps a stack of the reductions, and maps a solution (point and
/// basis) of the reduced LP back to the original. Integrality is ignored.
class presolver {
public:
    explicit presolver(const lp_problem& p, presolve_options opt = {}) : orig_(&p), opt_(opt) {}

    presolve_outcome run() {
        const stopwatch clock;
        init();
        for (int pass = 0; pass < opt_.max_passes && outcome_ == presolve_outcome::reduced; ++pass) {
            ++stats_.passes;
            const int before = removed_count(), sides_before = stats_.redundant_sides;
            column_pass();
            if (outcome_ == presolve_outcome::reduced) row_pass();
            if (outcome_ == presolve_outcome::reduced && opt_.column_singletons) singleton_column_pass();
            if (outcome_ == presolve_outcome::reduced && opt_.dominated_columns) dominated_pass();
            if (outcome_ == presolve_outcome::reduced && opt_.doubleton_equations) doubleton_pass();
            if (outcome_ == presolve_outcome::reduced && opt_.duplicate_rows) duplicate_row_pass();
            if (outcome_ == presolve_outcome::reduced && opt_.duplicate_columns) duplicate_column_pass();
            const int done = removed_count() - before + (stats_.redundant_sides - sides_before);
            const int left = active_rows_ + active_cols_;
            if (done == 0 || done * 1000 < left) break; // little changes
        }
        if (outcome_ == presolve_outcome::reduced) build_reduced();
        stats_.rows_removed = orig_->num_rows() - active_rows_;
        stats_.columns_removed = orig_->num_cols() - active_cols_;
        stats_.seconds = clock.elapsed_s();
        return outcome_;
    }

    presolve_outcome outcome() const { return outcome_; }
    const presolve_statistics& statistics() const { return stats_; }
    const lp_problem& reduced() const { return reduced_; }
    /// Original index of each reduced column / row.
    const std::vector<int>& column_origin() const { return col_origin_; }
    const std::vector<int>& row_origin() const { return row_origin_; }

    /// A point and basis of the original problem.
    struct solution {
        std::vector<double> x;
        basis b;
    };

    /// Maps the reduced LP's primal values and basis back to the original
    /// (undoing the stack from the last reduction to the first).
    /// swaps = false keeps the eliminated column of every doubleton basic (a basis that
    /// is nonsingular by construction when the other is numerically singular).
    /// yr (optional): the reduced LP's row duals; with them a forcing row whose columns
    /// would be dual infeasible with a zero dual gets the dual that fixes the worst one,
    /// that column basic and the row nonbasic (duals of rows removed later count as 0).
    solution postsolve(std::span<const double> xr, const basis& br, bool swaps = true,
                       std::span<const double> yr = {}) const {
        const int n = orig_->num_cols(), m = orig_->num_rows();
        solution s;
        s.x = fixed_value_;
        s.b.col_status.assign(n, basis_status::at_lower);
        s.b.row_status.assign(m, basis_status::basic);
        for (int k = 0; k < static_cast<int>(col_origin_.size()); ++k) {
            s.x[col_origin_[k]] = xr[k];
            if (!br.col_status.empty()) s.b.col_status[col_origin_[k]] = br.col_status[k];
        }
        if (!br.row_status.empty())
            for (int k = 0; k < static_cast<int>(row_origin_.size()); ++k) s.b.row_status[row_origin_[k]] = br.row_status[k];
        std::vector<double> y;
        if (!yr.empty() || row_origin_.empty()) {
            y.assign(m, 0.0);
            for (int k = 0; k < static_cast<int>(row_origin_.size()); ++k) y[row_origin_[k]] = sense_ * yr[k];
        }
        for (auto it = stack_.rbegin(); it != stack_.rend(); ++it) undo(*it, s, swaps, y);
        return s;
    }

private:
    enum class kind : unsigned char { fix_column, drop_row, singleton_row, substitute, doubleton, duplicate_row,
                                      duplicate_column };

    /// One reduction. fix_column: col, value, status. drop_row: row (its logical becomes basic).
    /// singleton_row: row, col, which bound of col it set (lower/upper, with the row's side).
    /// substitute: col from row (coef a), r the row activity chosen (NaN: choose in postsolve),
    /// the row's other entries, the bounds of row and column at the time.
    /// doubleton: y = col eliminated by row (a y + a_x x = value, x = others[0]); set_lower /
    /// set_upper say that x's bound came from y's, lower_side / upper_side y's status then.
    /// duplicate_row: row (removed) = a (lambda) times row other (kept) on the active columns;
    /// set_lower / set_upper: that bound of the kept row came from the removed one; value 1
    /// if the kept row was an equality after the merge.
    /// duplicate_column: col (removed) = a (lambda) times col other (kept); other now stands for
    /// x_other + lambda x_col; clo, cup the kept column's bounds before, rlo, rup the removed one's.
    struct reduction {
        kind what = kind::fix_column;
        int row = -1, col = -1, other = -1;
        double a = 0, value = 0;
        basis_status status = basis_status::at_lower;
        bool set_lower = false, set_upper = false;
        basis_status lower_side = basis_status::at_lower, upper_side = basis_status::at_upper;
        double rlo = 0, rup = 0, clo = 0, cup = 0;
        std::vector<std::pair<int, double>> others;
        // forcing row (a drop_row with others = its columns): their costs and active entries then
        std::vector<double> member_cost;
        std::vector<std::vector<std::pair<int, double>>> member_cols;
    };

    const lp_problem* orig_;
    presolve_options opt_;
    presolve_statistics stats_;
    presolve_outcome outcome_ = presolve_outcome::reduced;
    lp_problem reduced_;
    std::vector<int> col_origin_, row_origin_;

    // working copy (costs in minimization form)
    std::vector<double> lo_, up_, cost_, rlo_, rup_, fixed_value_;
    double offset_ = 0; ///< in minimization form
    double sense_ = 1;
    std::vector<std::vector<std::pair<int, double>>> cols_, rows_;
    std::vector<char> col_on_, row_on_;
    std::vector<int> col_count_, row_count_;
    int active_rows_ = 0, active_cols_ = 0;
    std::vector<reduction> stack_;

    int removed_count() const { return (orig_->num_rows() - active_rows_) + (orig_->num_cols() - active_cols_); }
    double slack(double v) const { return opt_.feasibility_tol * (1.0 + std::abs(v)); }

    void init() {
        const lp_problem& p = *orig_;
        p.validate();
        const int n = p.num_cols(), m = p.num_rows();
        sense_ = p.sense == objective_sense::maximize ? -1.0 : 1.0;
        lo_ = p.col_lower;
        up_ = p.col_upper;
        rlo_ = p.row_lower;
        rup_ = p.row_upper;
        cost_.resize(n);
        for (int j = 0; j < n; ++j) cost_[j] = sense_ * p.cost[j];
        fixed_value_.assign(n, 0.0);
        cols_.assign(n, {});
        rows_.assign(m, {});
        for (int j = 0; j < n; ++j)
            for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k)
                if (p.matrix.value[k] != 0.0) {
                    cols_[j].emplace_back(p.matrix.index[k], p.matrix.value[k]);
                    rows_[p.matrix.index[k]].emplace_back(j, p.matrix.value[k]);
                }
        col_on_.assign(n, 1);
        row_on_.assign(m, 1);
        col_count_.resize(n);
        row_count_.resize(m);
        for (int j = 0; j < n; ++j) col_count_[j] = static_cast<int>(cols_[j].size());
        for (int i = 0; i < m; ++i) row_count_[i] = static_cast<int>(rows_[i].size());
        active_rows_ = m;
        active_cols_ = n;
        for (int j = 0; j < n; ++j)
            if (lo_[j] > up_[j] + opt_.infeasible_tol * (1 + std::abs(up_[j]))) outcome_ = presolve_outcome::infeasible;
        for (int i = 0; i < m; ++i)
            if (rlo_[i] > rup_[i] + opt_.infeasible_tol * (1 + std::abs(rup_[i]))) outcome_ = presolve_outcome::infeasible;
    }

    // ---- removal primitives ----------------------------------------------------

    /// Removes column j at value v (substituted into its rows' bounds).
    void remove_fixed_column(int j, double v, basis_status status) {
        for (auto [i, a] : cols_[j]) {
            if (!row_on_[i]) continue;
            if (std::isfinite(rlo_[i])) rlo_[i] -= a * v;
            if (std::isfinite(rup_[i])) rup_[i] -= a * v;
            --row_count_[i];
        }
        offset_ += cost_[j] * v;
        fixed_value_[j] = v;
        col_on_[j] = 0;
        col_count_[j] = 0;
        --active_cols_;
        reduction r;
        r.what = kind::fix_column;
        r.col = j;
        r.value = v;
        r.status = status;
        stack_.push_back(std::move(r));
    }

    /// Removes row i (its remaining columns lose one nonzero each).
    void remove_row(int i, bool record = true) {
        for (auto [j, a] : rows_[i]) {
            if (!col_on_[j]) continue;
            --col_count_[j];
        }
        row_on_[i] = 0;
        row_count_[i] = 0;
        --active_rows_;
        if (record) {
            reduction r;
            r.what = kind::drop_row;
            r.row = i;
            stack_.push_back(std::move(r));
        }
    }

    void fail(presolve_outcome o) { outcome_ = o; }

    // ---- passes -------------------------------------------------------------------

    void column_pass() {
        const int n = orig_->num_cols();
        for (int j = 0; j < n && outcome_ == presolve_outcome::reduced; ++j) {
            if (!col_on_[j]) continue;
            if (lo_[j] > up_[j]) {
                if (lo_[j] > up_[j] + opt_.infeasible_tol * (1 + std::abs(up_[j]))) return fail(presolve_outcome::infeasible);
                lo_[j] = up_[j];
            }
            if (col_count_[j] == 0) {
                const double c = cost_[j];
                double v;
                basis_status s;
                if (c > 0) {
                    if (!std::isfinite(lo_[j])) return fail(presolve_outcome::unbounded);
                    v = lo_[j], s = basis_status::at_lower;
                } else if (c < 0) {
                    if (!std::isfinite(up_[j])) return fail(presolve_outcome::unbounded);
                    v = up_[j], s = basis_status::at_upper;
                } else if (std::isfinite(lo_[j]))
                    v = lo_[j], s = basis_status::at_lower;
                else if (std::isfinite(up_[j]))
                    v = up_[j], s = basis_status::at_upper;
                else
                    v = 0, s = basis_status::at_zero;
                remove_fixed_column(j, v, s);
                ++stats_.empty_columns;
            } else if (std::isfinite(lo_[j]) && std::isfinite(up_[j]) && up_[j] - lo_[j] <= 1e-12 * (1 + std::abs(lo_[j]))) {
                remove_fixed_column(j, lo_[j], basis_status::at_lower);
                ++stats_.fixed_columns;
            }
        }
    }

    /// Activity bounds of row i over its active columns, skipping column `skip`.
    /// Infinite contributions are counted, not summed.
    struct activity {
        double min = 0, max = 0;
        int min_inf = 0, max_inf = 0;
        double lo() const { return min_inf ? -inf : min; }
        double hi() const { return max_inf ? inf : max; }
    };
    activity row_activity(int i, int skip = -1) const {
        activity act;
        for (auto [j, a] : rows_[i]) {
            if (!col_on_[j] || j == skip) continue;
            const double l = a > 0 ? lo_[j] : up_[j], u = a > 0 ? up_[j] : lo_[j];
            if (std::isfinite(l)) act.min += a * l; else ++act.min_inf;
            if (std::isfinite(u)) act.max += a * u; else ++act.max_inf;
        }
        return act;
    }

    void row_pass() {
        const int m = orig_->num_rows();
        for (int i = 0; i < m && outcome_ == presolve_outcome::reduced; ++i) {
            if (!row_on_[i]) continue;
            const double itol = opt_.infeasible_tol;
            if (row_count_[i] == 0) {
                if (rlo_[i] > itol * (1 + std::abs(rlo_[i])) || rup_[i] < -itol * (1 + std::abs(rup_[i])))
                    return fail(presolve_outcome::infeasible);
                remove_row(i);
                ++stats_.empty_rows;
                continue;
            }
            if (row_count_[i] == 1) {
                singleton_row(i);
                continue;
            }
            const activity act = row_activity(i);
            const double amin = act.lo(), amax = act.hi();
            if (amin > rup_[i] + itol * (1 + std::abs(rup_[i])) || amax < rlo_[i] - itol * (1 + std::abs(rlo_[i])))
                return fail(presolve_outcome::infeasible);
            const bool force_min = std::isfinite(amin) && std::isfinite(rup_[i]) && amin >= rup_[i] - slack(rup_[i]);
            const bool force_max = std::isfinite(amax) && std::isfinite(rlo_[i]) && amax <= rlo_[i] + slack(rlo_[i]);
            if ((force_min || force_max) && opt_.forcing_rows) {
                // Every column of the row sits at the bound that gives the extreme activity.
                std::vector<std::pair<int, double>> members;
                for (auto [j, a] : rows_[i])
                    if (col_on_[j]) members.emplace_back(j, a);
                remove_row(i);
                {
                    reduction& fr = stack_.back();
                    fr.others = members;
                    fr.status = force_min ? basis_status::at_upper : basis_status::at_lower;
                    for (auto [j, a] : members) {
                        fr.member_cost.push_back(cost_[j]);
                        fr.member_cols.emplace_back();
                        for (auto [k, v] : cols_[j])
                            if (row_on_[k]) fr.member_cols.back().emplace_back(k, v);
                    }
                }
                for (auto [j, a] : members) {
                    const bool lower = (a > 0) == force_min;
                    remove_fixed_column(j, lower ? lo_[j] : up_[j], lower ? basis_status::at_lower : basis_status::at_upper);
                }
                ++stats_.forcing_rows;
                continue;
            }
            const bool lower_implied = amin >= rlo_[i] - slack(rlo_[i]), upper_implied = amax <= rup_[i] + slack(rup_[i]);
            if (lower_implied && upper_implied) {
                remove_row(i);
                ++stats_.redundant_rows;
            } else if (lower_implied && rlo_[i] != -inf) {
                rlo_[i] = -inf;
                ++stats_.redundant_sides;
            } else if (upper_implied && rup_[i] != inf) {
                rup_[i] = inf;
                ++stats_.redundant_sides;
            }
        }
    }

    void singleton_row(int i) {
        int j = -1;
        double a = 0;
        for (auto [k, v] : rows_[i])
            if (col_on_[k]) j = k, a = v;
        double l = a > 0 ? rlo_[i] / a : rup_[i] / a;
        double u = a > 0 ? rup_[i] / a : rlo_[i] / a;
        if (!std::isfinite(l)) l = -inf;
        if (!std::isfinite(u)) u = inf;
        reduction r;
        r.what = kind::singleton_row;
        r.row = i;
        r.col = j;
        r.clo = lo_[j];
        r.cup = up_[j];
        if (l > lo_[j]) {
            lo_[j] = l;
            r.set_lower = true;
            r.lower_side = a > 0 ? basis_status::at_lower : basis_status::at_upper;
        }
        if (u < up_[j]) {
            up_[j] = u;
            r.set_upper = true;
            r.upper_side = a > 0 ? basis_status::at_upper : basis_status::at_lower;
        }
        if (lo_[j] > up_[j]) {
            if (lo_[j] > up_[j] + opt_.infeasible_tol * (1 + std::abs(up_[j]))) return fail(presolve_outcome::infeasible);
            // Within tolerance: meet in the middle of the crossing... keep the row's side.
            if (r.set_lower) up_[j] = lo_[j]; else lo_[j] = up_[j];
        }
        remove_row(i, false);
        stack_.push_back(std::move(r));
        ++stats_.singleton_rows;
    }

    void singleton_column_pass() {
        const int n = orig_->num_cols();
        for (int j = 0; j < n && outcome_ == presolve_outcome::reduced; ++j) {
            if (!col_on_[j] || col_count_[j] != 1) continue;
            int i = -1;
            double a = 0;
            for (auto [r, v] : cols_[j])
                if (row_on_[r]) i = r, a = v;
            double rowmax = 0;
            for (auto [k, v] : rows_[i])
                if (col_on_[k]) rowmax = std::max(rowmax, std::abs(v));
            if (std::abs(a) < opt_.pivot_ratio * rowmax) continue;
            const bool free = lo_[j] == -inf && up_[j] == inf;
            if (!free) {
                // x_j = (r - S)/a over r in [rlo, rup] and S the other columns' activity.
                const activity act = row_activity(i, j);
                const double top = rup_[i] - act.lo(), bottom = rlo_[i] - act.hi(); // a x_j in [bottom, top]
                double l = a > 0 ? bottom / a : top / a, u = a > 0 ? top / a : bottom / a;
                if (std::isnan(l)) l = -inf;
                if (std::isnan(u)) u = inf;
                if (!(l >= lo_[j] - slack(lo_[j]) && u <= up_[j] + slack(up_[j]))) continue;
            }
            const double cj = cost_[j];
            double rv = std::nan("");
            if (rlo_[i] == rup_[i])
                rv = rlo_[i];
            else if (cj / a > 0) {
                if (rlo_[i] == -inf) return fail(presolve_outcome::unbounded);
                rv = rlo_[i];
            } else if (cj / a < 0) {
                if (rup_[i] == inf) return fail(presolve_outcome::unbounded);
                rv = rup_[i];
            }
            reduction r;
        r.what = kind::substitute;
            r.row = i;
            r.col = j;
            r.a = a;
            r.value = rv;
            r.rlo = rlo_[i];
            r.rup = rup_[i];
            r.clo = lo_[j];
            r.cup = up_[j];
            for (auto [k, v] : rows_[i])
                if (col_on_[k] && k != j) {
                    r.others.emplace_back(k, v);
                    cost_[k] -= cj * v / a;
                }
            if (cj != 0.0) offset_ += cj * rv / a;
            remove_row(i, false);
            col_on_[j] = 0;
            col_count_[j] = 0;
            --active_cols_;
            stack_.push_back(std::move(r));
            ++(free ? stats_.free_column_singletons : stats_.implied_free_column_singletons);
        }
    }

    void dominated_pass() {
        const int n = orig_->num_cols();
        for (int j = 0; j < n && outcome_ == presolve_outcome::reduced; ++j) {
            if (!col_on_[j] || col_count_[j] == 0) continue;
            // down: lowering x_j never violates a row; up: raising it never does.
            bool down = true, up = true;
            for (auto [i, a] : cols_[j]) {
                if (!row_on_[i]) continue;
                if (a > 0 ? rlo_[i] != -inf : rup_[i] != inf) down = false;
                if (a > 0 ? rup_[i] != inf : rlo_[i] != -inf) up = false;
            }
            const double c = cost_[j];
            if (down && c >= 0) {
                if (!std::isfinite(lo_[j])) {
                    if (c > 0) return fail(presolve_outcome::unbounded);
                    continue;
                }
                remove_fixed_column(j, lo_[j], basis_status::at_lower);
                ++stats_.dominated_columns;
            } else if (up && c <= 0) {
                if (!std::isfinite(up_[j])) {
                    if (c < 0) return fail(presolve_outcome::unbounded);
                    continue;
                }
                remove_fixed_column(j, up_[j], basis_status::at_upper);
                ++stats_.dominated_columns;
            }
        }
    }

    /// Sets A(k, j) = v in both lists (v == 0 removes the entry).
    void set_entry(int k, int j, double v) {
        auto& row = rows_[k];
        auto& col = cols_[j];
        auto in_row = std::find_if(row.begin(), row.end(), [j](const auto& e) { return e.first == j; });
        auto in_col = std::find_if(col.begin(), col.end(), [k](const auto& e) { return e.first == k; });
        if (v == 0.0) {
            if (in_row != row.end()) {
                row.erase(in_row);
                --row_count_[k];
            }
            if (in_col != col.end()) {
                col.erase(in_col);
                --col_count_[j];
            }
            return;
        }
        if (in_row != row.end()) in_row->second = v;
        else {
            row.emplace_back(j, v);
            ++row_count_[k];
        }
        if (in_col != col.end()) in_col->second = v;
        else {
            col.emplace_back(k, v);
            ++col_count_[j];
        }
    }

    void doubleton_pass() {
        const int m = orig_->num_rows();
        for (int i = 0; i < m && outcome_ == presolve_outcome::reduced; ++i) {
            if (!row_on_[i] || row_count_[i] != 2 || rlo_[i] != rup_[i]) continue;
            int cj[2], n2 = 0;
            double ca[2];
            for (auto [j, a] : rows_[i])
                if (col_on_[j] && n2 < 2) cj[n2] = j, ca[n2++] = a;
            if (n2 != 2) continue;
            // Eliminate the column with the larger |a| (multiplier at most 1), on a tie the shorter one.
            int e = std::abs(ca[0]) > std::abs(ca[1]) ? 0 : std::abs(ca[1]) > std::abs(ca[0]) ? 1
                    : col_count_[cj[0]] <= col_count_[cj[1]] ? 0 : 1;
            const int y = cj[e], x = cj[1 - e];
            const double ay = ca[e], ax = ca[1 - e], c = rlo_[i];
            if (col_count_[y] > 20) continue; // fill-in into x's column
            // y = (c - ax x)/ay; y in [ly, uy] gives ax x in [c - ay uy, c - ay ly] (ay > 0).
            double lo_ax = ay > 0 ? c - ay * up_[y] : c - ay * lo_[y];
            double up_ax = ay > 0 ? c - ay * lo_[y] : c - ay * up_[y];
            double l = ax > 0 ? lo_ax / ax : up_ax / ax, u = ax > 0 ? up_ax / ax : lo_ax / ax;
            if (std::isnan(l)) l = -inf;
            if (std::isnan(u)) u = inf;
            reduction r;
            r.what = kind::doubleton;
            r.row = i;
            r.col = y;
            r.a = ay;
            r.value = c;
            r.others.emplace_back(x, ax);
            // x's bound from y's: y sits at the bound that puts x at its own.
            const basis_status y_for_x_lower = (ax > 0) == (ay > 0) ? basis_status::at_upper : basis_status::at_lower;
            const basis_status y_for_x_upper = y_for_x_lower == basis_status::at_upper ? basis_status::at_lower
                                                                                     : basis_status::at_upper;
            if (l > -inf && (lo_[x] == -inf || l > lo_[x] + slack(lo_[x]))) {
                lo_[x] = l;
                r.set_lower = true;
                r.lower_side = y_for_x_lower;
            }
            if (u < inf && (up_[x] == inf || u < up_[x] - slack(up_[x]))) {
                up_[x] = u;
                r.set_upper = true;
                r.upper_side = y_for_x_upper;
            }
            if (lo_[x] > up_[x]) {
                if (lo_[x] > up_[x] + opt_.infeasible_tol * (1 + std::abs(up_[x]))) return fail(presolve_outcome::infeasible);
                if (r.set_lower) up_[x] = lo_[x]; else lo_[x] = up_[x];
            }
            // Cost and the other rows of y.
            const double ratio = ax / ay;
            cost_[x] -= cost_[y] * ratio;
            offset_ += cost_[y] * c / ay;
            const std::vector<std::pair<int, double>> ycol = cols_[y];
            remove_row(i, false);
            for (auto [k, aky] : ycol) {
                if (!row_on_[k]) continue;
                double akx = 0;
                for (auto [j, v] : rows_[k])
                    if (j == x) akx = v;
                double nv = akx - aky * ratio;
                if (std::abs(nv) <= 1e-9 * std::max(std::abs(akx), std::abs(aky * ratio))) nv = 0.0;
                set_entry(k, x, nv);
                if (std::isfinite(rlo_[k])) rlo_[k] -= aky * c / ay;
                if (std::isfinite(rup_[k])) rup_[k] -= aky * c / ay;
                --row_count_[k]; // y leaves the row
            }
            col_on_[y] = 0;
            col_count_[y] = 0;
            --active_cols_;
            stack_.push_back(std::move(r));
            ++stats_.doubleton_equations;
        }
    }

    // ---- duplicate (parallel) rows and columns ------------------------------------

    using entries = std::vector<std::pair<int, double>>;

    /// The entries of `list` whose index is on, sorted by index.
    static void active_sorted(const entries& list, const std::vector<char>& on, entries& out) {
        out.clear();
        for (auto [q, v] : list)
            if (on[q]) out.emplace_back(q, v);
        std::sort(out.begin(), out.end());
    }

    /// Each active line (row or column) with at least `least` active entries: its active
    /// entries sorted (lists[i]), and the list of those lines (`which`).
    static void active_lines(const std::vector<entries>& lines, const std::vector<char>& line_on,
                             const std::vector<int>& count, const std::vector<char>& entry_on, std::size_t least,
                             std::vector<entries>& lists, std::vector<int>& which) {
        lists.assign(lines.size(), {});
        which.clear();
        for (std::size_t i = 0; i < lines.size(); ++i)
            if (line_on[i] && count[i] >= static_cast<int>(least)) {
                active_sorted(lines[i], entry_on, lists[i]);
                if (lists[i].size() >= least) which.push_back(static_cast<int>(i));
            }
    }

    /// A hash of the support and of the entries divided by the first one (log2 |ratio| in
    /// steps of 2^-16 and its sign): parallel lists hash alike unless a ratio sits on a step's edge.
    static std::uint64_t parallel_hash(const entries& e) {
        std::uint64_t h = 0x9e3779b97f4a7c15ull ^ e.size();
        auto mix = [&h](std::uint64_t v) {
            h ^= v + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
            h *= 0xff51afd7ed558ccdull;
        };
        for (auto [q, v] : e) {
            const double ratio = v / e.front().second;
            mix(static_cast<std::uint64_t>(q));
            mix(static_cast<std::uint64_t>(std::llround(std::log2(std::abs(ratio)) * 65536.0)) * 2 + (ratio < 0));
        }
        return h;
    }

    /// Whether b = lambda a entry by entry (same support, relative tolerance parallel_tol); sets lambda.
    bool parallel(const entries& a, const entries& b, double& lambda) const {
        if (a.size() != b.size() || a.empty()) return false;
        lambda = b.front().second / a.front().second;
        for (std::size_t q = 0; q < a.size(); ++q) {
            if (a[q].first != b[q].first) return false;
            const double want = lambda * a[q].second;
            if (std::abs(b[q].second - want) > opt_.parallel_tol * std::max(std::abs(b[q].second), std::abs(want)))
                return false;
        }
        return std::isfinite(lambda) && lambda != 0.0;
    }

    /// Candidate pairs (kept, other, lambda) with other = lambda kept: the lists are sorted by
    /// hash, and in each run of one hash every list is compared with up to 8 kept ones before it.
    /// `use(kept, other, lambda)` returns whether other is gone (then it is compared no further).
    template <class Use>
    void parallel_candidates(const std::vector<entries>& lists, const std::vector<int>& which, Use&& use) {
        std::vector<std::pair<std::uint64_t, int>> keys;
        keys.reserve(which.size());
        for (int q : which) keys.emplace_back(parallel_hash(lists[q]), q);
        std::sort(keys.begin(), keys.end());
        std::vector<int> reps;
        for (std::size_t s = 0; s < keys.size() && outcome_ == presolve_outcome::reduced;) {
            std::size_t e = s + 1;
            while (e < keys.size() && keys[e].first == keys[s].first) ++e;
            reps.clear();
            for (std::size_t t = s; t < e && outcome_ == presolve_outcome::reduced; ++t) {
                const int q = keys[t].second;
                bool gone = false;
                double lambda = 0;
                for (int r : reps)
                    if (parallel(lists[r], lists[q], lambda) && use(r, q, lambda)) {
                        gone = true;
                        break;
                    }
                if (!gone && reps.size() < 8) reps.push_back(q);
            }
            s = e;
        }
    }

    /// Rows i, k with a_k = lambda a_i on the active columns: lambda a_i x in [rlo_k, rup_k] is
    /// a_i x in [rlo_k/lambda, rup_k/lambda] (sides swapped for lambda < 0), intersected with row i's.
    void duplicate_row_pass() {
        std::vector<entries> lists;
        std::vector<int> which;
        active_lines(rows_, row_on_, row_count_, col_on_, 2, lists, which);
        parallel_candidates(lists, which, [&](int i, int k, double lambda) {
            const double l = lambda > 0 ? rlo_[k] / lambda : rup_[k] / lambda;
            const double u = lambda > 0 ? rup_[k] / lambda : rlo_[k] / lambda;
            reduction r;
            r.what = kind::duplicate_row;
            r.row = k;
            r.other = i;
            r.a = lambda;
            if (l > rlo_[i]) rlo_[i] = l, r.set_lower = true;
            if (u < rup_[i]) rup_[i] = u, r.set_upper = true;
            if (rlo_[i] > rup_[i]) {
                if (rlo_[i] > rup_[i] + opt_.infeasible_tol * (1 + std::abs(rup_[i]))) {
                    fail(presolve_outcome::infeasible);
                    return true;
                }
                if (r.set_lower) rup_[i] = rlo_[i]; else rlo_[i] = rup_[i];
            }
            r.value = rlo_[i] == rup_[i] ? 1.0 : 0.0;
            remove_row(k, false);
            stack_.push_back(std::move(r));
            ++stats_.duplicate_rows;
            return true;
        });
    }

    /// Columns j, k with a_k = lambda a_j on the active rows. Moving x_k by t and x_j by -lambda t
    /// keeps A x and changes the cost by t (c_k - lambda c_j). Equal ratio: x_j + lambda x_k is one
    /// column. Otherwise, if x_j can absorb the move without bound, x_k sits at the bound its
    /// side of the cost difference prefers (and the same with j and k exchanged).
    void duplicate_column_pass() {
        std::vector<entries> lists;
        std::vector<int> which;
        active_lines(cols_, col_on_, col_count_, row_on_, 1, lists, which);
        parallel_candidates(lists, which, [&](int j, int k, double lambda) {
            if (!col_on_[j] || !col_on_[k]) return false;
            const double delta = cost_[k] - lambda * cost_[j];
            if (std::abs(delta) <= opt_.parallel_tol * std::max(std::abs(cost_[k]), std::abs(lambda * cost_[j]))) {
                // Not into a free column: one nonbasic at zero could not be split into two nonbasic
                // columns (nor one basic without a basic too many).
                const double kl = lambda > 0 ? lo_[k] : up_[k], ku = lambda > 0 ? up_[k] : lo_[k];
                const bool free = (lo_[j] == -inf || std::abs(kl) == inf) && (up_[j] == inf || std::abs(ku) == inf);
                if (free) return false;
                merge_columns(j, k, lambda);
                return true;
            }
            // Returns whether `fix` (with a_fix = mu a_keep, cost difference d) was fixed.
            auto dominate = [&](int keep, int fix, double mu, double d) {
                const bool keep_up = up_[keep] == inf, keep_down = lo_[keep] == -inf;
                // d > 0: x_fix down, x_keep moves by +mu t; d < 0: x_fix up, x_keep by -mu t.
                if (d > 0 && (mu > 0 ? keep_up : keep_down)) {
                    if (!std::isfinite(lo_[fix])) fail(presolve_outcome::unbounded);
                    else remove_fixed_column(fix, lo_[fix], basis_status::at_lower);
                    return true;
                }
                if (d < 0 && (mu > 0 ? keep_down : keep_up)) {
                    if (!std::isfinite(up_[fix])) fail(presolve_outcome::unbounded);
                    else remove_fixed_column(fix, up_[fix], basis_status::at_upper);
                    return true;
                }
                return false;
            };
            if (dominate(j, k, lambda, delta)) {
                ++stats_.dominated_duplicate_columns;
                return true;
            }
            if (dominate(k, j, 1.0 / lambda, cost_[j] - cost_[k] / lambda)) {
                ++stats_.dominated_duplicate_columns;
                return false; // j is gone, k stays a candidate (not against j: j is off)
            }
            return false;
        });
    }

    /// x_j := x_j + lambda x_k with bounds [l_j + min lambda x_k, u_j + max lambda x_k]; k removed.
    void merge_columns(int j, int k, double lambda) {
        reduction r;
        r.what = kind::duplicate_column;
        r.col = k;
        r.other = j;
        r.a = lambda;
        r.clo = lo_[j], r.cup = up_[j], r.rlo = lo_[k], r.rup = up_[k];
        const double kl = lambda > 0 ? lambda * lo_[k] : lambda * up_[k];
        const double ku = lambda > 0 ? lambda * up_[k] : lambda * lo_[k];
        lo_[j] = lo_[j] == -inf || kl == -inf ? -inf : lo_[j] + kl;
        up_[j] = up_[j] == inf || ku == inf ? inf : up_[j] + ku;
        for (auto [i, a] : cols_[k])
            if (row_on_[i]) --row_count_[i];
        col_on_[k] = 0;
        col_count_[k] = 0;
        --active_cols_;
        stack_.push_back(std::move(r));
        ++stats_.duplicate_columns;
    }

    void build_reduced() {
        const lp_problem& p = *orig_;
        reduced_ = lp_problem{};
        reduced_.name = p.name;
        reduced_.sense = p.sense;
        reduced_.objective_name = p.objective_name;
        reduced_.objective_offset = p.objective_offset + sense_ * offset_;
        std::vector<int> row_map(p.num_rows(), -1);
        row_origin_.clear();
        col_origin_.clear();
        for (int i = 0; i < p.num_rows(); ++i)
            if (row_on_[i]) {
                row_map[i] = static_cast<int>(row_origin_.size());
                row_origin_.push_back(i);
                reduced_.row_lower.push_back(std::min(rlo_[i], rup_[i]));
                reduced_.row_upper.push_back(std::max(rlo_[i], rup_[i]));
                reduced_.row_names.push_back(i < static_cast<int>(p.row_names.size()) ? p.row_names[i] : std::string());
            }
        std::vector<triplet> t;
        for (int j = 0; j < p.num_cols(); ++j) {
            if (!col_on_[j]) continue;
            const int k = static_cast<int>(col_origin_.size());
            col_origin_.push_back(j);
            reduced_.cost.push_back(sense_ * cost_[j]);
            reduced_.col_lower.push_back(lo_[j]);
            reduced_.col_upper.push_back(std::max(lo_[j], up_[j]));
            reduced_.col_kind.push_back(p.col_kind[j]);
            reduced_.col_names.push_back(j < static_cast<int>(p.col_names.size()) ? p.col_names[j] : std::string());
            for (auto [i, a] : cols_[j])
                if (row_on_[i]) t.push_back({row_map[i], k, a});
        }
        reduced_.matrix = csc_matrix::from_triplets(static_cast<int>(row_origin_.size()),
                                                    static_cast<int>(col_origin_.size()), std::move(t));
        stats_.nonzeros_removed = static_cast<std::int64_t>(p.matrix.nonzeros()) -
                                  static_cast<std::int64_t>(reduced_.matrix.nonzeros());
    }

    /// Forcing row at its upper bound (status at_upper, minimization form): y_i <= 0 and
    /// y_i <= d0_j / a_ij for every column j of the row; at its lower: the mirror image.
    void forcing_duals(const reduction& r, solution& s, std::vector<double>& y) const {
        const bool upper = r.status == basis_status::at_upper;
        double best = 0.0;
        int pick = -1;
        for (std::size_t q = 0; q < r.others.size(); ++q) {
            const auto [j, a] = r.others[q];
            if (s.b.col_status[j] == basis_status::basic) return; // another undo made it basic
            double d0 = r.member_cost[q];
            for (auto [k, v] : r.member_cols[q])
                if (k != r.row) d0 -= v * y[k];
            const double ratio = d0 / a;
            if (upper ? ratio < best : ratio > best) best = ratio, pick = static_cast<int>(q);
        }
        if (pick < 0) return;
        s.b.col_status[r.others[pick].first] = basis_status::basic;
        s.b.row_status[r.row] = r.status;
        y[r.row] = best;
    }

    /// Undoes a merge x_j' = x_j + lambda x_k: nonbasic at a bound puts both at the bounds that
    /// make it; basic (or a free one at zero) keeps one basic and the other at a finite bound
    /// (at zero when free) with both within their bounds.
    static void split_column(const reduction& r, solution& s) {
        const int k = r.col, j = r.other;
        const double lambda = r.a, v = s.x[j];
        const double lj = r.clo, uj = r.cup, lk = r.rlo, uk = r.rup;
        const basis_status sj = s.b.col_status[j];
        const basis_status k_low = lambda > 0 ? basis_status::at_lower : basis_status::at_upper;
        const basis_status k_up = lambda > 0 ? basis_status::at_upper : basis_status::at_lower;
        const double xk_low = lambda > 0 ? lk : uk, xk_up = lambda > 0 ? uk : lk;
        if (sj == basis_status::at_lower && std::isfinite(lj) && std::isfinite(xk_low)) {
            s.x[j] = lj, s.x[k] = xk_low;
            s.b.col_status[k] = k_low;
            return;
        }
        if (sj == basis_status::at_upper && std::isfinite(uj) && std::isfinite(xk_up)) {
            s.x[j] = uj, s.x[k] = xk_up;
            s.b.col_status[k] = k_up;
            return;
        }
        // Candidates: (x_j, x_k, status_j, status_k), one basic; the least bound violation wins
        // (0 for one at least: the feasible part of the line x_j + lambda x_k = v ends at a bound).
        struct cand {
            double xj, xk;
            basis_status stj, stk;
            double mismatch; ///< a free merged column at zero: the other is not at a bound or zero
        };
        std::vector<cand> cs;
        const bool nonbasic = sj != basis_status::basic;
        // The status of the one not put at a bound: basic, or for a nonbasic merged column the
        // bound (or zero) its value sits at; mismatch 1 when there is none.
        auto other = [&](double x, double l, double u, double& mismatch) {
            mismatch = 0;
            if (!nonbasic) return basis_status::basic;
            if (std::isfinite(l) && std::abs(x - l) <= 1e-9 * (1 + std::abs(l))) return basis_status::at_lower;
            if (std::isfinite(u) && std::abs(x - u) <= 1e-9 * (1 + std::abs(u))) return basis_status::at_upper;
            if (l == -inf && u == inf) {
                mismatch = std::abs(x) <= 1e-9 ? 0 : 1;
                return basis_status::at_zero;
            }
            mismatch = 1;
            return std::isfinite(l) ? basis_status::at_lower : basis_status::at_upper;
        };
        auto add_k = [&](double xk, basis_status st) {
            if (!std::isfinite(xk)) return;
            double mm = 0;
            const double xj = v - lambda * xk;
            const basis_status stj = other(xj, lj, uj, mm);
            cs.push_back({xj, xk, stj, st, mm});
        };
        auto add_j = [&](double xj, basis_status st) {
            if (!std::isfinite(xj)) return;
            double mm = 0;
            const double xk = (v - xj) / lambda;
            const basis_status stk = other(xk, lk, uk, mm);
            cs.push_back({xj, xk, st, stk, mm});
        };
        add_k(lk, basis_status::at_lower);
        add_k(uk, basis_status::at_upper);
        add_j(lj, basis_status::at_lower);
        add_j(uj, basis_status::at_upper);
        if (lk == -inf && uk == inf) add_k(0.0, basis_status::at_zero);
        if (lj == -inf && uj == inf) add_j(0.0, basis_status::at_zero);
        auto viol = [](double x, double l, double u) { return std::max({0.0, l - x, x - u}) / (1 + std::abs(x)); };
        double best = inf;
        for (const cand& c : cs) {
            const double w = std::max(viol(c.xj, lj, uj), viol(c.xk, lk, uk)) + c.mismatch;
            if (w < best) {
                best = w;
                s.x[j] = c.xj, s.x[k] = c.xk;
                s.b.col_status[j] = c.stj, s.b.col_status[k] = c.stk;
            }
        }
    }

    void undo(const reduction& r, solution& s, bool swaps, std::vector<double>& y) const {
        switch (r.what) {
        case kind::fix_column:
            s.x[r.col] = r.value;
            s.b.col_status[r.col] = r.status;
            break;
        case kind::drop_row:
            s.b.row_status[r.row] = basis_status::basic;
            if (!r.member_cols.empty() && !y.empty()) forcing_duals(r, s, y);
            break;
        case kind::singleton_row: {
            // The row's logical is basic unless the column is nonbasic at a bound this row set:
            // then the column becomes basic and the row's logical nonbasic at that side.
            const basis_status cs = s.b.col_status[r.col];
            s.b.row_status[r.row] = basis_status::basic;
            if (cs == basis_status::at_lower && r.set_lower) {
                s.b.col_status[r.col] = basis_status::basic;
                s.b.row_status[r.row] = r.lower_side;
            } else if (cs == basis_status::at_upper && r.set_upper) {
                s.b.col_status[r.col] = basis_status::basic;
                s.b.row_status[r.row] = r.upper_side;
            }
            break;
        }
        case kind::doubleton: {
            const int x = r.others[0].first;
            const double ax = r.others[0].second;
            s.x[r.col] = (r.value - ax * s.x[x]) / r.a;
            const basis_status xs = s.b.col_status[x];
            s.b.row_status[r.row] = basis_status::at_lower; // an equality
            s.b.col_status[r.col] = basis_status::basic;
            if (!swaps) break;
            if (xs == basis_status::at_lower && r.set_lower) {
                s.b.col_status[x] = basis_status::basic;
                s.b.col_status[r.col] = r.lower_side;
            } else if (xs == basis_status::at_upper && r.set_upper) {
                s.b.col_status[x] = basis_status::basic;
                s.b.col_status[r.col] = r.upper_side;
            }
            break;
        }
        case kind::substitute: {
            double sum = 0;
            for (auto [k, v] : r.others) sum += v * s.x[k];
            double rv = r.value;
            basis_status row_side = basis_status::at_lower;
            if (std::isnan(rv)) {
                // Zero cost: put x_j at a bound (or 0) if the row allows, else the row at a bound.
                const double target = std::isfinite(r.clo) ? r.clo : std::isfinite(r.cup) ? r.cup : 0.0;
                const double want = sum + r.a * target;
                rv = std::clamp(want, r.rlo, r.rup);
                if (rv == want) {
                    s.x[r.col] = target;
                    s.b.col_status[r.col] = std::isfinite(r.clo) ? basis_status::at_lower
                                            : std::isfinite(r.cup) ? basis_status::at_upper
                                                                    : basis_status::at_zero;
                    s.b.row_status[r.row] = basis_status::basic;
                    break;
                }
                row_side = rv == r.rlo ? basis_status::at_lower : basis_status::at_upper;
            } else
                row_side = rv == r.rlo ? basis_status::at_lower : basis_status::at_upper;
            s.x[r.col] = (rv - sum) / r.a;
            s.b.col_status[r.col] = basis_status::basic;
            s.b.row_status[r.row] = row_side;
            break;
        }
        case kind::duplicate_row: {
            // The kept row's binding side (its status; for an equality the dual's sign says which
            // side) goes to the removed row if that bound came from it: the removed row becomes
            // nonbasic at its matching side, takes the dual / lambda, and the kept row is basic.
            const int k = r.row, i = r.other;
            const double lambda = r.a;
            const basis_status si = s.b.row_status[i];
            s.b.row_status[k] = basis_status::basic;
            int side = si == basis_status::at_lower ? -1 : si == basis_status::at_upper ? 1 : 0;
            if (side != 0 && r.value == 1.0 && !y.empty() && y[i] != 0.0) side = y[i] > 0 ? -1 : 1;
            const bool from_removed = side < 0 ? r.set_lower : side > 0 ? r.set_upper : false;
            if (from_removed) {
                s.b.row_status[i] = basis_status::basic;
                s.b.row_status[k] = (side < 0) == (lambda > 0) ? basis_status::at_lower : basis_status::at_upper;
                if (!y.empty()) {
                    y[k] = y[i] / lambda;
                    y[i] = 0.0;
                }
            } else if (side != 0)
                s.b.row_status[i] = side < 0 ? basis_status::at_lower : basis_status::at_upper; // its own bound
            break;
        }
        case kind::duplicate_column: split_column(r, s);
            break;
        }
    }
};

/// Whether the basis matrix of b (columns of A, -I for the logicals, each scaled to
/// unit max norm) passes a fresh sparse LU with the simplex's residual check.
inline bool basis_factorizes(const lp_problem& p, const basis& b) {
    std::vector<Eigen::Triplet<double>> t;
    int k = 0;
    for (int j = 0; j < p.num_cols(); ++j) {
        if (b.col_status[j] != basis_status::basic) continue;
        double big = 0;
        for (int q = p.matrix.start[j]; q < p.matrix.start[j + 1]; ++q) big = std::max(big, std::abs(p.matrix.value[q]));
        for (int q = p.matrix.start[j]; q < p.matrix.start[j + 1]; ++q)
            t.emplace_back(p.matrix.index[q], k, p.matrix.value[q] / big);
        ++k;
    }
    for (int i = 0; i < p.num_rows(); ++i)
        if (b.row_status[i] == basis_status::basic) t.emplace_back(i, k++, -1.0);
    if (k != p.num_rows()) return false;
    detail::basis_factor::sparse m(p.num_rows(), p.num_rows());
    m.setFromTriplets(t.begin(), t.end());
    m.makeCompressed();
    detail::basis_factor f;
    return f.factorize(m, detail::factor_accuracy);
}

/// The answer of solve_with_presolve: the original problem's solver after its final solve.
struct presolved_solve {
    termination status = termination::not_solved;
    presolve_outcome outcome = presolve_outcome::reduced;
    presolve_statistics presolve;
    bool fell_back = false;           ///< the original was solved from the slack basis
    std::string fallback_reason;      ///< why (a presolve proof, the reduced LP's status, the final status)
    int singular_bases = 0;           ///< postsolved bases the LU refused (0, 1: the swap-free one used, 2: slack basis)
    std::int64_t reduced_iterations = 0;
    std::int64_t final_iterations = 0; ///< of the warm (or fallback) solve of the original
    std::int64_t iterations = 0;       ///< all simplex iterations
    double seconds = 0.0;              ///< presolve, both solves and postsolve
    simplex_solver solver;             ///< loaded with the original problem
};

/// Presolves p, solves the reduced LP, postsolves, and re-solves the original warm from
/// the postsolved basis, so status, point and duals are the original LP's. A presolve
/// proof of infeasibility or unboundedness, a non-optimal reduced LP or a failed warm
/// solve fall back to solving the original from scratch.
inline presolved_solve solve_with_presolve(const lp_problem& p, const simplex_options& opt,
                                           presolve_options popt = {}) {
    const stopwatch clock;
    presolved_solve out;
    presolver pre(p, popt);
    out.outcome = pre.run();
    out.presolve = pre.statistics();
    out.solver = simplex_solver(p, opt);
    auto fallback = [&](std::string why) {
        out.fell_back = true;
        out.fallback_reason = std::move(why);
        out.solver.load(p);
        out.status = out.solver.solve();
        out.final_iterations = out.solver.statistics().iterations;
    };
    if (out.outcome != presolve_outcome::reduced) {
        fallback(std::string("presolve found the LP ") + to_string(out.outcome));
    } else {
        const lp_problem& red = pre.reduced();
        std::vector<double> xr, yr;
        basis br;
        termination rt = termination::optimal;
        if (red.num_cols() > 0) {
            simplex_solver rs(red, opt);
            rt = rs.solve();
            out.reduced_iterations = rs.statistics().iterations;
            xr = rs.primal();
            yr = rs.row_duals();
            br = rs.get_basis();
        }
        if (rt != termination::optimal) {
            fallback(std::string("reduced LP ") + std::string(to_string(rt)));
        } else {
            presolver::solution s = pre.postsolve(xr, br, true, yr);
            // A basis the LU refuses would go to the simplex's dense repair: try the one
            // without doubleton swaps, else start the original from its slack basis.
            if (!basis_factorizes(p, s.b)) {
                ++out.singular_bases;
                s = pre.postsolve(xr, br, false, yr);
                if (!basis_factorizes(p, s.b)) ++out.singular_bases;
            }
            if (out.singular_bases < 2) out.solver.set_basis(s.b);
            out.status = out.solver.solve();
            out.final_iterations = out.solver.statistics().iterations;
            if (out.status == termination::numerical_error) fallback("warm solve of the original: numerical_error");
        }
    }
    out.iterations = out.reduced_iterations + out.final_iterations;
    out.seconds = clock.elapsed_s();
    return out;
}

} // namespace scanplan::lp
