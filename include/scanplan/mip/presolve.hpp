// MIP presolve for the branch-and-cut: bound propagation, fixed columns, empty/singleton/redundant rows, coefficient
// tightening, probing, parallel and dominated columns, implied integers; and the map back to the original.
#pragma once

#include "../core/budget.hpp"
#include "../lp/lp_problem.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace scanplan::mip {

/// Which reductions run, and their tolerances. Bounds, coefficients and probing keep the set of
/// integer-feasible points (up to the tolerances); parallel columns map it onto the reduced problem's
/// (postsolve splits a merged column back); the dominance fixings (parallel columns with other costs,
/// dominated columns) drop feasible points but keep an optimal one. So the reduced problem has the same
/// optimum (or is infeasible or unbounded with the original), and any bound on it holds for the original.
struct presolve_settings {
    bool bounds = true;       ///< activity-based bound propagation, singleton rows to bounds, redundant rows dropped
    bool coefficients = true; ///< coefficient tightening of one-sided rows on integer columns
    bool probing = true;      ///< fix each binary to 0 and 1 and propagate: fix the other side when one is infeasible
    bool parallel = true;     ///< parallel columns: merged (proportional costs) or one fixed at a bound (dominance)
    bool dominated = true;    ///< a column dominated by one unbounded in the direction that helps: fixed at its bound
    bool implied_integers = true; ///< continuous columns integer in every feasible point: flagged (implied_integer())
    int max_passes = 20;
    double probing_seconds = 2.0;  ///< at most this long probing (also capped by the budget and a work limit)
    double feasibility = 1e-9;     ///< slack of the redundancy tests (relative to 1 + |row bound|)
    double infeasibility = 1e-6;   ///< violation that proves infeasibility (relative to 1 + |bound|)
    double integrality = 1e-6;     ///< an implied integer bound within this of an integer is rounded to it
    double max_bound = 1e9;        ///< implied bounds beyond this magnitude are not used
};

/// What one presolve did.
struct presolve_counts {
    int rows_removed = 0;
    int columns_removed = 0;
    int bounds_tightened = 0;       ///< column bound changes (integer bounds rounded), probing's included
    int coefficients_tightened = 0; ///< matrix coefficients reduced (with the row bound)
    int probing_fixings = 0;        ///< binaries fixed because one value is infeasible
    int probing_implications = 0;   ///< bound changes implied by a binary's value (found while probing)
    int parallel_merged = 0;        ///< columns merged into a parallel one (x_j + lambda x_k)
    int parallel_fixed = 0;         ///< columns fixed at a bound because a parallel one with other costs dominates
    int dominated_fixed = 0;        ///< columns fixed at a bound because a dominating column is unbounded
    int implied_integers = 0;       ///< continuous columns of the reduced problem flagged implied-integer
    double seconds = 0.0;
};

enum class presolve_status { reduced, infeasible };

/// Reduces a MIP (lp_problem plus integrality), builds the reduced problem and
/// maps points between the two spaces: postsolve() of a reduced solution is a
/// point of the original (the caller checks it against the original).
class mip_presolver {
public:
    mip_presolver(const lp::lp_problem& p, const std::vector<char>& is_int, presolve_settings s = {})
        : orig_(&p), set_(s), is_int_(is_int) {}

    presolve_status run(const budget& time = {}) {
        const auto t0 = std::chrono::steady_clock::now();
        init();
        if (!infeasible_ && set_.bounds) propagate_all(time);
        for (int pass = 0; pass < set_.max_passes && !infeasible_ && !time.exhausted(); ++pass) {
            const int before = counts_.bounds_tightened + counts_.coefficients_tightened + counts_.probing_fixings +
                               column_reductions();
            if (set_.coefficients) tighten_coefficients();
            if (!infeasible_ && set_.bounds) propagate_all(time);
            if (!infeasible_ && set_.probing && pass == 0) {
                probe(time);
                if (!infeasible_ && set_.bounds) propagate_all(time);
            }
            if (!infeasible_ && (set_.parallel || set_.dominated)) {
                if (set_.parallel) parallel_columns();
                if (set_.dominated) dominated_columns();
                if (!infeasible_ && set_.bounds) propagate_all(time);
            }
            if (counts_.bounds_tightened + counts_.coefficients_tightened + counts_.probing_fixings + column_reductions() ==
                before)
                break;
        }
        if (!infeasible_) build();
        counts_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return infeasible_ ? presolve_status::infeasible : presolve_status::reduced;
    }

    const lp::lp_problem& reduced() const { return red_; }
    const presolve_counts& counts() const { return counts_; }
    /// Original column of each reduced column (a merged column: the one it kept, x_j + lambda x_k).
    const std::vector<int>& kept_columns() const { return kept_cols_; }
    /// Per reduced column: a continuous column that is integer in every feasible point of the reduced
    /// problem (an equality row on integer columns with integral ratios and right-hand side), so cut
    /// generators may treat it as integer. Branching need not (it is integer once the others are).
    const std::vector<char>& implied_integer() const { return implied_int_; }

