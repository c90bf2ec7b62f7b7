// Tests of lp/detail/sparse_lu.hpp and of basis_factor on top of it: known solutions
// of random sparse systems, fill-free orders found, singular matrices refused.
#include <doctest/doctest.h>

#include <scanplan/lp/detail/basis_factor.hpp>
#include <scanplan/lp/detail/sparse_lu.hpp>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

using scanplan::lp::detail::basis_factor;
using scanplan::lp::detail::sparse_lu;
using sparse = Eigen::SparseMatrix<double>;

namespace {

double inf_norm(const Eigen::VectorXd& v) { return v.size() == 0 ? 0.0 : v.lpNorm<Eigen::Infinity>(); }

/// A value of random sign and a magnitude log-uniform in [lo, hi].
double mixed_value(std::mt19937& rng, double lo, double hi) {
    std::uniform_real_distribution<double> exponent(std::log10(lo), std::log10(hi));
    return (rng() % 2 ? 1.0 : -1.0) * std::pow(10.0, exponent(rng));
}

std::vector<int> random_permutation(int n, std::mt19937& rng) {
    std::vector<int> p(n);
    std::iota(p.begin(), p.end(), 0);
    std::shuffle(p.begin(), p.end(), rng);
    return p;
}

/// A random vector: every entry nonzero (dense) or about `nonzeros` of them.
Eigen::VectorXd random_vector(int n, std::mt19937& rng, int nonzeros = -1) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(n);
    if (nonzeros < 0) {
        for (int i = 0; i < n; ++i) v[i] = mixed_value(rng, 0.1, 10.0);
    } else {
        for (int k = 0; k < nonzeros; ++k) v[rng() % n] = mixed_value(rng, 0.1, 10.0);
    }
    return v;
}

/// Column j's scale: log-uniform in [0.1, 100], so that entries span 1e-3..1e3.
double column_scale(std::mt19937& rng) { return std::abs(mixed_value(rng, 0.1, 100.0)); }

/// A permuted diagonal (|d| in [1, 10]) plus up to `extra_per_column` entries of magnitude
/// [0.01, 1] in each column, every column then scaled by column_scale: entries of
/// magnitude 1e-3..1e3 in a matrix that is mostly well conditioned.
Eigen::MatrixXd random_sparse_matrix(int n, int extra_per_column, std::mt19937& rng) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    const std::vector<int> row_of = random_permutation(n, rng);
    for (int j = 0; j < n; ++j) {
        const double scale = column_scale(rng);
        const int extra = extra_per_column == 0 ? 0 : static_cast<int>(rng() % (extra_per_column + 1));
        for (int k = 0; k < extra; ++k) a(rng() % n, j) = scale * mixed_value(rng, 0.01, 1.0);
        a(row_of[j], j) = scale * mixed_value(rng, 1.0, 10.0);
    }
    return a;
}

/// Independent entries of magnitude 1e-3..1e3 on a permuted diagonal plus up to
/// `extra_per_column` per column: often very ill conditioned.
Eigen::MatrixXd wild_sparse_matrix(int n, int extra_per_column, std::mt19937& rng) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    const std::vector<int> row_of = random_permutation(n, rng);
    for (int j = 0; j < n; ++j) {
        a(row_of[j], j) = mixed_value(rng, 1e-3, 1e3);
        const int extra = extra_per_column == 0 ? 0 : static_cast<int>(rng() % (extra_per_column + 1));
        for (int k = 0; k < extra; ++k) a(rng() % n, j) = mixed_value(rng, 1e-3, 1e3);
    }
    return a;
}

