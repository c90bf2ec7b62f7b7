// LU factorization of a simplex basis: column singletons (logicals, mostly) peeled
// off, our Markowitz sparse LU (sparse_lu.hpp) on the rest, product-form eta updates.
#pragma once

#include "sparse_lu.hpp"

#include <Eigen/SparseCore>

#include <cmath>
#include <cstddef>
#include <random>
#include <utility>
#include <vector>

namespace scanplan::lp::detail {

/// B_0 with its column singletons S (distinct rows R_S, e.g. the logicals)
/// permuted last is [B11 0; B21 D], D diagonal, so only the bump B11 (rows
/// outside R_S, the other columns) goes to sparse_lu; B_k^{-1} = E_k
/// ... E_1 B_0^{-1} with one eta matrix per basis change since then.
class basis_factor {
public:
    using sparse = Eigen::SparseMatrix<double>;

    /// Factorizes B. Returns false when B is singular or so ill-conditioned
    /// that a solve fails a residual check (the caller then repairs the basis).
    /// A `time` that runs out stops it too (false, interrupted() true).
    bool factorize(const sparse& b, double accuracy, const budget* time = nullptr) {
        interrupted_ = false;
        etas_.clear();
        eta_nonzeros_ = 0;
        m_ = static_cast<int>(b.rows());
        ok_ = false;
        if (m_ == 0) {
            ok_ = true;
            return true;
        }
        // Column singletons with distinct rows leave the bump.
        singleton_row_.assign(m_, -1);
        singleton_value_.assign(m_, 0.0);
        std::vector<char> row_taken(m_, 0);
        for (int k = 0; k < m_; ++k) {
            int count = 0, row = -1;
            double value = 0.0;
            for (sparse::InnerIterator it(b, k); it; ++it)
                if (it.value() != 0.0) ++count, row = static_cast<int>(it.row()), value = it.value();
            if (count == 1 && !row_taken[row]) {
                row_taken[row] = 1;
                singleton_row_[k] = row;
                singleton_value_[k] = value;
            }
        }
        bump_col_.clear();
        bump_row_.clear();
        std::vector<int> local_row(m_, -1); // per row: its bump index, -1 for singleton rows
        singleton_pos_.clear();
        for (int k = 0; k < m_; ++k)
            (singleton_row_[k] < 0 ? bump_col_ : singleton_pos_).push_back(k);
        for (int i = 0; i < m_; ++i)
            if (!row_taken[i]) local_row[i] = static_cast<int>(bump_row_.size()), bump_row_.push_back(i);
        if (bump_col_.size() != bump_row_.size()) return false; // an empty column: singular
        const int nb = static_cast<int>(bump_col_.size());
        std::vector<Eigen::Triplet<double>> t11;
        b21_.assign(m_, {});
        for (int c = 0; c < nb; ++c)
            for (sparse::InnerIterator it(b, bump_col_[c]); it; ++it) {
                const int i = static_cast<int>(it.row());
                if (it.value() == 0.0) continue;
                if (local_row[i] >= 0)
                    t11.emplace_back(local_row[i], c, it.value());
                else
                    b21_[i].emplace_back(c, it.value());
            }
        sparse b11(nb, nb);
        b11.setFromTriplets(t11.begin(), t11.end());
        b11.makeCompressed();
        // Threshold pivoting lets entries grow (up to (1 + 1/threshold) per step), so a bump
        // the LU refuses or whose solve fails the residual check is factorized again with
        // the next, stabler threshold before B counts as singular.
        for (double threshold : pivot_thresholds) {
            if (nb > 0 && !lu_.factorize(b11, threshold, 1e-11, time)) {
                if (!lu_.interrupted()) continue; // no eligible pivot left
                interrupted_ = true;
                return false;
            }
            if (residual_ok(b, accuracy)) {
                pivot_threshold_ = threshold;
                ok_ = true;
                return true;
            }
            if (nb == 0) break; // no LU to take again
        }
        return false;
    }

    /// Pivot thresholds of the bump's LU, tried in turn (see factorize).
    static constexpr double pivot_thresholds[] = {0.1, 0.5, 0.9};
    /// The threshold of the last successful factorization.
    double pivot_threshold() const { return pivot_threshold_; }

    bool valid() const { return ok_; }
    int size() const { return m_; }
    int updates() const { return static_cast<int>(etas_.size()); }
    std::size_t eta_nonzeros() const { return eta_nonzeros_; }

    /// Solves B x = rhs in place.
    void ftran(Eigen::VectorXd& x) const {
        if (m_ == 0) return;
        solve_b0(x);
        for (const eta& e : etas_) {
            const double xr = x[e.row] / e.pivot;
            x[e.row] = xr;
            if (xr != 0.0)
                for (std::size_t k = 0; k < e.index.size(); ++k) x[e.index[k]] -= e.value[k] * xr;
        }
    }

    /// Solves B^T y = rhs in place.
    void btran(Eigen::VectorXd& y) const {
        if (m_ == 0) return;
        for (auto it = etas_.rbegin(); it != etas_.rend(); ++it) {
            const eta& e = *it;
            double s = y[e.row];
            for (std::size_t k = 0; k < e.index.size(); ++k) s -= e.value[k] * y[e.index[k]];
            y[e.row] = s / e.pivot;
        }
        solve_b0_transposed(y);
    }

