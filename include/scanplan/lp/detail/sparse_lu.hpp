// Sparse LU of a square matrix (the simplex basis's bump): Markowitz pivots with threshold
// partial pivoting, and triangular solves that skip zeros, so sparse right-hand sides stay cheap.
#pragma once

#include "../../core/budget.hpp"

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace scanplan::lp::detail {

/// P A Q = L U of a square sparse A by right-looking Gaussian elimination. Each step takes
/// the pivot of least Markowitz cost (r-1)(c-1) among a few columns and rows of least count
/// (Suhl & Suhl: counts 1, 2, ... in turn, stopping after a few eligible candidates), where an
/// eligible pivot has |a_ij| >= threshold * max_k |a_kj| over its active column and
/// |a_ij| >= an absolute tolerance. L (unit diagonal) and U are each kept by columns and by
/// rows, so that every triangular solve runs by the columns of the factor it applies (the
/// rows of U and L are the columns of U^T and L^T) and skips each column whose multiplier
/// is exactly zero: its cost follows the nonzeros it touches, plus one pass over the pivots.
/// factorize_rank_revealing carries on past a singular step instead (empty lines are never
/// candidates) and stops only when no active entry is eligible: its pivots are a maximal
/// nonsingular part, for the basis repair. Both poll an optional budget every few steps.
class sparse_lu {
public:
    /// Factorizes the square matrix a. Returns false when some step finds no eligible pivot
    /// (a structurally or numerically singular a) or `time` runs out (interrupted() then
    /// says so); the factors are then unusable.
    bool factorize(const Eigen::SparseMatrix<double>& a, double pivot_threshold = 0.1,
                   double absolute_pivot_tolerance = 1e-11, const budget* time = nullptr) {
        if (a.rows() != a.cols()) {
            clear_factors();
            ok_ = interrupted_ = false;
            return false;
        }
        return eliminate_all(a, pivot_threshold, absolute_pivot_tolerance, false, time) == n_;
    }

    /// Rank-revealing factorization: like factorize, but a step with no eligible pivot left
    /// (every active entry below absolute_pivot_tolerance, empty lines included) ends the
    /// elimination instead of failing it, and the lines pivoted so far are kept. Returns the
    /// number of pivots r, the numerical rank: the r pivot rows and columns (pivot_rows(),
    /// pivot_columns()) give a nonsingular submatrix, and the n - r others (unpivoted_rows(),
    /// unpivoted_columns()) are what a basis repair swaps for logicals. Factors usable for
    /// solves only when r = n. -1 when a is not square or `time` ran out.
    int factorize_rank_revealing(const Eigen::SparseMatrix<double>& a, double pivot_threshold = 0.1,
                                 double absolute_pivot_tolerance = 1e-11, const budget* time = nullptr) {
        if (a.rows() != a.cols()) {
            clear_factors();
            ok_ = interrupted_ = false;
            return -1;
        }
        const int rank = eliminate_all(a, pivot_threshold, absolute_pivot_tolerance, true, time);
        return interrupted_ ? -1 : rank;
    }

    /// The pivots of the last factorization in order: a(pivot_rows()[k], pivot_columns()[k]).
    const std::vector<int>& pivot_rows() const { return pivot_row_; }
    const std::vector<int>& pivot_columns() const { return pivot_col_; }
    /// The rows and columns without a pivot after a rank-revealing factorization, ascending.
    std::vector<int> unpivoted_rows() const { return unpivoted(pivot_row_); }
    std::vector<int> unpivoted_columns() const { return unpivoted(pivot_col_); }
    /// After a rank-revealing factorization of rank r: column c of the returned n x d matrix
    /// (d = rows.size(), each an unpivoted row) is the left null vector y of the factored
    /// part with y_R = e_c on the unpivoted rows R: with P A Q = L [U11 U12; 0 S], y^T A =
    /// (e_c^T S on the unpivoted columns), about 0. Solves L^T y = e_R by the columns of L in
    /// reverse pivot order: y_{p_s} = -sum_i l_is y_i. O(d nnz(L)).
    Eigen::MatrixXd left_null_vectors(const std::vector<int>& rows) const {
        const int d = static_cast<int>(rows.size());
        Eigen::MatrixXd y = Eigen::MatrixXd::Zero(n_, d);
        for (int c = 0; c < d; ++c) {
            y(rows[c], c) = 1.0;
            for (int s = static_cast<int>(pivot_row_.size()) - 1; s >= 0; --s) {
                double sum = 0.0;
                for (int e = l_col_start_[s]; e < l_col_start_[s + 1]; ++e) sum += l_col_value_[e] * y(l_col_row_[e], c);
                y(pivot_row_[s], c) = -sum;
            }
        }
        return y;
    }

    /// The same on the right: column c of the returned n x d matrix (d = cols.size(), each
    /// an unpivoted column) is the null vector z with z_C = e_c on the unpivoted columns C:
    /// A z = (S e_c on the unpivoted rows), about 0. Solves U11 z_Q = -U12 e_c by the rows
    /// of U in reverse pivot order: z_{q_s} = -(sum_j u_sj z_j) / u_ss. O(d nnz(U)).
    Eigen::MatrixXd right_null_vectors(const std::vector<int>& cols) const {
        const int d = static_cast<int>(cols.size());
        Eigen::MatrixXd z = Eigen::MatrixXd::Zero(n_, d);
        for (int c = 0; c < d; ++c) {
            z(cols[c], c) = 1.0;
            for (int s = static_cast<int>(pivot_col_.size()) - 1; s >= 0; --s) {
                double sum = 0.0;
                for (int e = u_row_start_[s]; e < u_row_start_[s + 1]; ++e) sum += u_row_value_[e] * z(u_row_col_[e], c);
                z(pivot_col_[s], c) = -sum / pivot_value_[s];
            }
        }
        return z;
    }

    /// Whether the last factorization stopped because its budget ran out.
    bool interrupted() const { return interrupted_; }

    /// Solves A x = b in place (b given in x); needs a successful factorize.
    void solve(Eigen::VectorXd& x) const {
        // L y = P b, column by column in pivot order; y_k ends up in x[pivot_row_[k]].
        for (int k = 0; k < n_; ++k) {
            const double y = x[pivot_row_[k]];
            if (y == 0.0) continue;
            for (int e = l_col_start_[k]; e < l_col_start_[k + 1]; ++e) x[l_col_row_[e]] -= l_col_value_[e] * y;
        }
        // U z = y, column by column in reverse pivot order; z_k replaces y_k.
        for (int k = n_ - 1; k >= 0; --k) {
            double& r = x[pivot_row_[k]];
            if (r == 0.0) continue;
            const double z = r / pivot_value_[k];
            r = z;
            for (int e = u_col_start_[k]; e < u_col_start_[k + 1]; ++e) x[u_col_row_[e]] -= u_col_value_[e] * z;
        }
        // x = Q z.
        scratch_.resize(n_);
        for (int k = 0; k < n_; ++k) scratch_[pivot_col_[k]] = x[pivot_row_[k]];
        x.swap(scratch_);
    }

    /// Solves A^T y = b in place (b given in y); needs a successful factorize.
    void solve_transposed(Eigen::VectorXd& y) const {
        // U^T w = Q^T b by the rows of U in pivot order; w_k ends up in y[pivot_col_[k]].
        for (int k = 0; k < n_; ++k) {
            double& r = y[pivot_col_[k]];
            if (r == 0.0) continue;
            const double w = r / pivot_value_[k];
            r = w;
            for (int e = u_row_start_[k]; e < u_row_start_[k + 1]; ++e) y[u_row_col_[e]] -= u_row_value_[e] * w;
        }
        // L^T v = w by the rows of L in reverse pivot order; v_k replaces w_k.
        for (int k = n_ - 1; k >= 0; --k) {
            const double v = y[pivot_col_[k]];
            if (v == 0.0) continue;
            for (int e = l_row_start_[k]; e < l_row_start_[k + 1]; ++e) y[l_row_col_[e]] -= l_row_value_[e] * v;
        }
        // y = P^T v.
        scratch_.resize(n_);
        for (int k = 0; k < n_; ++k) scratch_[pivot_row_[k]] = y[pivot_col_[k]];
        y.swap(scratch_);
    }

    /// Stored entries of L (below the unit diagonal) and U (with its diagonal).
    std::size_t nonzeros() const { return l_col_row_.size() + u_row_col_.size() + pivot_value_.size(); }
    int size() const { return n_; }
    bool valid() const { return ok_; }

private:
    /// Cancellation results this small are dropped from the active submatrix.
    static constexpr double drop_tolerance = 1e-14;
    /// The pivot search stops after this many rows or columns with an eligible pivot.
    static constexpr int search_limit = 4;

    /// The budget is polled every this many elimination steps (one clock read each).
    static constexpr int time_check_interval = 16;

    /// Loads a (square) and eliminates until n pivots, no eligible pivot (or, unless
    /// carry_on, an empty line) or the end of `time`; returns the number of pivots. A full
    /// set of pivots also builds the solve copies and makes the factors valid.
    int eliminate_all(const Eigen::SparseMatrix<double>& a, double threshold, double absolute_tolerance,
                      bool carry_on, const budget* time) {
        clear_factors();
        ok_ = interrupted_ = false;
        n_ = static_cast<int>(a.rows());
        load_active(a);
        for (int step = 0; step < n_; ++step) {
            if (time && step % time_check_interval == time_check_interval - 1 && time->exhausted()) {
                interrupted_ = true;
                return step;
            }
            // An empty row or column: singular. The rank-revealing mode leaves it unpivoted
            // (count-0 lines are never pivot candidates) and goes on with the rest.
            if (!carry_on && (columns_.head[0] >= 0 || rows_.head[0] >= 0)) return step;
            const pivot_choice pivot = find_pivot(threshold, absolute_tolerance);
            if (pivot.row < 0) return step;
            eliminate(pivot.row, pivot.col);
        }
        build_solve_copies();
        ok_ = true;
        return n_;
    }

    /// 0..n-1 without the given (distinct) indices, ascending.
    std::vector<int> unpivoted(const std::vector<int>& pivoted) const {
        std::vector<char> has(n_, 0);
        for (int k : pivoted) has[k] = 1;
        std::vector<int> out;
        for (int k = 0; k < n_; ++k)
            if (!has[k]) out.push_back(k);
        return out;
    }

    /// Rows or columns of the active submatrix in doubly linked lists by their count.
    struct count_lists {
        std::vector<int> head, next, prev, count;
        void reset(int n) {
            head.assign(n + 1, -1);
            next.assign(n, -1);
            prev.assign(n, -1);
            count.assign(n, -1);
        }
        void insert(int k, int c) {
            count[k] = c;
            prev[k] = -1;
            next[k] = head[c];
            if (head[c] >= 0) prev[head[c]] = k;
            head[c] = k;
        }
        void remove(int k) {
            if (prev[k] >= 0)
                next[prev[k]] = next[k];
            else
                head[count[k]] = next[k];
            if (next[k] >= 0) prev[next[k]] = prev[k];
            count[k] = -1;
        }
        void move(int k, int c) {
            remove(k);
            insert(k, c);
        }
    };

    struct pivot_choice {
        int row = -1, col = -1;
        long long cost = std::numeric_limits<long long>::max();
        double ratio = 0.0; ///< |a_ij| / max |a_kj|: the tie-breaker
    };

    void clear_factors() {
        n_ = 0;
        pivot_row_.clear();
        pivot_col_.clear();
        pivot_value_.clear();
        l_col_start_.assign(1, 0);
        l_col_row_.clear();
        l_col_value_.clear();
        u_row_start_.assign(1, 0);
        u_row_col_.clear();
        u_row_value_.clear();
    }

    /// Copies a into the active submatrix (values by columns, patterns by rows as well).
    void load_active(const Eigen::SparseMatrix<double>& a) {
        col_row_.resize(n_);
        col_value_.resize(n_);
        row_col_.resize(n_);
        for (int k = 0; k < n_; ++k) {
            col_row_[k].clear();
            col_value_[k].clear();
            row_col_[k].clear();
        }
        for (int j = 0; j < n_; ++j)
            for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it) {
                if (it.value() == 0.0) continue;
                const int i = static_cast<int>(it.row());
                col_row_[j].push_back(i);
                col_value_[j].push_back(it.value());
                row_col_[i].push_back(j);
            }
        columns_.reset(n_);
        rows_.reset(n_);
        for (int k = 0; k < n_; ++k) {
            columns_.insert(k, static_cast<int>(col_row_[k].size()));
            rows_.insert(k, static_cast<int>(row_col_[k].size()));
        }
        col_max_.assign(n_, 0.0);
        col_max_valid_.assign(n_, 0);
        stamp_.assign(n_, 0);
        stamp_position_.assign(n_, 0);
        stamp_counter_ = 0;
    }

    /// max |a_ij| over the active column j (cached until the column changes).
    double column_max(int j) {
        if (!col_max_valid_[j]) {
            double m = 0.0;
            for (double v : col_value_[j]) m = std::max(m, std::abs(v));
            col_max_[j] = m;
            col_max_valid_[j] = 1;
        }
        return col_max_[j];
    }

    /// a_ij of the active submatrix (it must be there).
    double active_value(int i, int j) const {
        const std::vector<int>& rows = col_row_[j];
        for (std::size_t e = 0; e < rows.size(); ++e)
            if (rows[e] == i) return col_value_[j][e];
        return 0.0;
    }

    /// Markowitz search over the columns, then the rows, of count 1, 2, ...: the cheapest
    /// eligible pivot among the first search_limit lines that have one (row -1: none at all).
    pivot_choice find_pivot(double threshold, double absolute_tolerance) {
        pivot_choice best;
        int searched = 0;
        auto consider = [&](int i, int j, long long cost, double ratio) {
            if (cost < best.cost || (cost == best.cost && ratio > best.ratio)) best = {i, j, cost, ratio};
        };
        for (int count = 1; count <= n_; ++count) {
            const long long lower_bound = static_cast<long long>(count - 1) * (count - 1);
            for (int j = columns_.head[count]; j >= 0; j = columns_.next[j]) {
                const double cmax = column_max(j);
                bool eligible = false;
                for (std::size_t e = 0; e < col_row_[j].size(); ++e) {
                    const double v = std::abs(col_value_[j][e]);
                    if (v < absolute_tolerance || v < threshold * cmax) continue;
                    eligible = true;
                    const int i = col_row_[j][e];
                    consider(i, j, static_cast<long long>(count - 1) * (rows_.count[i] - 1), v / cmax);
                }
                if (eligible && (++searched >= search_limit || best.cost <= lower_bound)) return best;
            }
            for (int i = rows_.head[count]; i >= 0; i = rows_.next[i]) {
                bool eligible = false;
                for (int j : row_col_[i]) {
                    const double v = std::abs(active_value(i, j));
                    const double cmax = column_max(j);
                    if (v < absolute_tolerance || v < threshold * cmax) continue;
                    eligible = true;
                    consider(i, j, static_cast<long long>(count - 1) * (columns_.count[j] - 1), v / cmax);
                }
                if (eligible && (++searched >= search_limit || best.cost <= lower_bound)) return best;
            }
            // Every line left has count > count, so no candidate there costs less than count^2.
            if (best.row >= 0 && best.cost <= static_cast<long long>(count) * count) return best;
        }
        return best;
    }

    /// Pivots on a_pq: column q gives L's next column, row p gives U's next row, and
    /// the rest of the active submatrix gets a_ij -= l_i * u_j (fill-in added, tiny results dropped).
    void eliminate(int p, int q) {
        const double pivot = active_value(p, q);
        pivot_row_.push_back(p);
        pivot_col_.push_back(q);
        pivot_value_.push_back(pivot);
        // Column q leaves the active submatrix; its other entries over the pivot are L's column.
        const std::size_t l_begin = l_col_row_.size();
        for (std::size_t e = 0; e < col_row_[q].size(); ++e) {
            const int i = col_row_[q][e];
            erase_value(row_col_[i], q);
            if (i == p) continue;
            l_col_row_.push_back(i);
            l_col_value_.push_back(col_value_[q][e] / pivot);
        }
        l_col_start_.push_back(static_cast<int>(l_col_row_.size()));
        col_row_[q].clear();
        col_value_[q].clear();
        columns_.remove(q);
        // Row p leaves; its entries are U's row.
        const std::size_t u_begin = u_row_col_.size();
        for (int j : row_col_[p]) {
            std::vector<int>& rows = col_row_[j];
            for (std::size_t e = 0; e < rows.size(); ++e)
                if (rows[e] == p) {
                    u_row_col_.push_back(j);
                    u_row_value_.push_back(col_value_[j][e]);
                    rows[e] = rows.back();
                    rows.pop_back();
                    col_value_[j][e] = col_value_[j].back();
                    col_value_[j].pop_back();
                    break;
                }
        }
        u_row_start_.push_back(static_cast<int>(u_row_col_.size()));
        row_col_[p].clear();
        rows_.remove(p);
        // The rank-one update of the columns that row p touches.
        const std::size_t l_end = l_col_row_.size(), u_end = u_row_col_.size();
        for (std::size_t ue = u_begin; ue < u_end; ++ue) {
            const int j = u_row_col_[ue];
            const double u = u_row_value_[ue];
            std::vector<int>& rows = col_row_[j];
            std::vector<double>& values = col_value_[j];
            const std::uint64_t stamp = ++stamp_counter_;
            for (std::size_t e = 0; e < rows.size(); ++e) {
                stamp_[rows[e]] = stamp;
                stamp_position_[rows[e]] = static_cast<int>(e);
            }
            bool cancelled = false;
            for (std::size_t le = l_begin; le < l_end; ++le) {
                const int i = l_col_row_[le];
                const double delta = l_col_value_[le] * u;
                if (stamp_[i] == stamp) {
                    double& v = values[stamp_position_[i]];
                    v -= delta;
                    if (std::abs(v) <= drop_tolerance) cancelled = true;
                } else {
                    rows.push_back(i);
                    values.push_back(-delta);
                    row_col_[i].push_back(j);
                }
            }
            if (cancelled) drop_tiny_entries(j);
            col_max_valid_[j] = 0;
            columns_.move(j, static_cast<int>(rows.size()));
        }
        for (std::size_t le = l_begin; le < l_end; ++le) {
            const int i = l_col_row_[le];
            rows_.move(i, static_cast<int>(row_col_[i].size()));
        }
    }

    /// Removes the entries of column j at most drop_tolerance in magnitude.
    void drop_tiny_entries(int j) {
        std::vector<int>& rows = col_row_[j];
        std::vector<double>& values = col_value_[j];
        std::size_t kept = 0;
        for (std::size_t e = 0; e < rows.size(); ++e) {
            if (std::abs(values[e]) <= drop_tolerance) {
                erase_value(row_col_[rows[e]], j);
                continue;
            }
            rows[kept] = rows[e];
            values[kept] = values[e];
            ++kept;
        }
        rows.resize(kept);
        values.resize(kept);
    }

    /// Removes one occurrence of value from an unordered list.
    static void erase_value(std::vector<int>& list, int value) {
        for (std::size_t e = 0; e < list.size(); ++e)
            if (list[e] == value) {
                list[e] = list.back();
                list.pop_back();
                return;
            }
    }

    /// U by columns (for solve) and L by rows (for solve_transposed) from the factors as
    /// eliminated (L by columns, U by rows); indices are where the solves keep each value.
    void build_solve_copies() {
        std::vector<int> step_of_row(n_), step_of_col(n_);
        for (int k = 0; k < n_; ++k) step_of_row[pivot_row_[k]] = k, step_of_col[pivot_col_[k]] = k;
        // U's entry (row step k, column j) goes to column step_of_col[j], indexed by pivot_row_[k].
        u_col_start_.assign(n_ + 1, 0);
        for (int j : u_row_col_) ++u_col_start_[step_of_col[j] + 1];
        for (int k = 0; k < n_; ++k) u_col_start_[k + 1] += u_col_start_[k];
        u_col_row_.resize(u_row_col_.size());
        u_col_value_.resize(u_row_col_.size());
        std::vector<int> fill(u_col_start_.begin(), u_col_start_.end() - 1);
        for (int k = 0; k < n_; ++k)
            for (int e = u_row_start_[k]; e < u_row_start_[k + 1]; ++e) {
                const int to = fill[step_of_col[u_row_col_[e]]]++;
                u_col_row_[to] = pivot_row_[k];
                u_col_value_[to] = u_row_value_[e];
            }
        // L's entry (row i, column step k) goes to row step_of_row[i], indexed by pivot_col_[k].
        l_row_start_.assign(n_ + 1, 0);
        for (int i : l_col_row_) ++l_row_start_[step_of_row[i] + 1];
        for (int k = 0; k < n_; ++k) l_row_start_[k + 1] += l_row_start_[k];
        l_row_col_.resize(l_col_row_.size());
        l_row_value_.resize(l_col_row_.size());
        fill.assign(l_row_start_.begin(), l_row_start_.end() - 1);
        for (int k = 0; k < n_; ++k)
            for (int e = l_col_start_[k]; e < l_col_start_[k + 1]; ++e) {
                const int to = fill[step_of_row[l_col_row_[e]]]++;
                l_row_col_[to] = pivot_col_[k];
                l_row_value_[to] = l_col_value_[e];
            }
    }

    // The factors: pivot k is a(pivot_row_[k], pivot_col_[k]) = pivot_value_[k].
    std::vector<int> pivot_row_, pivot_col_;
    std::vector<double> pivot_value_;
    std::vector<int> l_col_start_, l_col_row_;   ///< L by columns (pivot steps), original rows
    std::vector<double> l_col_value_;
    std::vector<int> l_row_start_, l_row_col_;   ///< L by rows (pivot steps), pivot columns of the entries' steps
    std::vector<double> l_row_value_;
    std::vector<int> u_row_start_, u_row_col_;   ///< U by rows (pivot steps), original columns
    std::vector<double> u_row_value_;
    std::vector<int> u_col_start_, u_col_row_;   ///< U by columns (pivot steps), pivot rows of the entries' steps
    std::vector<double> u_col_value_;
    mutable Eigen::VectorXd scratch_;            ///< the permuted result (a solve is not reentrant)
    int n_ = 0;
    bool ok_ = false;
    bool interrupted_ = false;

    // Factorization work space, kept between calls for its memory.
    std::vector<std::vector<int>> col_row_;      ///< active submatrix by columns: rows ...
    std::vector<std::vector<double>> col_value_; ///< ... and values
    std::vector<std::vector<int>> row_col_;      ///< active submatrix by rows: columns (pattern only)
    count_lists columns_, rows_;                 ///< active columns and rows by count
    std::vector<double> col_max_;                ///< max |a_ij| of an active column ...
    std::vector<char> col_max_valid_;            ///< ... while valid
    std::vector<std::uint64_t> stamp_;           ///< per row: the column update that saw it last ...
    std::vector<int> stamp_position_;            ///< ... and its position in that column
    std::uint64_t stamp_counter_ = 0;
};

} // namespace scanplan::lp::detail
