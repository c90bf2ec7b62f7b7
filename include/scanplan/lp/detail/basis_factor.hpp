// LU factorization of a simplex basis (Eigen's sparse LU, COLAMD ordering)
// with product-form eta updates between refactorizations.
#pragma once

#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include <cmath>
#include <cstddef>
#include <random>
#include <utility>
#include <vector>

namespace scanplan::lp::detail {

/// B = L U (from Eigen::SparseLU) times a product of eta matrices, one per
/// basis change since the last factorization: B_k^{-1} = E_k ... E_1 B_0^{-1}.
class basis_factor {
public:
    using sparse = Eigen::SparseMatrix<double>;

    /// Factorizes B. Returns false when B is singular or so ill-conditioned
    /// that a solve fails a residual check (the caller then repairs the basis).
    bool factorize(const sparse& b, double accuracy) {
        etas_.clear();
        eta_nonzeros_ = 0;
        m_ = static_cast<int>(b.rows());
        ok_ = false;
        if (m_ == 0) {
            ok_ = true;
            return true;
        }
        lu_.analyzePattern(b);
        lu_.factorize(b);
        if (lu_.info() != Eigen::Success) return false;
        // Residual check: B v = w must give back v for a fixed pseudo-random v.
        std::mt19937 rng(12345u);
        std::uniform_real_distribution<double> u(0.5, 1.5);
        Eigen::VectorXd v(m_);
        for (int i = 0; i < m_; ++i) v[i] = u(rng);
        Eigen::VectorXd w = b * v;
        Eigen::VectorXd back = lu_.solve(w);
        if (lu_.info() != Eigen::Success || !back.allFinite()) return false;
        if ((back - v).lpNorm<Eigen::Infinity>() > accuracy) return false;
        ok_ = true;
        return true;
    }

    bool valid() const { return ok_; }
    int size() const { return m_; }
    int updates() const { return static_cast<int>(etas_.size()); }
    std::size_t eta_nonzeros() const { return eta_nonzeros_; }

    /// Solves B x = rhs in place.
    void ftran(Eigen::VectorXd& x) const {
        if (m_ == 0) return;
        x = lu_.solve(x).eval();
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
        y = lu_.transpose().solve(y).eval();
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

    /// For a singular B: the columns that span a maximal nonsingular part and
    /// the rows they leave uncovered (for logicals to fill). Dense, rare.
    static std::pair<std::vector<int>, std::vector<int>> independent_columns(const sparse& b, double threshold) {
        const int m = static_cast<int>(b.rows());
        Eigen::MatrixXd dense = Eigen::MatrixXd(b);
        Eigen::FullPivLU<Eigen::MatrixXd> lu(dense);
        lu.setThreshold(threshold);
        const int rank = static_cast<int>(lu.rank());
        std::vector<int> cols, rows;
        const auto& q = lu.permutationQ().indices();
        for (int k = 0; k < rank; ++k) cols.push_back(q[k]);
        // P A Q = L U: row k of P A is row p^{-1}... the pivot rows are P^{-1}'s first `rank` entries.
        Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic> pinv = lu.permutationP().inverse();
        const auto& pi = pinv.indices();
        for (int k = rank; k < m; ++k) rows.push_back(pi[k]);
        return {cols, rows};
    }

private:
    struct eta {
        int row = 0;
        double pivot = 1.0;
        std::vector<int> index;
        std::vector<double> value;
    };
    mutable Eigen::SparseLU<sparse, Eigen::COLAMDOrdering<int>> lu_; // transpose() is non-const in Eigen
    std::vector<eta> etas_;
    std::size_t eta_nonzeros_ = 0;
    int m_ = 0;
    bool ok_ = false;
};

} // namespace scanplan::lp::detail
