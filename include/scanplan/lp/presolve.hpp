// presolve: reductions of an LP before the simplex (empty, fixed, singleton, forcing,
// redundant, free-singleton, dominated) with a postsolve stack and a warm final re-solve.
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
    enum class kind : unsigned char { fix_column, drop_row, singleton_row, substitute, doubleton };

    /// One reduction. fix_column: col, value, status. drop_row: row (its logical becomes basic).
    /// singleton_row: row, col, which bound of col it set (lower/upper, with the row's side).
    /// substitute: col from row (coef a), r the row activity chosen (NaN: choose in postsolve),
    /// the row's other entries, the bounds of row and column at the time.
    /// doubleton: y = col eliminated by row (a y + a_x x = value, x = others[0]); set_lower /
    /// set_upper say that x's bound came from y's, lower_side / upper_side y's status then.
    struct reduction {
        kind what = kind::fix_column;
        int row = -1, col = -1;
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
