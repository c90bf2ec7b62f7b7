// Tests of the singular-basis repair: sparse_lu's rank-revealing mode and basis_factor::
// singular_repair against dense FullPivLU ranks of matrices of known rank, and the simplex on it.
#include <doctest/doctest.h>

#include <scanplan/io/mps.hpp>
#include <scanplan/lp/detail/basis_factor.hpp>
#include <scanplan/lp/detail/sparse_lu.hpp>
#include <scanplan/lp/simplex.hpp>

#include "../support/known_answers.hpp"

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <random>
#include <set>
#include <utility>
#include <vector>

using scanplan::budget;
using scanplan::lp::detail::basis_factor;
using scanplan::lp::detail::sparse_lu;
using sparse = Eigen::SparseMatrix<double>;

namespace {

/// A value of random sign and a magnitude uniform in [lo, hi].
double value(std::mt19937& rng, double lo = 0.5, double hi = 2.0) {
    std::uniform_real_distribution<double> u(lo, hi);
    return (rng() % 2 ? 1.0 : -1.0) * u(rng);
}

std::vector<int> permutation(int n, std::mt19937& rng) {
    std::vector<int> p(n);
    std::iota(p.begin(), p.end(), 0);
    std::shuffle(p.begin(), p.end(), rng);
    return p;
}

/// The oracle: the numerical rank by a dense full-pivoting LU (Eigen's default threshold).
int dense_rank(const Eigen::MatrixXd& a) { return static_cast<int>(a.fullPivLu().rank()); }

/// rows x cols, `extra` random entries per column, plus a(p[k], q[k]) for k < min(rows, cols)
/// with p, q random: a permuted diagonal, so full rank min(rows, cols) (generically).
Eigen::MatrixXd random_full_rank(int rows, int cols, int extra, std::mt19937& rng) {
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(rows, cols);
    const std::vector<int> p = permutation(rows, rng), q = permutation(cols, rng);
    for (int j = 0; j < cols; ++j)
        for (int k = 0; k < extra; ++k) a(rng() % rows, j) = value(rng, 0.1, 1.0);
    for (int k = 0; k < std::min(rows, cols); ++k) a(p[k], q[k]) = value(rng, 2.0, 5.0);
    return a;
}

/// An n x n matrix of rank n - d: a random nonsingular one with d columns (picked at random)
/// replaced by a zero column, a multiple of another kept column or a sum of two kept columns.
Eigen::MatrixXd with_dependent_columns(int n, int d, int extra, std::mt19937& rng) {
    Eigen::MatrixXd a;
    do a = random_full_rank(n, n, extra, rng);
    while (dense_rank(a) != n);
    const std::vector<int> p = permutation(n, rng);
    const std::vector<int> replaced(p.begin(), p.begin() + d), kept(p.begin() + d, p.end());
    for (int j : replaced) {
        const int u = kept[rng() % kept.size()], v = kept[rng() % kept.size()];
        switch (rng() % 3) {
        case 0: a.col(j).setZero(); break;
        case 1: a.col(j) = value(rng) * a.col(u); break;
        default: a.col(j) = a.col(u) + value(rng) * a.col(v); break;
        }
    }
    return a;
}

/// An n x n product U V of rank r (U n x r, V r x n, both of full rank r).
Eigen::MatrixXd product_of_rank(int n, int r, std::mt19937& rng) {
    return random_full_rank(n, r, 1, rng) * random_full_rank(r, n, 1, rng);
}

/// The checks of one repair of a (true rank `rank`): sizes and distinct indices; the kept
/// columns independent; kept columns plus unit columns of the chosen rows nonsingular.
void check_repair(const Eigen::MatrixXd& a, int rank, const basis_factor::repair_result& r) {
    const int n = static_cast<int>(a.rows());
    CHECK_FALSE(r.interrupted);
    REQUIRE(r.drop.size() == r.rows.size());
    CHECK(n - static_cast<int>(r.drop.size()) == rank); // kept = the true rank
    CHECK(std::set<int>(r.drop.begin(), r.drop.end()).size() == r.drop.size());
    CHECK(std::set<int>(r.rows.begin(), r.rows.end()).size() == r.rows.size());
    for (int k : r.drop) REQUIRE((k >= 0 && k < n));
    for (int i : r.rows) REQUIRE((i >= 0 && i < n));
    std::vector<char> dropped(n, 0);
    for (int k : r.drop) dropped[k] = 1;
    Eigen::MatrixXd kept(n, n - static_cast<int>(r.drop.size()));
    for (int j = 0, c = 0; j < n; ++j)
        if (!dropped[j]) kept.col(c++) = a.col(j);
    CHECK(dense_rank(kept) == kept.cols());
    Eigen::MatrixXd repaired = a;
    for (std::size_t k = 0; k < r.drop.size(); ++k) {
        repaired.col(r.drop[k]).setZero();
        repaired(r.rows[k], r.drop[k]) = -1.0; // a logical, as the simplex's basis has it
    }
    CHECK(dense_rank(repaired) == n);
    basis_factor f;
    CHECK(f.factorize(repaired.sparseView(), 1e-6));
}

/// Rank-revealing LU checks: the pivots found are the rank, the unpivoted lines the rest,
/// the pivoted submatrix nonsingular; full rank also leaves valid factors.
void check_rank_revealing(const Eigen::MatrixXd& a, int rank) {
    const int n = static_cast<int>(a.rows());
    sparse_lu lu;
    const int r = lu.factorize_rank_revealing(a.sparseView(), 0.5);
    CHECK(r == rank);
    REQUIRE(lu.pivot_rows().size() == static_cast<std::size_t>(r));
    REQUIRE(lu.pivot_columns().size() == static_cast<std::size_t>(r));
    CHECK(lu.unpivoted_rows().size() == static_cast<std::size_t>(n - r));
    CHECK(lu.unpivoted_columns().size() == static_cast<std::size_t>(n - r));
    Eigen::MatrixXd sub(r, r);
    for (int i = 0; i < r; ++i)
        for (int j = 0; j < r; ++j) sub(i, j) = a(lu.pivot_rows()[i], lu.pivot_columns()[j]);
    CHECK(dense_rank(sub) == r);
    CHECK(lu.valid() == (r == n));
}

/// The whole repair (basis_factor::repair after a failed factorize): b ends nonsingular and
/// factorized, equal to a with the swapped positions replaced by logicals; returns the swaps.
std::vector<std::pair<int, int>> check_full_repair(const Eigen::MatrixXd& a) {
    const int n = static_cast<int>(a.rows());
    basis_factor f;
    sparse b = a.sparseView();
    REQUIRE_FALSE(f.factorize(b, 1e-6));
    std::vector<std::pair<int, int>> swaps;
    CHECK(f.repair(b, 1e-6, swaps));
    CHECK(f.valid());
    Eigen::MatrixXd expect = a;
    for (auto [k, i] : swaps) {
        REQUIRE((k >= 0 && k < n && i >= 0 && i < n));
        expect.col(k).setZero();
        expect(i, k) = -1.0;
    }
    CHECK((Eigen::MatrixXd(b) - expect).cwiseAbs().maxCoeff() == 0.0);
    CHECK(dense_rank(expect) == n);
    return swaps;
}

/// [L1 0 0; X S 0; Y Z L2] with rows and columns permuted: L1, L2 lower triangular and
/// nonsingular (some of their columns logicals -e_i), S an s x s block of rank s - d,
/// X, Y, Z sparse random. Its rank is n1 + (s - d) + n2.
Eigen::MatrixXd triangular_with_singular_bump(int n1, int s, int d, int n2, std::mt19937& rng) {
    const int n = n1 + s + n2;
    Eigen::MatrixXd t = Eigen::MatrixXd::Zero(n, n);
    auto lower = [&](int from, int size) {
        for (int j = from; j < from + size; ++j) {
            if (rng() % 3 == 0) {
                t(j, j) = -1.0; // a logical: a column singleton
                continue;
            }
            t(j, j) = value(rng, 1.0, 4.0);
            for (int k = 0; k < 2 && j + 1 < from + size; ++k)
                t(j + 1 + static_cast<int>(rng() % (from + size - j - 1)), j) = value(rng, 0.1, 1.0);
        }
    };
    lower(0, n1);
    lower(n1 + s, n2);
    t.block(n1, n1, s, s) = with_dependent_columns(s, d, 2, rng);
    for (int j = 0; j < n1 + s; ++j) // X, Y, Z
        for (int k = 0; k < 2 && std::max(j, n1) + 1 < n; ++k) {
            const int i = std::max(j, n1) + 1 + static_cast<int>(rng() % (n - std::max(j, n1) - 1));
            if (i >= n1 + s || j < n1) t(i, j) = value(rng, 0.1, 1.0);
        }
    const std::vector<int> p = permutation(n, rng), q = permutation(n, rng);
    Eigen::MatrixXd a(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) a(p[i], q[j]) = t(i, j);
    return a;
}

} // namespace