/// A lower triangular matrix (|diagonal| in [1, 10], up to `below_per_column` entries of
/// magnitude [0.01, 1] below it, columns scaled) with rows and columns permuted at random.
Eigen::MatrixXd permuted_triangular(int n, int below_per_column, std::mt19937& rng) {
    Eigen::MatrixXd t = Eigen::MatrixXd::Zero(n, n);
    for (int j = 0; j < n; ++j) {
        const double scale = column_scale(rng);
        t(j, j) = scale * mixed_value(rng, 1.0, 10.0);
        if (j + 1 < n)
            for (int k = 0; k < below_per_column; ++k)
                t(j + 1 + static_cast<int>(rng() % (n - j - 1)), j) = scale * mixed_value(rng, 0.01, 1.0);
    }
    const std::vector<int> prow = random_permutation(n, rng), pcol = random_permutation(n, rng);
    Eigen::MatrixXd a(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) a(prow[i], pcol[j]) = t(i, j);
    return a;
}

/// ||A||_1 ||A^-1||_1 from a dense inverse (the matrices here are at most 400 x 400).
double condition_1(const Eigen::MatrixXd& a) {
    const Eigen::MatrixXd inverse = a.fullPivLu().inverse();
    return a.cwiseAbs().colwise().sum().maxCoeff() * inverse.cwiseAbs().colwise().sum().maxCoeff();
}

/// Condition numbers up to this get the strict checks.
constexpr double well_conditioned = 1e8;

/// Factorizes A and checks both solves on known solutions (b = A x_true, dense and sparse
/// x_true) and on random dense, sparse and unit right-hand sides. Always: the normwise
/// backward error ||A x - b|| / (||A|| ||x|| + ||b||), which no conditioning excuses. When
/// cond_1(A) <= well_conditioned (returns true then), also the forward error against
/// cond * 1e-14 and the residual ||A x - b||_inf <= 1e-9 (1 + ||b||_inf).
bool check_solves(sparse_lu& lu, const Eigen::MatrixXd& a, std::mt19937& rng) {
    const int n = static_cast<int>(a.rows());
    const sparse as = a.sparseView();
    REQUIRE(lu.factorize(as));
    CHECK(lu.valid());
    CHECK(lu.size() == n);
    const double cond = condition_1(a);
    const bool strict = cond <= well_conditioned;
    CAPTURE(cond);
    const Eigen::MatrixXd at = a.transpose();
    for (int transposed = 0; transposed < 2; ++transposed) {
        const Eigen::MatrixXd& m = transposed ? at : a;
        const double m_norm = m.cwiseAbs().rowwise().sum().maxCoeff();
        auto run = [&](Eigen::VectorXd& v) { transposed ? lu.solve_transposed(v) : lu.solve(v); };
        auto check_residual = [&](const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
            const double residual = inf_norm(m * x - b);
            CHECK(x.allFinite());
            CHECK(residual <= 1e-14 * (m_norm * inf_norm(x) + inf_norm(b)));
            if (strict) CHECK(residual <= 1e-9 * (1.0 + inf_norm(b)));
        };
        CAPTURE(transposed);
        for (int nonzeros : {-1, 1, 3}) {
            const Eigen::VectorXd x_true = random_vector(n, rng, nonzeros);
            const Eigen::VectorXd b = m * x_true;
            Eigen::VectorXd x = b;
            run(x);
            CAPTURE(nonzeros);
            if (strict) CHECK(inf_norm(x - x_true) <= 1e-14 * cond * inf_norm(x_true));
            check_residual(x, b);
        }
        for (int nonzeros : {-1, 2, 0}) {
            const Eigen::VectorXd b =
                nonzeros == 0 ? Eigen::VectorXd::Unit(n, static_cast<int>(rng() % n)) : random_vector(n, rng, nonzeros);
            Eigen::VectorXd x = b;
            run(x);
            CAPTURE(nonzeros);
            check_residual(x, b);
        }
    }
    return strict;
}