    /// A point of the reduced problem as a point of the original: removed columns at their fixed values,
    /// merged columns split back into their two within the bounds (the last merge first).
    std::vector<double> postsolve(const std::vector<double>& xr) const {
        std::vector<double> x(fixed_value_);
        for (std::size_t k = 0; k < kept_cols_.size() && k < xr.size(); ++k) x[kept_cols_[k]] = xr[k];
        for (auto it = merges_.rbegin(); it != merges_.rend(); ++it) split(*it, x);
        return x;
    }
    /// A point of the original as a point of the reduced problem (merged columns summed; the columns
    /// removed are dropped, whatever their value: the result need not be feasible).
    std::vector<double> reduce(const std::vector<double>& x0) const {
        std::vector<double> x(x0);
        for (const merge_record& r : merges_) x[r.j] += r.lambda * x[r.k];
        std::vector<double> xr(kept_cols_.size());
        for (std::size_t k = 0; k < kept_cols_.size(); ++k) xr[k] = x[kept_cols_[k]];
        return xr;
    }

private:
    struct entry {
        int col;
        double val;
    };
    /// Column k merged into column j: the reduced x_j stands for x_j + lambda x_k; the bounds are the two
    /// columns' at the merge.
    struct merge_record {
        int j, k;
        double lambda;
        double lj, uj, lk, uk;
        bool integer;
    };

    int column_reductions() const { return counts_.parallel_merged + counts_.parallel_fixed + counts_.dominated_fixed; }

    /// Splits the merged value x[j] into x_j + lambda x_k with both within their bounds: x_k as close to 0
    /// as the bounds allow (an integer for integer columns: the bounds and the value are integers then).
    static void split(const merge_record& r, std::vector<double>& x) {
        double v = x[r.j];
        if (r.integer) v = std::round(v);
        const double lam = r.lambda;
        // x_j = v - lam x_k in [lj, uj]
        double lo_t = lam > 0 ? (v - r.uj) / lam : (v - r.lj) / lam;
        double hi_t = lam > 0 ? (v - r.lj) / lam : (v - r.uj) / lam;
        if (r.integer) { // lam = +-1: exact integers, but guard the round-off all the same
            lo_t = std::ceil(lo_t - 1e-9);
            hi_t = std::floor(hi_t + 1e-9);
        }
        const double a = std::max(r.lk, lo_t), b = std::min(r.uk, hi_t);
        double xk;
        if (a <= b)
            xk = std::clamp(0.0, a, b);
        else // v outside the merged bounds by round-off: the nearer end
            xk = std::clamp(std::isfinite(a) ? a : b, r.lk, r.uk);
        if (!std::isfinite(xk)) xk = std::isfinite(r.lk) ? r.lk : (std::isfinite(r.uk) ? r.uk : 0.0);
        x[r.k] = xk;
        x[r.j] = v - lam * xk;
    }

    struct activity {
        double min = 0, max = 0; // finite parts
        int min_inf = 0, max_inf = 0;
        double abs_sum = 0; // sum of the finite |a_k bound_k| terms: the scale of the sums' round-off
    };

