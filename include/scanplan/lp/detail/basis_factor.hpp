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
    struct repair_result {
        std::vector<int> drop, rows;
        bool interrupted = false;
    };

    /// The repair of a singular B by a rank-revealing sparse LU (sparse_lu::
    /// factorize_rank_revealing: pivots while any active entry reaches `tolerance`, with
    /// threshold partial pivoting at `threshold`). Its r pivots give a nonsingular r x r
    /// submatrix B_PQ; the m - r unpivoted columns leave, and logicals of m - r rows S enter
    /// such that [B_Q E_S] is nonsingular (see deficiency_pairs). All of B goes to the LU:
    /// its column singletons cost no fill and a tiny one counts as singular. No dense
    /// factorization: about one sparse LU plus O(m d^2) for d = m - r <= max_null_vectors.
    static repair_result singular_repair(const sparse& b, double tolerance, double threshold = 0.5,
                                         const budget* time = nullptr) {
        repair_result out;
        sparse_lu lu;
        const int rank = lu.factorize_rank_revealing(b, threshold, tolerance, time);
        if (rank < 0) {
            out.interrupted = lu.interrupted();
            return out;
        }
        if (rank < b.rows())
            for (auto [k, i] : deficiency_pairs(lu, logical_rows(b))) out.drop.push_back(k), out.rows.push_back(i);
        return out;
    }

    /// Per row: whether b has its logical -e_i as a column (then it never enters again).
    static std::vector<char> logical_rows(const sparse& b) {
        std::vector<char> has_logical(b.rows(), 0);
        for (int k = 0; k < b.cols(); ++k) {
            int count = 0, row = -1;
            double value = 0.0;
            for (sparse::InnerIterator it(b, k); it; ++it)
                if (it.value() != 0.0) ++count, row = static_cast<int>(it.row()), value = it.value();
            if (count == 1 && value == -1.0) has_logical[row] = 1;
        }
        return has_logical;
    }

    /// After a rank-revealing LU of rank r < m: pairs (unpivoted column, row whose logical
    /// replaces it). Any m - r rows S with [B_Q E_S] nonsingular would do; the unpivoted rows
    /// R would, but with threshold pivoting they can be a badly conditioned choice (B^-1 of
    /// 1e26 on maros-r7), so S is picked from the left null vectors Y (Y^T B_Q = 0, and
    /// [B_Q E_S] is nonsingular iff Y_S is) by Gaussian elimination with row pivoting on Y,
    /// which makes Y_S well conditioned; past max_null_vectors, R itself. Likewise the
    /// columns that leave: any m - r with a nonsingular block Z_C of the right null vectors
    /// Z (B Z = 0) leave B's range to the rest, the unpivoted ones can leave the rest badly
    /// conditioned, so C is picked from Z the same way.
    static std::vector<std::pair<int, int>> deficiency_pairs(const sparse_lu& lu, const std::vector<char>& has_logical) {
        const int m = lu.size();
        std::vector<int> cols = lu.unpivoted_columns(), rows = lu.unpivoted_rows();
        const int d = static_cast<int>(rows.size());
        if (d <= max_null_vectors) {
            const std::vector<char> any(m, 0);
            pick_rows(lu.right_null_vectors(cols), any, cols);
            pick_rows(lu.left_null_vectors(rows), has_logical, rows);
        }
        std::vector<std::pair<int, int>> pairs;
        for (int c = 0; c < d; ++c) pairs.emplace_back(cols[c], rows[c]);
        return pairs;
    }

    /// Gaussian elimination with row pivoting on the n x d matrix v (excluded rows never
    /// pivot): its d pivot rows replace `picked` when all d are found.
    static void pick_rows(Eigen::MatrixXd v, const std::vector<char>& excluded, std::vector<int>& picked) {
        const int n = static_cast<int>(v.rows()), d = static_cast<int>(v.cols());
        std::vector<char> taken(n, 0);
        std::vector<int> chosen;
        for (int c = 0; c < d; ++c) {
            int best = -1;
            for (int i = 0; i < n; ++i)
                if (!taken[i] && !excluded[i] && (best < 0 || std::abs(v(i, c)) > std::abs(v(best, c)))) best = i;
            if (best < 0 || !(std::abs(v(best, c)) > 0.0)) return; // keep the LU's
            taken[best] = 1;
            chosen.push_back(best);
            for (int c2 = c + 1; c2 < d; ++c2) {
                const double f = v(best, c2) / v(best, c);
                if (f != 0.0) v.col(c2) -= f * v.col(c);
            }
        }
        picked = chosen;
    }

    /// The pivot tolerance and threshold of repair's rank-revealing LU.
    static constexpr double repair_tolerance = 1e-11;
    static constexpr double repair_threshold = 0.5;
    /// Deficiencies up to this many get their logicals' rows chosen from the left null
    /// vectors (a dense n x d matrix, O(n d^2) to pick from); more keep the LU's rows.
    static constexpr int max_null_vectors = 200;

    /// Repairs a B whose factorize (the last call on this object) failed, until B factorizes
    /// (true; valid() then) or `max_rounds` rounds or the budget run out (false). Each round
    /// takes a rank-revealing LU of all of b (column singletons cost no fill) and replaces
    /// columns of b by logicals -e_i, appending (position, row i) to `swaps`:
    /// - rank r < m: the m - r unpivoted columns leave, the logicals of deficiency_pairs'
    ///   rows enter;
    /// - full rank, yet factorize failed the residual check: B is ill-conditioned, which
    ///   threshold pivoting does not reveal. One step of inverse iteration on the LU, z = B^-1 u
    ///   and w = B^-T v for fixed pseudo-random u, v, gives B^-1 ~ z w^T / sigma_min, so the
    ///   column k of largest |z_k| leaves and the logical of the row i of largest |w_i| enters
    ///   (Sherman-Morrison: the new B is singular iff (B^-1)_ki = 0; this pair maximizes it).
    /// Rows whose logical is already a column of b are never chosen.
    bool repair(sparse& b, double accuracy, std::vector<std::pair<int, int>>& swaps, const budget* time = nullptr,
                int max_rounds = 100) {
        const int m = static_cast<int>(b.rows());
        sparse_lu lu;
        for (int round = 0; round < max_rounds; ++round) {
            const int rank = lu.factorize_rank_revealing(b, repair_threshold, repair_tolerance, time);
            if (rank < 0) {
                interrupted_ = lu.interrupted();
                return false;
            }
            const std::vector<char> has_logical = logical_rows(b);
            std::vector<std::pair<int, int>> pairs;
            if (rank < m) {
                pairs = deficiency_pairs(lu, has_logical);
            } else {
                std::mt19937 rng(2024u);
                std::uniform_real_distribution<double> u(0.5, 1.5);
                Eigen::VectorXd z(m), w(m);
                for (int i = 0; i < m; ++i) z[i] = (rng() % 2 ? 1.0 : -1.0) * u(rng);
                for (int i = 0; i < m; ++i) w[i] = (rng() % 2 ? 1.0 : -1.0) * u(rng);
                lu.solve(z);            // by columns (positions)
                lu.solve_transposed(w); // by rows
                int k_best = -1, i_best = -1;
                for (int k = 0; k < m; ++k)
                    if (k_best < 0 || std::abs(z[k]) > std::abs(z[k_best])) k_best = k;
                for (int i = 0; i < m; ++i)
                    if (!has_logical[i] && (i_best < 0 || std::abs(w[i]) > std::abs(w[i_best]))) i_best = i;
                if (k_best < 0 || i_best < 0) return false;
                pairs.emplace_back(k_best, i_best);
            }
            // b with the chosen columns replaced by logicals.
            std::vector<char> replaced(m, 0);
            std::vector<Eigen::Triplet<double>> t;
            for (auto [k, i] : pairs) {
                replaced[k] = 1;
                t.emplace_back(i, k, -1.0);
                swaps.emplace_back(k, i);
            }
            for (int k = 0; k < m; ++k)
                if (!replaced[k])
                    for (sparse::InnerIterator it(b, k); it; ++it) t.emplace_back(static_cast<int>(it.row()), k, it.value());
            b.setFromTriplets(t.begin(), t.end());
            b.makeCompressed();
            if (factorize(b, accuracy, time)) return true;
            if (interrupted_) return false;
        }
        return false;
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