/// Threshold pivoting's growth, Wilkinson style: column c < n-1 of the unreversed matrix
/// has d on the diagonal and 1 below it, the last column is all ones (plus a(n-1, n-3) = 1
/// to make the bottom row dearer). Columns reversed, the search meets column 0 first,
/// where d (eligible for a threshold <= d) is the only pivot of Markowitz cost 1, and so on
/// down the chain: the last column grows by (1 + 1/d) per step. cond_1 is only about 400.
Eigen::MatrixXd growth_matrix(int n, double d) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    for (int j = 0; j + 1 < n; ++j) {
        a(j, j) = d;
        a(j + 1, j) = 1.0;
    }
    for (int i = 0; i < n; ++i) a(i, n - 1) = 1.0;
    a(n - 1, n - 3) = 1.0;
    return a.rowwise().reverse();
}

bool full_rank(const Eigen::MatrixXd& a) { return a.fullPivLu().rank() == a.rows(); }

} // namespace

TEST_SUITE("lp.sparse_lu") {

TEST_CASE("random sparse matrices of sizes 1..400: solve and solve_transposed give the known solutions") {
    std::mt19937 rng(2024);
    sparse_lu lu; // one object for every matrix: a factorization must not see the last one's leftovers
    int strict = 0, tested = 0;
    const int sizes[] = {1, 2, 3, 4, 7, 12, 25, 50, 90, 160, 250, 400};
    for (int n : sizes)
        for (int extra : {0, 1, 3, 10}) {
            if (n > 1 && extra > n) continue;
            CAPTURE(n);
            CAPTURE(extra);
            for (int wild = 0; wild < 2; ++wild) {
                const Eigen::MatrixXd a = wild ? wild_sparse_matrix(n, extra, rng) : random_sparse_matrix(n, extra, rng);
                if (!full_rank(a)) continue; // a singular draw says nothing here
                CAPTURE(wild);
                strict += check_solves(lu, a, rng);
                ++tested;
            }
        }
    CHECK(tested >= 70);
    CHECK(strict >= 40);
}

TEST_CASE("a permuted triangular matrix factorizes without fill-in") {
    std::mt19937 rng(7);
    sparse_lu lu;
    int strict = 0;
    for (int n : {1, 5, 40, 200, 400})
        for (int below : {0, 1, 4}) {
            const Eigen::MatrixXd a = permuted_triangular(n, below, rng);
            CAPTURE(n);
            CAPTURE(below);
            strict += check_solves(lu, a, rng);
            // Singletons first find the triangular order: L and U hold A's entries only.
            const sparse as = a.sparseView();
            CHECK(lu.nonzeros() == static_cast<std::size_t>(as.nonZeros()));
        }
    CHECK(strict >= 12);
}

TEST_CASE("a dense row and a dense column: Markowitz pivots keep them last") {
    std::mt19937 rng(99);
    sparse_lu lu;
    for (int n : {3, 20, 150, 400}) {
        // An arrowhead A = [D c; r^T d], permuted at random. Pivoting on D first fills
        // nothing; on the dense row (|r_i| = 1..5 |D_ii|, the larger entry of column i but
        // of Markowitz cost n-1 against D_ii's 1) or column first it fills everything.
        // d exceeds sum |r_i c_i / D_ii|, so the Schur complement stays away from zero.
        Eigen::MatrixXd arrow = Eigen::MatrixXd::Zero(n, n);
        double schur = 1.0;
        for (int i = 0; i + 1 < n; ++i) {
            arrow(i, i) = mixed_value(rng, 1.0, 1e3);
            arrow(n - 1, i) = std::abs(arrow(i, i)) * mixed_value(rng, 1.0, 5.0);
            arrow(i, n - 1) = mixed_value(rng, 1e-3, 1e3);
            schur += std::abs(arrow(n - 1, i) * arrow(i, n - 1) / arrow(i, i));
        }
        arrow(n - 1, n - 1) = 2.0 * schur;
        const std::vector<int> prow = random_permutation(n, rng), pcol = random_permutation(n, rng);
        Eigen::MatrixXd a(n, n);
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) a(prow[i], pcol[j]) = arrow(i, j);
        REQUIRE(full_rank(a));
        CAPTURE(n);
        check_solves(lu, a, rng);
        CHECK(lu.nonzeros() == static_cast<std::size_t>(sparse(a.sparseView()).nonZeros()));
    }
    // Random sparse matrices with one dense row and one dense column added.
    int strict = 0;
    for (int trial = 0; trial < 12; ++trial) {
        const int n = 10 + 30 * trial;
        Eigen::MatrixXd a = random_sparse_matrix(n, 2, rng);
        const int dense_row = static_cast<int>(rng() % n), dense_col = static_cast<int>(rng() % n);
        // The new entries are 0.01..0.3 times their column's largest: mixed magnitudes
        // still, and the matrix mostly well conditioned.
        const double dense_col_max = a.col(dense_col).cwiseAbs().maxCoeff();
        for (int k = 0; k < n; ++k) {
            if (a(dense_row, k) == 0.0) a(dense_row, k) = a.col(k).cwiseAbs().maxCoeff() * mixed_value(rng, 0.01, 0.3);
            if (a(k, dense_col) == 0.0) a(k, dense_col) = dense_col_max * mixed_value(rng, 0.01, 0.3);
        }
        if (!full_rank(a)) continue;
        CAPTURE(n);
        strict += check_solves(lu, a, rng);
    }
    CHECK(strict >= 8);
}