    /// Records the basis change at position `row` whose entering column has
    /// B^{-1} a_q = alpha (alpha[row] is the pivot).
    void update(int row, const Eigen::VectorXd& alpha, double drop_tolerance) {
        eta e;
        e.row = row;
        e.pivot = alpha[row];
        for (int i = 0; i < m_; ++i)
            if (i != row && std::abs(alpha[i]) > drop_tolerance) {
                e.index.push_back(i);
                e.value.push_back(alpha[i]);
            }
        eta_nonzeros_ += e.index.size() + 1;
        etas_.push_back(std::move(e));
    }

    /// A singular basis's repair: positions `drop[k]` of B leave, the logicals of rows
    /// `rows[k]` enter there (the pairing is arbitrary); empty when B has full rank at
    /// `tolerance`. `interrupted` when `time` ran out first.
    struct repair {
        std::vector<int> drop, rows;
        bool interrupted = false;
    };

    /// The repair of a singular B by a rank-revealing sparse LU (sparse_lu::
    /// factorize_rank_revealing: pivots while any active entry reaches `tolerance`, with
    /// threshold partial pivoting at `threshold`). Its r pivots give a nonsingular r x r
    /// submatrix B_PQ, so replacing the unpivoted columns by the unit columns of the
    /// unpivoted rows gives, rows and columns permuted, [B_PQ 0; B_RQ I] (the logicals' -1
    /// aside), nonsingular. All of B goes to the LU: its column singletons cost no fill and
    /// a tiny one counts as singular. No dense work, so it costs about one factorization.
    static repair singular_repair(const sparse& b, double tolerance, double threshold = 0.5,
                                  const budget* time = nullptr) {
        repair out;
        sparse_lu lu;
        if (lu.factorize_rank_revealing(b, threshold, tolerance, time) < 0) {
            out.interrupted = lu.interrupted();
            return out;
        }
        out.drop = lu.unpivoted_columns();
        out.rows = lu.unpivoted_rows();
        return out;
    }

    /// Whether the last factorize stopped because its budget ran out.
    bool interrupted() const { return interrupted_; }

private:
    /// Residual check: B_0 v = B v must give back v (to `accuracy`) for a fixed pseudo-random v.
    bool residual_ok(const sparse& b, double accuracy) const {
        std::mt19937 rng(12345u);
        std::uniform_real_distribution<double> u(0.5, 1.5);
        Eigen::VectorXd v(m_);
        for (int i = 0; i < m_; ++i) v[i] = u(rng);
        Eigen::VectorXd back = b * v;
        solve_b0(back);
        return back.allFinite() && (back - v).lpNorm<Eigen::Infinity>() <= accuracy;
    }

    /// B_0 x = r in place (r by rows, x by positions).
    void solve_b0(Eigen::VectorXd& x) const {
        const int nb = static_cast<int>(bump_col_.size());
        Eigen::VectorXd& xb = scratch_bump_;
        xb.resize(nb);
        if (nb > 0) {
            for (int c = 0; c < nb; ++c) xb[c] = x[bump_row_[c]];
            lu_.solve(xb);
        }
        Eigen::VectorXd& out = scratch_full_;
        out.resize(m_);
        for (int c = 0; c < nb; ++c) out[bump_col_[c]] = xb[c];
        for (int k : singleton_pos_) {
            const int i = singleton_row_[k];
            double r = x[i];
            for (auto [c, a] : b21_[i]) r -= a * xb[c];
            out[k] = r / singleton_value_[k];
        }
        x.swap(out);
    }

    /// B_0^T y = r in place (r by positions, y by rows).
    void solve_b0_transposed(Eigen::VectorXd& y) const {
        const int nb = static_cast<int>(bump_col_.size());
        Eigen::VectorXd& out = scratch_full_;
        out.resize(m_);
        for (int k : singleton_pos_) out[singleton_row_[k]] = y[k] / singleton_value_[k];
        if (nb > 0) {
            Eigen::VectorXd& rb = scratch_bump_;
            rb.resize(nb);
            for (int c = 0; c < nb; ++c) rb[c] = y[bump_col_[c]];
            for (int k : singleton_pos_) {
                const int i = singleton_row_[k];
                for (auto [c, a] : b21_[i]) rb[c] -= a * out[i];
            }
            lu_.solve_transposed(rb);
            for (int c = 0; c < nb; ++c) out[bump_row_[c]] = rb[c];
        }
        y.swap(out);
    }

    std::vector<int> singleton_pos_;       ///< the positions of the singletons
    mutable Eigen::VectorXd scratch_full_, scratch_bump_; ///< solve work space (a solve is not reentrant)
    std::vector<int> singleton_row_;       ///< per position: its singleton's row, -1 in the bump
    std::vector<double> singleton_value_;  ///< per position: the singleton's value
    std::vector<int> bump_col_, bump_row_; ///< the bump's positions and rows, in local order
    std::vector<std::vector<std::pair<int, double>>> b21_; ///< per singleton row: (bump column, value)

    struct eta {
        int row = 0;
        double pivot = 1.0;
        std::vector<int> index;
        std::vector<double> value;
    };
    sparse_lu lu_; ///< the bump's LU
    std::vector<eta> etas_;
    std::size_t eta_nonzeros_ = 0;
    double pivot_threshold_ = 0.0;
    int m_ = 0;
    bool ok_ = false;
    bool interrupted_ = false;
};

} // namespace scanplan::lp::detail