    // ------------------------------------------------------------------ setup
    void init() {
        const lp::lp_problem& p = *orig_;
        n_ = p.num_cols();
        m_ = p.num_rows();
        lo_ = p.col_lower;
        up_ = p.col_upper;
        rlo_ = p.row_lower;
        rup_ = p.row_upper;
        rows_.assign(m_, {});
        col_rows_.assign(n_, {});
        row_alive_.assign(m_, 1);
        col_alive_.assign(n_, 1);
        fixed_value_.assign(n_, 0.0);
        offset_ = p.objective_offset;
        sense_ = p.sense == lp::objective_sense::maximize ? -1.0 : 1.0;
        merges_.clear();
        for (int j = 0; j < n_; ++j)
            for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k)
                if (p.matrix.value[k] != 0.0) {
                    rows_[p.matrix.index[k]].push_back({j, p.matrix.value[k]});
                    col_rows_[j].push_back(p.matrix.index[k]);
                }
        for (int j = 0; j < n_; ++j) {
            if (is_int_[j]) {
                lo_[j] = std::ceil(lo_[j] - set_.integrality);
                up_[j] = std::floor(up_[j] + set_.integrality);
            }
            if (lo_[j] > up_[j]) {
                if (!is_int_[j] && lo_[j] - up_[j] <= set_.infeasibility * (1 + std::abs(up_[j])))
                    lo_[j] = up_[j];
                else
                    infeasible_ = true;
            }
        }
        for (int i = 0; i < m_; ++i)
            if (rlo_[i] > rup_[i]) infeasible_ = true;
        dirty_.assign(m_, 0);
        queue_.clear();
    }

    // ------------------------------------------------------------ activities
    activity row_activity(int i) const {
        activity a;
        for (const entry& e : rows_[i]) {
            const double l = lo_[e.col], u = up_[e.col];
            if (e.val > 0) {
                if (l > -lp::inf) a.min += e.val * l; else ++a.min_inf;
                if (u < lp::inf) a.max += e.val * u; else ++a.max_inf;
            } else {
                if (u < lp::inf) a.min += e.val * u; else ++a.min_inf;
                if (l > -lp::inf) a.max += e.val * l; else ++a.max_inf;
            }
            if (l > -lp::inf) a.abs_sum += std::abs(e.val * l);
            if (u < lp::inf) a.abs_sum += std::abs(e.val * u);
        }
        return a;
    }
    double tol_of(double b) const { return set_.feasibility * (1.0 + std::abs(b)); }
    double inf_tol_of(double b) const { return set_.infeasibility * (1.0 + std::abs(b)); }

    /// Sets a new lower (is_lower) or upper bound v on column j if it is tighter; integers are rounded.
    /// Returns false when the column's domain becomes empty (infeasible). `changed` is set on a change.
    /// `err` bounds the round-off in v (activities of large terms that cancel): the bound is relaxed by it.
    bool tighten(int j, bool is_lower, double v, bool& changed, double err = 0.0) {
        changed = false;
        if (!std::isfinite(v) || std::abs(v) > set_.max_bound) return true;
        if (is_int_[j]) {
            v = is_lower ? std::ceil(v - set_.integrality - err) : std::floor(v + set_.integrality + err);
        } else {
            // Relaxed a little against round-off, and only taken when it is worth it.
            const double slack = 1e-8 * (1.0 + std::abs(v)) + err;
            v = is_lower ? v - slack : v + slack;
            const double old = is_lower ? lo_[j] : up_[j];
            const double need = 1e-3 * std::max(1.0, std::abs(old) < lp::inf ? std::abs(old) : 1.0);
            if (std::abs(old) < lp::inf && (is_lower ? v < old + need : v > old - need)) {
                // Not worth it, unless it fixes the column.
                const double other = is_lower ? up_[j] : lo_[j];
                if (!(is_lower ? v >= other : v <= other)) return true;
            }
        }
        if (is_lower) {
            if (v <= lo_[j]) return true;
            if (v > up_[j]) {
                if (is_int_[j] || v - up_[j] > inf_tol_of(up_[j])) return false;
                v = up_[j];
            }
            record(j);
            lo_[j] = v;
        } else {
            if (v >= up_[j]) return true;
            if (v < lo_[j]) {
                if (is_int_[j] || lo_[j] - v > inf_tol_of(lo_[j])) return false;
                v = lo_[j];
            }
            record(j);
            up_[j] = v;
        }
        changed = true;
        return true;
    }
    void record(int j) {
        if (probing_) trail_.push_back({j, lo_[j], up_[j]});
    }

    /// Propagates row i on the current bounds: implied column bounds. Returns false when infeasible.
    /// Columns whose bounds change are passed to on_change.
    template <class F>
    bool propagate_row(int i, F&& on_change) {
        const activity a = row_activity(i);
        const double rl = rlo_[i], ru = rup_[i];
        if (a.min_inf == 0 && ru < lp::inf && a.min > ru + inf_tol_of(ru)) return false;
        if (a.max_inf == 0 && rl > -lp::inf && a.max < rl - inf_tol_of(rl)) return false;
        const bool up_side = ru < lp::inf && a.min_inf <= 1;
        const bool lo_side = rl > -lp::inf && a.max_inf <= 1;
        if (!up_side && !lo_side) return true;
        for (const entry& e : rows_[i]) {
            const int j = e.col;
            const double l = lo_[j], u = up_[j];
            // contribution of j to the min and max activities
            const double cmin = e.val > 0 ? l : u, cmax = e.val > 0 ? u : l;
            const bool cmin_inf = !std::isfinite(cmin), cmax_inf = !std::isfinite(cmax);
            if (std::abs(e.val) < 1e-9) continue;
            if (up_side) { // a_j x_j <= ru - (min activity of the rest)
                double rest;
                bool ok = true;
                if (a.min_inf == 0) rest = a.min - e.val * cmin;
                else if (cmin_inf) rest = a.min; // j holds the only infinite contribution
                else ok = false;
                if (ok) {
                    const double v = (ru - rest) / e.val;
                    const double err = 1e-12 * (std::abs(ru) + a.abs_sum) / std::abs(e.val);
                    bool ch = false;
                    if (!tighten(j, e.val < 0, v, ch, err)) return false;
                    if (ch) on_change(j);
                }
            }
            if (lo_side) { // a_j x_j >= rl - (max activity of the rest)
                double rest;
                bool ok = true;
                if (a.max_inf == 0) rest = a.max - e.val * cmax;
                else if (cmax_inf) rest = a.max;
                else ok = false;
                if (ok) {
                    const double v = (rl - rest) / e.val;
                    const double err = 1e-12 * (std::abs(rl) + a.abs_sum) / std::abs(e.val);
                    bool ch = false;
                    if (!tighten(j, e.val > 0, v, ch, err)) return false;
                    if (ch) on_change(j);
                }
            }
            // The activities above are from before any change in this row: still valid (bounds only shrink),
            // merely weaker; the row is queued again when its columns change.
        }
        return true;
    }

    void push(int i) {
        if (row_alive_[i] && !dirty_[i]) {
            dirty_[i] = 1;
            queue_.push_back(i);
        }
    }

    /// Removes a fixed column: its value goes into the row bounds and the objective.
    void remove_fixed(int j) {
        const double v = lo_[j];
        col_alive_[j] = 0;
        fixed_value_[j] = v;
        offset_ += orig_->cost[j] * v;
        ++counts_.columns_removed;
        for (int i : col_rows_[j]) {
            if (!row_alive_[i]) continue;
            auto& r = rows_[i];
            for (std::size_t k = 0; k < r.size(); ++k)
                if (r[k].col == j) {
                    const double s = r[k].val * v;
                    if (rlo_[i] > -lp::inf) rlo_[i] -= s;
                    if (rup_[i] < lp::inf) rup_[i] -= s;
                    r.erase(r.begin() + static_cast<std::ptrdiff_t>(k));
                    break;
                }
            push(i);
        }
        col_rows_[j].clear();
    }

    void drop_row(int i) {
        row_alive_[i] = 0;
        ++counts_.rows_removed;
    }

    /// Empty, singleton and redundant rows of the current bounds; false when infeasible.
    bool simplify_row(int i) {
        auto& r = rows_[i];
        if (r.empty()) {
            if (rlo_[i] > inf_tol_of(rlo_[i]) || rup_[i] < -inf_tol_of(rup_[i])) return false;
            drop_row(i);
            return true;
        }
        if (r.size() == 1) { // l <= a x <= u: bounds of x
            const entry e = r[0];
            bool ch1 = false, ch2 = false;
            const double vl = rlo_[i] > -lp::inf ? rlo_[i] / e.val : (e.val > 0 ? -lp::inf : lp::inf);
            const double vu = rup_[i] < lp::inf ? rup_[i] / e.val : (e.val > 0 ? lp::inf : -lp::inf);
            const double nl = e.val > 0 ? vl : vu, nu = e.val > 0 ? vu : vl;
            const auto sane = [&](double v) { return !std::isfinite(v) || std::abs(v) <= set_.max_bound * 1e3; };
            if (std::abs(e.val) >= 1e-7 && sane(nl) && sane(nu)) {
                // An exact bound (no "worth it" test for a continuous column: the row goes away).
                if (!exact_bound(e.col, nl, nu, ch1, ch2)) return false;
                drop_row(i);
                if (ch1 || ch2) bound_changed(e.col);
                return true;
            }
        }
        const activity a = row_activity(i);
        if (a.min_inf == 0 && rup_[i] < lp::inf && a.min > rup_[i] + inf_tol_of(rup_[i])) return false;
        if (a.max_inf == 0 && rlo_[i] > -lp::inf && a.max < rlo_[i] - inf_tol_of(rlo_[i])) return false;
        if (rlo_[i] > -lp::inf && a.min_inf == 0 && a.min >= rlo_[i] - tol_of(rlo_[i])) rlo_[i] = -lp::inf;
        if (rup_[i] < lp::inf && a.max_inf == 0 && a.max <= rup_[i] + tol_of(rup_[i])) rup_[i] = lp::inf;
        if (rlo_[i] == -lp::inf && rup_[i] == lp::inf) drop_row(i);
        return true;
    }

    /// Bounds [nl, nu] on column j from a singleton row, intersected with its own.
    bool exact_bound(int j, double nl, double nu, bool& ch1, bool& ch2) {
        if (is_int_[j]) {
            nl = std::ceil(nl - set_.integrality);
            nu = std::floor(nu + set_.integrality);
        }
        if (nl > lo_[j]) {
            lo_[j] = nl;
            ch1 = true;
        }
        if (nu < up_[j]) {
            up_[j] = nu;
            ch2 = true;
        }
        if (lo_[j] > up_[j]) { // crossed within the tolerance: fix at the column's own bound, never outside it
            if (is_int_[j] || lo_[j] - up_[j] > inf_tol_of(up_[j])) return false;
            const double v = ch1 && !ch2 ? up_[j] : (ch2 && !ch1 ? lo_[j] : 0.5 * (lo_[j] + up_[j]));
            lo_[j] = up_[j] = v;
        }
        counts_.bounds_tightened += (ch1 ? 1 : 0) + (ch2 ? 1 : 0);
        return true;
    }

    void bound_changed(int j) {
        for (int i : col_rows_[j]) push(i);
        if (lo_[j] == up_[j] && col_alive_[j]) remove_fixed(j);
    }

    /// Propagation to a fixed point (or the work limit) with row simplification: every row queued.
    void propagate_all(const budget& time) {
        for (int j = 0; j < n_; ++j)
            if (col_alive_[j] && lo_[j] == up_[j]) remove_fixed(j);
        for (int i = 0; i < m_; ++i) push(i);
        run_queue(time, all_rows_limit);
    }

    /// The work limit of run_queue: base + per_entry * (nnz + rows) row entries. `full` is the accounting
    /// of a propagation of every row (a row is charged before the limit test, the clock read every 1024
    /// units); otherwise (after a few changes, while probing) a row is charged after it and the clock read
    /// for each row.
    struct queue_limit {
        std::int64_t base;
        std::int64_t per_entry;
        bool full;
    };
    static constexpr queue_limit all_rows_limit{50, 20, true};
    static constexpr queue_limit changes_limit{1000, 2, false};

    /// Runs the queued rows (simplified, then propagated; columns that change queue their rows) until the
    /// queue is empty; past the work limit the queue is drained with row simplification only. Sets
    /// infeasible_ on an empty domain.
    void run_queue(const budget& time, queue_limit lim) {
        std::int64_t work = 0;
        std::int64_t limit = lim.base;
        for (const auto& r : rows_) limit += lim.per_entry * static_cast<std::int64_t>(r.size() + 1);
        std::size_t head = 0;
        while (head < queue_.size()) {
            const int i = queue_[head++];
            dirty_[i] = 0;
            if (!row_alive_[i]) continue;
            if (!simplify_row(i)) {
                infeasible_ = true;
                break;
            }
            if (!row_alive_[i]) continue;
            const std::int64_t cost = static_cast<std::int64_t>(rows_[i].size()) + 1;
            if (lim.full) {
                work += cost;
                if (work > limit || ((work & 1023) == 0 && time.exhausted())) continue; // drain without propagating
            } else {
                if (work > limit || time.exhausted()) continue;
                work += cost;
            }
            std::vector<int> changed;
            if (!propagate_row(i, [&](int j) { changed.push_back(j); })) {
                infeasible_ = true;
                break;
            }
            counts_.bounds_tightened += static_cast<int>(changed.size());
            for (int j : changed) bound_changed(j);
            if (head > 4096 && head * 2 > queue_.size()) { // compact
                queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(head));
                head = 0;
            }
        }
        for (std::size_t h = head; h < queue_.size(); ++h) dirty_[queue_[h]] = 0;
        queue_.clear();
    }

    // ------------------------------------------------- coefficient tightening
    /// For a row  sum a_k x_k <= b  with finite maximum activity M: an integer column j with a_j > 0 and
    /// M - a_j < b leaves the row redundant unless x_j = u_j; with d = b - (M - a_j), a_j - d and b - d u_j
    /// define the same integer points and a tighter LP (a_j < 0: the same at x_j = l_j). >= rows are negated.
    void tighten_coefficients() {
        for (int i = 0; i < m_; ++i) {
            if (!row_alive_[i]) continue;
            const bool le = rup_[i] < lp::inf && rlo_[i] == -lp::inf;
            const bool ge = rlo_[i] > -lp::inf && rup_[i] == lp::inf;
            if (!le && !ge) continue;
            const double sg = le ? 1.0 : -1.0; // work on sg * row <= sg * bound
            double b = le ? rup_[i] : -rlo_[i];
            activity a = row_activity(i);
            if ((le ? a.max_inf : a.min_inf) != 0) continue;
            double M = le ? a.max : -a.min;
            if (M <= b + tol_of(b)) continue; // redundant: dropped by the propagation
            bool any = false;
            auto& r = rows_[i];
            for (auto& e : r) {
                const int j = e.col;
                if (!is_int_[j] || lo_[j] == up_[j]) continue;
                const double aj = sg * e.val;
                const double margin = 1e-7 * std::max(1.0, std::abs(aj)) + tol_of(b);
                if (aj > 0) {
                    if (!(M - aj < b - margin)) continue;
                    const double d = b - (M - aj);
                    e.val = sg * (aj - d);
                    b -= d * up_[j];
                    M -= d * up_[j];
                } else {
                    if (!(M + aj < b - margin)) continue;
                    const double d = b - (M + aj);
                    e.val = sg * (aj + d);
                    b += d * lo_[j];
                    M += d * lo_[j];
                }
                if (std::abs(e.val) <= 1e-12 * std::max(1.0, std::abs(aj))) e.val = 0.0;
                ++counts_.coefficients_tightened;
                any = true;
            }
            if (!any) continue;
            r.erase(std::remove_if(r.begin(), r.end(), [](const entry& e) { return e.val == 0.0; }), r.end());
            if (le)
                rup_[i] = b;
            else
                rlo_[i] = -b;
        }
    }

    // ---------------------------------------------------------------- probing
    struct trail_entry {
        int col;
        double lo, up;
    };

    /// Propagates from the given changed columns on the current bounds; false when infeasible.
    bool probe_propagate(std::vector<int> changed, std::int64_t work_limit, std::int64_t& total_work) {
        std::vector<int> q;
        for (int j : changed)
            for (int i : col_rows_[j]) push_probe(i, q);
        std::int64_t work = 0;
        bool ok = true;
        for (std::size_t h = 0; h < q.size(); ++h) {
            const int i = q[h];
            dirty_[i] = 0;
            if (!ok || work > work_limit) continue;
            work += static_cast<std::int64_t>(rows_[i].size()) + 1;
            if (!propagate_row(i, [&](int j) {
                    for (int r : col_rows_[j]) push_probe(r, q);
                }))
                ok = false;
        }
        for (int i : q) dirty_[i] = 0;
        total_work += work;
        return ok;
    }
    void push_probe(int i, std::vector<int>& q) {
        if (row_alive_[i] && !dirty_[i]) {
            dirty_[i] = 1;
            q.push_back(i);
        }
    }
    void undo(std::size_t mark) {
        while (trail_.size() > mark) {
            const trail_entry& t = trail_.back();
            lo_[t.col] = t.lo;
            up_[t.col] = t.up;
            trail_.pop_back();
        }
    }

    void probe(const budget& time) {
        const budget cap = time.at_most(set_.probing_seconds);
        std::int64_t nnz = 0;
        for (const auto& r : rows_) nnz += static_cast<std::int64_t>(r.size());
        const std::int64_t per_probe = std::max<std::int64_t>(1000, nnz / 10);
        // All of probing gets about a hundred passes over the matrix: on long set-partitioning rows each
        // probe touches most of it.
        const std::int64_t total_limit = std::max<std::int64_t>(1000000, 100 * nnz);
        std::int64_t total = 0;
        std::vector<int> cand;
        for (int j = 0; j < n_; ++j)
            if (col_alive_[j] && is_int_[j] && lo_[j] == 0.0 && up_[j] == 1.0 && !col_rows_[j].empty()) cand.push_back(j);
        // Columns in many rows first: their values say the most.
        std::stable_sort(cand.begin(), cand.end(), [&](int a, int b) { return col_rows_[a].size() > col_rows_[b].size(); });
        pos_.assign(n_, -1);
        for (std::size_t c = 0; c < cand.size(); ++c) {
            if (total > total_limit || ((c & 15) == 0 && cap.exhausted())) break;
            const int j = cand[c];
            if (!col_alive_[j] || lo_[j] != 0.0 || up_[j] != 1.0) continue;
            bool feasible[2];
            std::vector<trail_entry> side[2];
            for (int v = 0; v < 2; ++v) {
                probing_ = true;
                const std::size_t mark = trail_.size();
                record(j);
                lo_[j] = up_[j] = v;
                feasible[v] = probe_propagate({j}, per_probe, total);
                // what this side implied: the changed bounds
                side[v].clear();
                if (feasible[v])
                    for (std::size_t k = mark + 1; k < trail_.size(); ++k) side[v].push_back({trail_[k].col, 0, 0});
                for (auto& t : side[v]) {
                    t.lo = lo_[t.col];
                    t.up = up_[t.col];
                }
                undo(mark);
                probing_ = false;
            }
            if (!feasible[0] && !feasible[1]) {
                infeasible_ = true;
                return;
            }
            if (!feasible[0] || !feasible[1]) {
                const double v = feasible[0] ? 0.0 : 1.0;
                lo_[j] = up_[j] = v;
                ++counts_.probing_fixings;
                ++counts_.bounds_tightened;
                bound_changed(j);
                run_queue(time, changes_limit);
                if (infeasible_) return;
                continue;
            }
            counts_.probing_implications += static_cast<int>(side[0].size() + side[1].size());
            // A bound both sides imply holds globally: the weaker of the two.
            std::vector<std::pair<int, std::pair<double, double>>> both;
            for (std::size_t k = 0; k < side[1].size(); ++k) pos_[side[1][k].col] = static_cast<int>(k);
            for (const auto& t0e : side[0])
                if (const int k = pos_[t0e.col]; k >= 0) {
                    const auto& t1e = side[1][static_cast<std::size_t>(k)];
                    both.push_back({t0e.col, {std::min(t0e.lo, t1e.lo), std::max(t0e.up, t1e.up)}});
                    pos_[t0e.col] = -1;
                }
            for (const auto& t1e : side[1]) pos_[t1e.col] = -1;
            bool any = false;
            for (const auto& [k, b] : both) {
                if (!col_alive_[k]) continue;
                bool ch1 = false, ch2 = false;
                if (!tighten(k, true, b.first, ch1) || !tighten(k, false, b.second, ch2)) {
                    infeasible_ = true;
                    return;
                }
                if (ch1 || ch2) {
                    counts_.bounds_tightened += (ch1 ? 1 : 0) + (ch2 ? 1 : 0);
                    bound_changed(k);
                    any = true;
                }
            }
            if (any) {
                run_queue(time, changes_limit);
                if (infeasible_) return;
            }
        }
    }

    // ------------------------------------------------------- parallel columns
    /// The alive columns' entries (row, value) from the alive rows, rows ascending.
    std::vector<std::vector<entry>> column_entries() const {
        std::vector<std::vector<entry>> cols(n_);
        for (int i = 0; i < m_; ++i)
            if (row_alive_[i])
                for (const entry& e : rows_[i])
                    if (col_alive_[e.col]) cols[e.col].push_back({i, e.val});
        return cols;
    }
    double cost_of(int j) const { return sense_ * orig_->cost[j]; }
    bool same_type(int j, int k) const { return (is_int_[j] != 0) == (is_int_[k] != 0); }

    /// Columns j, k with a_k = lambda a_j on the same rows and of the same type (integers: lambda = +-1).
    /// Costs c_k = lambda c_j: merged (x_j + lambda x_k, bounds summed); else a shift of t along
    /// (x_j + lambda t, x_k - t) keeps every row and changes the cost by t (lambda c_j - c_k), so when x_j
    /// is unbounded in the direction of the shift that helps, x_k is fixed at its bound (docs/mip.md).
    void parallel_columns() {
        const auto cols = column_entries();
        std::vector<std::pair<std::uint64_t, int>> keys;
        for (int j = 0; j < n_; ++j) {
            if (!col_alive_[j] || cols[j].empty() || lo_[j] == up_[j]) continue;
            const double s = cols[j][0].val;
            std::uint64_t h = is_int_[j] ? 0x9e3779b97f4a7c15ULL : 0x1234567ULL;
            for (const entry& e : cols[j]) {
                const double r = std::clamp(e.val / s * 1048576.0, -4e18, 4e18);
                const auto q = static_cast<std::int64_t>(std::llround(r));
                h = (h ^ static_cast<std::uint64_t>(e.col)) * 0x100000001b3ULL;
                h = (h ^ static_cast<std::uint64_t>(q)) * 0x100000001b3ULL;
            }
            keys.push_back({h, j});
        }
        std::sort(keys.begin(), keys.end());
        for (std::size_t g = 0; g < keys.size();) {
            std::size_t e = g + 1;
            while (e < keys.size() && keys[e].first == keys[g].first) ++e;
            for (std::size_t a = g + 1; a < e; ++a) {
                const int k = keys[a].second;
                // against the earlier columns of the group still alive (a few)
                for (std::size_t b = g, tries = 0; b < a && tries < 8; ++b) {
                    const int j = keys[b].second;
                    if (!col_alive_[j] || !col_alive_[k] || lo_[j] == up_[j] || lo_[k] == up_[k]) continue;
                    ++tries;
                    double lam = 0;
                    if (!parallel(cols[j], cols[k], lam)) continue;
                    if (!same_type(j, k)) continue;
                    if (is_int_[j] && std::abs(std::abs(lam) - 1.0) > 1e-12) continue;
                    if (is_int_[j]) lam = lam > 0 ? 1.0 : -1.0;
                    const double cj = cost_of(j), ck = cost_of(k), d = ck - lam * cj;
                    if (std::abs(d) <= 1e-9 * (1.0 + std::abs(ck) + std::abs(lam * cj))) {
                        merge(j, k, lam);
                        break;
                    }
                    if (fix_parallel(j, k, lam, d) || fix_parallel(k, j, 1.0 / lam, -d / lam)) break;
                }
            }
            g = e;
        }
    }
    /// a_k = lambda a_j (same rows, each entry within 1e-9 relative).
    static bool parallel(const std::vector<entry>& cj, const std::vector<entry>& ck, double& lam) {
        if (cj.size() != ck.size() || cj.empty()) return false;
        lam = ck[0].val / cj[0].val;
        for (std::size_t t = 0; t < cj.size(); ++t) {
            if (cj[t].col != ck[t].col) return false;
            if (std::abs(ck[t].val - lam * cj[t].val) > 1e-9 * std::max(1.0, std::abs(ck[t].val))) return false;
        }
        return true;
    }
    /// a_k = lam a_j, d = c_k - lam c_j != 0: the shift (x_j + lam t, x_k - t) improves the cost for t of
    /// the sign of d; x_j unbounded that way: x_k at its lower bound (d > 0) or upper bound (d < 0).
    bool fix_parallel(int j, int k, double lam, double d) {
        const bool up_dir = (d > 0) == (lam > 0); // x_j moves up
        if (up_dir ? up_[j] < lp::inf : lo_[j] > -lp::inf) return false;
        const double v = d > 0 ? lo_[k] : up_[k];
        if (!std::isfinite(v)) return false;
        fix_column(k, v);
        ++counts_.parallel_fixed;
        return true;
    }
    void fix_column(int k, double v) {
        lo_[k] = up_[k] = v;
        ++counts_.bounds_tightened;
        bound_changed(k);
    }
    /// Merges column k into j: x_j' = x_j + lam x_k, same coefficients and cost as x_j.
    void merge(int j, int k, double lam) {
        merges_.push_back({j, k, lam, lo_[j], up_[j], lo_[k], up_[k], is_int_[j] != 0});
        const double nl = lam > 0 ? lo_[j] + lam * lo_[k] : lo_[j] + lam * up_[k];
        const double nu = lam > 0 ? up_[j] + lam * up_[k] : up_[j] + lam * lo_[k];
        lo_[j] = std::isfinite(nl) ? nl : -lp::inf;
        up_[j] = std::isfinite(nu) ? nu : lp::inf;
        col_alive_[k] = 0;
        for (int i : col_rows_[k]) {
            auto& r = rows_[i];
            r.erase(std::remove_if(r.begin(), r.end(), [k](const entry& e) { return e.col == k; }), r.end());
        }
        col_rows_[k].clear();
        ++counts_.parallel_merged;
        ++counts_.columns_removed;
        bound_changed(j);
    }

    // ------------------------------------------------------ dominated columns
    /// x_j dominates x_k in direction s (+1 or -1) when the shift (x_j + s t, x_k - s t), t >= 0, keeps
    /// every row and does not raise the cost: s (a_ij - a_ik) <= 0 on each finite <= side, >= 0 on each
    /// finite >= side (so equal in equality and ranged rows), s (c_j - c_k) <= 0; and t may be any value
    /// x_k takes (x_k integer, or both continuous). If x_j is unbounded in direction s, x_k is fixed at
    /// its lower (s = +1) or upper (s = -1) bound: any point moves there, feasible and no worse (docs/mip.md).
    void dominated_columns() {
        const auto cols = column_entries();
        std::int64_t nnz = 0;
        for (const auto& c : cols) nnz += static_cast<std::int64_t>(c.size());
        std::int64_t work = 0;
        const std::int64_t limit = 200000 + 50 * nnz;
        std::vector<double> aj(m_, 0.0);
        std::vector<int> stamp_j(m_, -1), stamp_k(m_, -1), seen(n_, -1);
        int stamp = 0, kstamp = 0;
        for (int j = 0; j < n_ && work < limit; ++j) {
            if (!col_alive_[j] || cols[j].empty()) continue;
            for (const double s : {1.0, -1.0}) {
                if (s > 0 ? up_[j] < lp::inf : lo_[j] > -lp::inf) continue;
                ++stamp;
                for (const entry& e : cols[j]) {
                    aj[e.col] = e.val;
                    stamp_j[e.col] = stamp;
                }
                seen[j] = stamp;
                std::vector<int> ks;
                for (const entry& re : cols[j]) {
                    if (work >= limit) break;
                    ks.clear();
                    for (const entry& ke : rows_[re.col])
                        if (seen[ke.col] != stamp) {
                            seen[ke.col] = stamp;
                            ks.push_back(ke.col);
                        }
                    for (const int k : ks) { // (a fixing changes the rows)
                        if (!col_alive_[k] || !col_alive_[j] || lo_[k] == up_[k]) continue;
                        if (!is_int_[k] && is_int_[j]) continue; // the shift t must be a value x_k can move by
                        const double v = s > 0 ? lo_[k] : up_[k];
                        if (!std::isfinite(v)) continue;
                        if (s * (cost_of(j) - cost_of(k)) > 0) continue;
                        work += static_cast<std::int64_t>(cols[k].size() + cols[j].size());
                        if (!dominates(cols[j], cols[k], aj, stamp_j, stamp, stamp_k, ++kstamp, s)) continue;
                        fix_column(k, v);
                        ++counts_.dominated_fixed;
                    }
                    work += static_cast<std::int64_t>(rows_[re.col].size());
                }
            }
        }
    }
    /// The row conditions of dominated_columns (aj/stamp_j: column j's entries by row).
    bool dominates(const std::vector<entry>& cj, const std::vector<entry>& ck, const std::vector<double>& aj,
                   const std::vector<int>& stamp_j, int jstamp, std::vector<int>& stamp_k, int kstamp, double s) const {
        const auto ok = [&](int i, double diff) { // diff = s (a_ij - a_ik)
            const double tol = 1e-12 * (1.0 + std::abs(diff));
            if (rup_[i] < lp::inf && diff > tol) return false;
            if (rlo_[i] > -lp::inf && diff < -tol) return false;
            return true;
        };
        // (entries are (row, value) here)
        for (const entry& e : ck) stamp_k[e.col] = kstamp;
        for (const entry& e : ck) {
            const double a = stamp_j[e.col] == jstamp ? aj[e.col] : 0.0;
            if (!ok(e.col, s * (a - e.val))) return false;
        }
        for (const entry& e : cj)
            if (stamp_k[e.col] != kstamp && !ok(e.col, s * e.val)) return false;
        return true;
    }

    // ------------------------------------------------------- implied integers
    /// Continuous reduced column j in an equality row sum a_k x_k = b whose other columns are integer with
    /// a_k / a_j and b / a_j integers: x_j = b / a_j - sum (a_k / a_j) x_k is an integer.
    void find_implied_integers(const std::vector<int>& new_col) {
        implied_int_.assign(kept_cols_.size(), 0);
        const auto integral = [](double v) { return std::abs(v - std::round(v)) <= 1e-9 * std::max(1.0, std::abs(v)); };
        for (int i = 0; i < m_; ++i) {
            if (!row_alive_[i] || rows_[i].empty() || rlo_[i] != rup_[i] || !std::isfinite(rlo_[i])) continue;
            int cont = -1, nc = 0;
            for (const entry& e : rows_[i])
                if (!is_int_[e.col]) {
                    cont = e.col;
                    ++nc;
                }
            if (nc != 1) continue;
            const double aj = [&] {
                for (const entry& e : rows_[i])
                    if (e.col == cont) return e.val;
                return 0.0;
            }();
            if (!integral(rlo_[i] / aj)) continue;
            bool all = true;
            for (const entry& e : rows_[i])
                if (e.col != cont && !integral(e.val / aj)) all = false;
            if (!all) continue;
            const int r = new_col[cont];
            if (r >= 0 && !implied_int_[r]) {
                implied_int_[r] = 1;
                ++counts_.implied_integers;
            }
        }
    }

    // ------------------------------------------------------------------ build
    void build() {
        for (int j = 0; j < n_; ++j)
            if (col_alive_[j] && lo_[j] == up_[j]) remove_fixed(j);
        const lp::lp_problem& p = *orig_;
        red_ = lp::lp_problem{};
        red_.name = p.name;
        red_.sense = p.sense;
        red_.objective_name = p.objective_name;
        red_.objective_offset = offset_;
        std::vector<int> new_col(n_, -1);
        kept_cols_.clear();
        for (int j = 0; j < n_; ++j) {
            if (!col_alive_[j]) continue;
            new_col[j] = static_cast<int>(kept_cols_.size());
            kept_cols_.push_back(j);
            red_.cost.push_back(p.cost[j]);
            red_.col_lower.push_back(lo_[j]);
            red_.col_upper.push_back(up_[j]);
            red_.col_kind.push_back(p.col_kind[j]);
            red_.col_names.push_back(j < static_cast<int>(p.col_names.size()) ? p.col_names[j] : std::string());
        }
        std::vector<lp::triplet> t;
        int nr = 0;
        for (int i = 0; i < m_; ++i) {
            if (!row_alive_[i]) continue;
            if (rows_[i].empty()) { // emptied by the last removals
                if (rlo_[i] > inf_tol_of(rlo_[i]) || rup_[i] < -inf_tol_of(rup_[i])) {
                    infeasible_ = true;
                    return;
                }
                drop_row(i);
                continue;
            }
            for (const entry& e : rows_[i]) t.push_back({nr, new_col[e.col], e.val});
            red_.row_lower.push_back(rlo_[i]);
            red_.row_upper.push_back(rup_[i]);
            red_.row_names.push_back(i < static_cast<int>(p.row_names.size()) ? p.row_names[i] : std::string());
            ++nr;
        }
        red_.matrix = lp::csc_matrix::from_triplets(nr, static_cast<int>(kept_cols_.size()), std::move(t));
        implied_int_.assign(kept_cols_.size(), 0);
        if (set_.implied_integers) find_implied_integers(new_col);
    }

    const lp::lp_problem* orig_;
    presolve_settings set_;
    std::vector<char> is_int_;
    int n_ = 0, m_ = 0;
    std::vector<double> lo_, up_, rlo_, rup_;
    std::vector<std::vector<entry>> rows_;
    std::vector<std::vector<int>> col_rows_;
    std::vector<char> row_alive_, col_alive_, dirty_;
    std::vector<int> queue_;
    std::vector<double> fixed_value_;
    double offset_ = 0.0;
    bool infeasible_ = false;
    bool probing_ = false;
    std::vector<trail_entry> trail_;
    std::vector<int> pos_;
    presolve_counts counts_;
    lp::lp_problem red_;
    std::vector<int> kept_cols_;
    std::vector<merge_record> merges_;
    std::vector<char> implied_int_;
    double sense_ = 1.0; ///< the costs as a minimization: -1 for a maximization
};

} // namespace scanplan::mip