TEST_CASE("structurally singular matrices are refused") {
    std::mt19937 rng(5);
    sparse_lu lu;
    for (int n : {2, 6, 50, 300}) {
        CAPTURE(n);
        Eigen::MatrixXd good;
        do good = random_sparse_matrix(n, 3, rng);
        while (!full_rank(good));
        REQUIRE(lu.factorize(good.sparseView()));
        const int j = static_cast<int>(rng() % n), k = (j + 1 + static_cast<int>(rng() % (n - 1))) % n;
        SUBCASE("an empty column") {
            Eigen::MatrixXd a = good;
            a.col(j).setZero();
            CHECK_FALSE(lu.factorize(a.sparseView()));
            CHECK_FALSE(lu.valid());
        }
        SUBCASE("a zero row") {
            Eigen::MatrixXd a = good;
            a.row(j).setZero();
            CHECK_FALSE(lu.factorize(a.sparseView()));
        }
        SUBCASE("two equal columns") {
            Eigen::MatrixXd a = good;
            a.col(k) = a.col(j);
            CHECK_FALSE(lu.factorize(a.sparseView()));
        }
        SUBCASE("a column that is the sum of two others") {
            if (n >= 3) {
                Eigen::MatrixXd a = good;
                const int l = (k + 1) % n == j ? (k + 2) % n : (k + 1) % n;
                a.col(l) = a.col(j) + a.col(k);
                CHECK_FALSE(lu.factorize(a.sparseView()));
            }
        }
        SUBCASE("entries cancelling to nothing in a denser pattern: a zero row after elimination") {
            Eigen::MatrixXd a = good;
            a.row(k) = 2.0 * a.row(j); // rank n-1
            CHECK_FALSE(lu.factorize(a.sparseView()));
        }
    }
    CHECK_FALSE(lu.factorize(sparse(3, 3))); // all zero
    CHECK(lu.factorize(sparse(0, 0)));        // nothing to factorize
    CHECK(lu.size() == 0);
}

TEST_CASE("a tiny pivot below the absolute tolerance is refused, one above it is accepted") {
    sparse_lu lu;
    auto two_by_two = [](double d) {
        Eigen::MatrixXd a(2, 2);
        a << 1.0, 1.0, 1.0, 1.0 + d; // the second pivot is d whatever the order
        return sparse(a.sparseView());
    };
    CHECK_FALSE(lu.factorize(two_by_two(1e-13)));
    REQUIRE(lu.factorize(two_by_two(1e-6)));
    Eigen::VectorXd x(2);
    x << 2.0, 2.0 + 1e-6; // x_true = (1, 1)
    lu.solve(x);
    CHECK(std::abs(x[0] - 1.0) < 1e-8);
    CHECK(std::abs(x[1] - 1.0) < 1e-8);
    Eigen::MatrixXd tiny = Eigen::MatrixXd::Identity(4, 4);
    tiny(2, 2) = 1e-13;
    CHECK_FALSE(lu.factorize(tiny.sparseView()));
    CHECK_FALSE(lu.factorize(tiny.sparseView(), 0.1, 1e-12));
    CHECK(lu.factorize(tiny.sparseView(), 0.1, 1e-14)); // the tolerance is the caller's
}