TEST_SUITE("lp.basis_repair") {

TEST_CASE("rank-revealing LU and repair: dependent, duplicated and zero columns of known rank") {
    std::mt19937 rng(11);
    for (int n : {2, 5, 20, 80, 250}) {
        for (int d : {1, 2, n / 3, n - 1}) {
            if (d < 1 || d >= n) continue;
            for (int trial = 0; trial < 3; ++trial) {
                const Eigen::MatrixXd a = with_dependent_columns(n, d, 2, rng);
                CAPTURE(n);
                CAPTURE(d);
                CAPTURE(trial);
                REQUIRE(dense_rank(a) == n - d); // the construction's rank
                check_rank_revealing(a, n - d);
                check_repair(a, n - d, basis_factor::singular_repair(a.sparseView(), 1e-11));
                CHECK(check_full_repair(a).size() == static_cast<std::size_t>(d)); // no extra swaps
            }
        }
    }
}

TEST_CASE("rank-revealing LU and repair: products U V of known rank") {
    std::mt19937 rng(12);
    for (int n : {3, 10, 40, 150}) {
        for (int r : {1, n / 2, n - 1}) {
            if (r < 1) continue;
            const Eigen::MatrixXd a = product_of_rank(n, r, rng);
            CAPTURE(n);
            CAPTURE(r);
            REQUIRE(dense_rank(a) == r);
            check_rank_revealing(a, r);
            check_repair(a, r, basis_factor::singular_repair(a.sparseView(), 1e-11));
            CHECK(check_full_repair(a).size() == static_cast<std::size_t>(n - r));
        }
    }
}

TEST_CASE("repair: a rank-deficient bump inside a triangular part with logicals") {
    std::mt19937 rng(13);
    for (auto [n1, s, d, n2] : {std::array{3, 4, 1, 3}, std::array{20, 10, 3, 30}, std::array{100, 40, 7, 60},
                                std::array{0, 12, 5, 12}, std::array{15, 6, 6 - 1, 0}}) {
        for (int trial = 0; trial < 3; ++trial) {
            const Eigen::MatrixXd a = triangular_with_singular_bump(n1, s, d, n2, rng);
            const int rank = n1 + s - d + n2;
            CAPTURE(n1);
            CAPTURE(s);
            CAPTURE(d);
            CAPTURE(n2);
            REQUIRE(dense_rank(a) == rank);
            basis_factor f;
            CHECK_FALSE(f.factorize(a.sparseView(), 1e-6));
            check_rank_revealing(a, rank);
            check_repair(a, rank, basis_factor::singular_repair(a.sparseView(), 1e-11));
            CHECK(check_full_repair(a).size() == static_cast<std::size_t>(n1 + s + n2 - rank));
        }
    }
}

TEST_CASE("rank-revealing LU: full rank factorizes and solves, the zero matrix has rank 0") {
    std::mt19937 rng(14);
    const Eigen::MatrixXd a = random_full_rank(60, 60, 3, rng);
    REQUIRE(dense_rank(a) == 60);
    sparse_lu lu;
    REQUIRE(lu.factorize_rank_revealing(a.sparseView(), 0.1) == 60);
    REQUIRE(lu.valid());
    Eigen::VectorXd x_true = Eigen::VectorXd::LinSpaced(60, -1.0, 2.0), x = a * x_true;
    lu.solve(x);
    CHECK((x - x_true).lpNorm<Eigen::Infinity>() <= 1e-9);
    CHECK(basis_factor::singular_repair(a.sparseView(), 1e-11).drop.empty());

    CHECK(lu.factorize_rank_revealing(sparse(4, 4)) == 0);
    CHECK(lu.unpivoted_rows() == std::vector<int>{0, 1, 2, 3});
    CHECK(lu.unpivoted_columns() == std::vector<int>{0, 1, 2, 3});
    CHECK(lu.factorize_rank_revealing(sparse(3, 4)) == -1); // not square
}

TEST_CASE("repair tolerance: a near-dependent column is kept at 1e-11, dropped at 1e-5") {
    // Columns 1 and 2 differ by 1e-8 in row 2: after the pivot on column 1, column 2's last
    // active entry is 1e-8.
    Eigen::MatrixXd a = Eigen::MatrixXd::Identity(6, 6);
    a.col(1) << 0.0, 2.0, 1.0, 0.0, 0.5, 0.0;
    a.col(2) << 0.0, 2.0, 1.0 + 1e-8, 0.0, 0.5, 0.0;
    CHECK(basis_factor::singular_repair(a.sparseView(), 1e-11).drop.empty());
    const basis_factor::repair_result r = basis_factor::singular_repair(a.sparseView(), 1e-5);
    REQUIRE(r.drop.size() == 1);
    CHECK((r.drop[0] == 1 || r.drop[0] == 2));
    check_repair(a, 5, r);
}

TEST_CASE("repair: a full-rank but ill-conditioned basis gets one inverse-iteration swap") {
    // Upper bidiagonal, about 1 on the diagonal and -2.5 above it (not exact binary values,
    // so that the solves round): every LU pivot is about 1 (nothing for a rank-revealing LU
    // to find) but |B^-1|_0j grows like 2.5^j, cond about 2.5^n, so the residual check fails.
    // Its one tiny singular value goes with the first position and the last row.
    for (int n : {40, 60, 80}) {
        CAPTURE(n);
        Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
        for (int j = 0; j < n; ++j) a(j, j) = 1.0 + 0.01 * std::cos(j);
        for (int j = 1; j < n; ++j) a(j - 1, j) = -2.5 + 0.1 * std::sin(j);
        CHECK(basis_factor::singular_repair(a.sparseView(), 1e-11).drop.empty());
        const std::vector<std::pair<int, int>> swaps = check_full_repair(a);
        REQUIRE(swaps.size() == 1);
        CHECK(swaps[0] == std::pair<int, int>{0, n - 1});
    }
}

TEST_CASE("an expired budget interrupts a factorization, none lets it finish") {
    std::mt19937 rng(15);
    const Eigen::MatrixXd a = random_full_rank(100, 100, 3, rng);
    const sparse as = a.sparseView();
    const budget expired = budget::after_seconds(0.0), open;
    sparse_lu lu;
    CHECK_FALSE(lu.factorize(as, 0.1, 1e-11, &expired));
    CHECK(lu.interrupted());
    CHECK_FALSE(lu.valid());
    CHECK(lu.factorize_rank_revealing(as, 0.1, 1e-11, &expired) == -1);
    CHECK(lu.factorize(as, 0.1, 1e-11, &open));
    CHECK_FALSE(lu.interrupted());
    basis_factor f;
    CHECK_FALSE(f.factorize(as, 1e-6, &expired));
    CHECK(f.interrupted());
    CHECK(basis_factor::singular_repair(as, 1e-11, 0.5, &expired).interrupted);
    CHECK(f.factorize(as, 1e-6, &open));
    CHECK_FALSE(f.interrupted());
}

TEST_CASE("the simplex repairs a singular starting basis and reaches the optimum") {
    using namespace scanplan;
    const lp::lp_problem p = io::read_mps(test::data_path("netlib/adlittle.mps.gz"));
    lp::simplex_solver s(p);
    REQUIRE(s.solve() == termination::optimal);
    const lp::basis snap = s.get_basis();
    // Duplicates of k basic structural columns, basic in place of k other basic variables:
    // B has k pairs of equal columns, rank m - k.
    std::vector<int> basic_cols, basic_other;
    for (int j = 0; j < p.num_cols(); ++j)
        if (snap.col_status[j] == lp::basis_status::basic) basic_cols.push_back(j);
    for (int trial_k : {1, 3, 6}) {
        CAPTURE(trial_k);
        REQUIRE(static_cast<int>(basic_cols.size()) >= 2 * trial_k);
        lp::lp_problem q = p;
        lp::basis b = snap;
        for (int k = 0; k < trial_k; ++k) {
            const int j = basic_cols[2 * k];
            std::vector<int> rows(p.matrix.index.begin() + p.matrix.start[j], p.matrix.index.begin() + p.matrix.start[j + 1]);
            std::vector<double> vals(p.matrix.value.begin() + p.matrix.start[j], p.matrix.value.begin() + p.matrix.start[j + 1]);
            q.add_column(p.cost[j], p.col_lower[j], p.col_upper[j], rows, vals);
            b.col_status.push_back(lp::basis_status::basic);
            b.col_status[basic_cols[2 * k + 1]] = lp::basis_status::at_lower; // leaves: m basics again
        }
        lp::simplex_solver t(q);
        t.set_basis(b);
        REQUIRE(t.solve() == termination::optimal);
        CHECK(t.statistics().basis_repairs >= 1);
        CHECK(std::abs(t.objective() - s.objective()) <= 1e-7 * std::max(1.0, std::abs(s.objective())));
    }
}

} // TEST_SUITE