TEST_CASE("threshold pivoting: a small entry of least Markowitz cost is not taken as a pivot") {
    // a(0,0) = 1e-9 is the only entry of cost (2-1)(2-1) = 1 (every other costs 3 or more);
    // taking it would give a multiplier of 1e9 and lose a(1,1) in the update, threshold
    // pivoting (|a_ij| >= 0.1 max |a_kj|) takes another and the solves stay accurate.
    Eigen::MatrixXd a(4, 4);
    a << 1.234567e-9, 1.1, 0.0, 0.0,
         0.7, 1.3, 0.9, 1.7,
         0.0, 0.8, 1.9, 0.6,
         0.0, 1.2, 0.3, 1.4;
    sparse_lu lu;
    REQUIRE(lu.factorize(a.sparseView()));
    const Eigen::Vector4d x_true(1.0, -2.0, 3.0, 0.5);
    Eigen::VectorXd x = a * x_true;
    lu.solve(x);
    CHECK(inf_norm(x - x_true) < 1e-13);
    Eigen::VectorXd y = a.transpose() * x_true;
    lu.solve_transposed(y);
    CHECK(inf_norm(y - x_true) < 1e-13);
}

TEST_CASE("the pivot threshold is the caller's: growth under 0.11, none under 0.5") {
    // With threshold 0.1 the chain of pivots d = 0.11 grows the last column by 10 per
    // step and the solve loses everything; 0.5 refuses those pivots (partial pivoting
    // on the ones below them) and the solve is exact to rounding.
    const Eigen::MatrixXd a = growth_matrix(20, 0.11);
    REQUIRE(condition_1(a) < 1e3);
    const Eigen::VectorXd x_true = Eigen::VectorXd::LinSpaced(20, 0.5, 1.5);
    const sparse as = a.sparseView();
    sparse_lu lu;
    REQUIRE(lu.factorize(as, 0.1));
    Eigen::VectorXd x = a * x_true;
    lu.solve(x);
    CHECK(inf_norm(x - x_true) > 1e-3); // what the 0.1 threshold risks, and the residual check of basis_factor catches
    REQUIRE(lu.factorize(as, 0.5));
    x = a * x_true;
    lu.solve(x);
    CHECK(inf_norm(x - x_true) < 1e-14);
    Eigen::VectorXd y = a.transpose() * x_true;
    lu.solve_transposed(y);
    CHECK(inf_norm(y - x_true) < 1e-14);
}

TEST_CASE("basis_factor on sparse_lu: ftran and btran match a dense LU of the updated basis") {
    // Bases with logical-like columns (peeled off as singletons) and a sparse bump,
    // several eta updates, sparse and dense right-hand sides, against Eigen's FullPivLU.
    std::mt19937 rng(31);
    int tested = 0;
    for (int trial = 0; trial < 30; ++trial) {
        const int m = 10 + 13 * trial;
        Eigen::MatrixXd B = Eigen::MatrixXd::Zero(m, m);
        const std::vector<int> row_of = random_permutation(m, rng);
        for (int k = 0; k < m; ++k) {
            if (rng() % 3 == 0) {
                B(row_of[k], k) = rng() % 2 ? 1.0 : -1.0; // a logical
            } else {
                B(row_of[k], k) = mixed_value(rng, 0.5, 20.0);
                const int extra = 1 + static_cast<int>(rng() % 4);
                for (int e = 0; e < extra; ++e) B(rng() % m, k) = mixed_value(rng, 1e-2, 1e2);
            }
        }
        if (!full_rank(B) || condition_1(B) > 1e10) continue;
        ++tested;
        CAPTURE(trial);
        basis_factor f;
        REQUIRE(f.factorize(B.sparseView(), 1e-6));
        Eigen::MatrixXd current = B;
        for (int update = 0; update < 6; ++update) {
            // A sparse entering column replaces the position with the largest |alpha|.
            const Eigen::VectorXd a = random_vector(m, rng, 4) + Eigen::VectorXd::Unit(m, static_cast<int>(rng() % m));
            Eigen::VectorXd alpha = a;
            f.ftran(alpha);
            int r = 0;
            for (int i = 1; i < m; ++i)
                if (std::abs(alpha[i]) > std::abs(alpha[r])) r = i;
            if (std::abs(alpha[r]) < 1e-6) break;
            f.update(r, alpha, 1e-14);
            current.col(r) = a;
            const Eigen::FullPivLU<Eigen::MatrixXd> dense(current);
            REQUIRE(dense.rank() == m);
            for (int nonzeros : {-1, 1, 5}) {
                const Eigen::VectorXd rhs = random_vector(m, rng, nonzeros);
                Eigen::VectorXd x = rhs, y = rhs;
                f.ftran(x);
                f.btran(y);
                const Eigen::VectorXd x_dense = dense.solve(rhs);
                const Eigen::VectorXd y_dense = current.transpose().fullPivLu().solve(rhs);
                CAPTURE(update);
                CAPTURE(nonzeros);
                CHECK(inf_norm(x - x_dense) <= 1e-8 * (1.0 + inf_norm(x_dense)));
                CHECK(inf_norm(y - y_dense) <= 1e-8 * (1.0 + inf_norm(y_dense)));
            }
        }
    }
    CHECK(tested >= 20);
}

TEST_CASE("basis_factor takes the bump again with a stabler threshold when the residual check fails") {
    // The growth matrix as the whole bump (every column has two or more nonzeros), with
    // logicals around it: threshold 0.1 fails the residual check, 0.5 passes.
    const int nb = 20, m = 30;
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(m, m);
    B.topLeftCorner(nb, nb) = growth_matrix(nb, 0.11);
    for (int k = nb; k < m; ++k) B(k, k) = -1.0;
    B(nb + 2, 3) = 0.7; // a B21 entry
    basis_factor f;
    REQUIRE(f.factorize(B.sparseView(), 1e-6));
    CHECK(f.pivot_threshold() == 0.5);
    const Eigen::VectorXd x_true = Eigen::VectorXd::LinSpaced(m, -1.0, 2.0);
    Eigen::VectorXd x = B * x_true, y = B.transpose() * x_true;
    f.ftran(x);
    f.btran(y);
    CHECK(inf_norm(x - x_true) < 1e-12);
    CHECK(inf_norm(y - x_true) < 1e-12);
    // A well-behaved basis gets the first threshold again.
    REQUIRE(f.factorize(Eigen::MatrixXd::Identity(m, m).sparseView(), 1e-6));
    CHECK(f.pivot_threshold() == basis_factor::pivot_thresholds[0]);
}

TEST_CASE("basis_factor refuses a basis whose bump is singular") {
    // Two equal structural columns (each with two nonzeros, so both stay in the bump).
    Eigen::MatrixXd B = Eigen::MatrixXd::Identity(5, 5);
    B.col(1) << 0.0, 2.0, 1.0, 0.0, 0.0;
    B.col(2) << 0.0, 2.0, 1.0, 0.0, 0.0;
    basis_factor f;
    CHECK_FALSE(f.factorize(B.sparseView(), 1e-6));
    CHECK_FALSE(f.valid());
    B(2, 2) = 3.0; // now nonsingular
    CHECK(f.factorize(B.sparseView(), 1e-6));
}

} // TEST_SUITE
