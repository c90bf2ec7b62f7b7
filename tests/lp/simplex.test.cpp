// Tests of lp/simplex.hpp: Netlib optima from the published table, KKT
// conditions checked independently, statuses, warm starts and basis restores.
#include <doctest/doctest.h>

#include <scanplan/io/mps.hpp>
#include <scanplan/lp/simplex.hpp>

#include "../support/kkt.hpp"
#include "../support/known_answers.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

using namespace scanplan;
using lp::inf;
using test::check_kkt;

namespace {

double rel_error(double got, double want) { return std::abs(got - want) / std::max(1.0, std::abs(want)); }

lp::lp_problem two_var(double rhs_lo) {
    // min x + y  s.t.  x + y >= rhs_lo,  x + y <= 1,  x, y >= 0
    lp::lp_problem p;
    p.row_lower = {rhs_lo};
    p.row_upper = {1.0};
    p.row_names = {"r"};
    const int r0[] = {0};
    const double one[] = {1.0};
    p.add_column(1.0, 0.0, inf, r0, one, "x");
    p.add_column(1.0, 0.0, inf, r0, one, "y");
    return p;
}

} // namespace

TEST_CASE("every Netlib LP solves to its published optimum, with a KKT certificate") {
    const auto optima = test::known_optima("netlib/");
    REQUIRE(optima.size() >= 11);
    for (const auto& [file, optimum] : optima) {
        CAPTURE(file);
        const lp::lp_problem p = io::read_mps(test::data_path(file));
        for (auto alg : {lp::simplex_algorithm::automatic, lp::simplex_algorithm::primal}) {
            lp::simplex_options opt;
            opt.algorithm = alg;
            lp::simplex_solver s(p, opt);
            REQUIRE(s.solve() == termination::optimal);
            CHECK(rel_error(s.objective(), optimum) <= 1e-6);
            check_kkt(p, s, 1e-6);
        }
    }
}

TEST_CASE("infeasible and unbounded LPs are statuses, not errors") {
    {
        lp::simplex_solver s(two_var(2.0));
        CHECK(s.solve() == termination::infeasible);
    }
    {
        lp::simplex_options opt;
        opt.algorithm = lp::simplex_algorithm::primal;
        lp::simplex_solver s(two_var(2.0), opt);
        CHECK(s.solve() == termination::infeasible);
    }
    {
        // min -x  s.t.  x - y >= 1, x, y >= 0: unbounded along x = y + t.
        lp::lp_problem p;
        p.row_lower = {1.0};
        p.row_upper = {inf};
        const int r0[] = {0};
        const double one[] = {1.0}, minus[] = {-1.0};
        p.add_column(-1.0, 0.0, inf, r0, one);
        p.add_column(0.0, 0.0, inf, r0, minus);
        lp::simplex_solver s(p);
        CHECK(s.solve() == termination::unbounded);
    }
    {
        // A free variable with a cost and no rows.
        lp::lp_problem p;
        p.add_column(1.0, -inf, inf);
        lp::simplex_solver s(p);
        CHECK(s.solve() == termination::unbounded);
    }
    {
        // Infeasible bounds through an equality: x + y = 3 with x, y in [0, 1].
        lp::lp_problem p;
        p.row_lower = {3.0};
        p.row_upper = {3.0};
        const int r0[] = {0};
        const double one[] = {1.0};
        p.add_column(0.0, 0.0, 1.0, r0, one);
        p.add_column(0.0, 0.0, 1.0, r0, one);
        lp::simplex_solver s(p);
        CHECK(s.solve() == termination::infeasible);
    }
}

TEST_CASE("Beale's cycling example reaches the optimum -5/4") {
    // min -3/4 x4 + 20 x5 - 1/2 x6 + 6 x7
    //  1/4 x4 - 8 x5 - x6 + 9 x7 <= 0;  1/2 x4 - 12 x5 - 1/2 x6 + 3 x7 <= 0;  x6 <= 1
    lp::lp_problem p;
    p.row_lower = {-inf, -inf, -inf};
    p.row_upper = {0.0, 0.0, 1.0};
    const int rows01[] = {0, 1}, rows012[] = {0, 1, 2};
    const double c4[] = {0.25, 0.5}, c5[] = {-8, -12}, c6[] = {-1, -0.5, 1}, c7[] = {9, 3};
    p.add_column(-0.75, 0, inf, rows01, c4);
    p.add_column(20, 0, inf, rows01, c5);
    p.add_column(-0.5, 0, inf, rows012, c6);
    p.add_column(6, 0, inf, rows01, c7);
    for (bool scale : {false, true}) {
        lp::simplex_options opt;
        opt.scale = scale;
        opt.algorithm = lp::simplex_algorithm::primal;
        lp::simplex_solver s(p, opt);
        REQUIRE(s.solve() == termination::optimal);
        CHECK(s.objective() == doctest::Approx(-1.25).epsilon(1e-9));
    }
}

TEST_CASE("a maximization reports duals in its own sense") {
    // max 3x + 2y  s.t.  x + y <= 4,  x + 3y <= 6,  0 <= x <= 3: optimum 11 at (3, 1).
    lp::lp_problem p;
    p.sense = lp::objective_sense::maximize;
    p.row_lower = {-inf, -inf};
    p.row_upper = {4, 6};
    const int r01[] = {0, 1};
    const double a[] = {1, 1}, b[] = {1, 3};
    p.add_column(3, 0, 3, r01, a);
    p.add_column(2, 0, inf, r01, b);
    lp::simplex_solver s(p);
    REQUIRE(s.solve() == termination::optimal);
    CHECK(s.objective() == doctest::Approx(11));
    CHECK(s.primal(0) == doctest::Approx(3));
    CHECK(s.primal(1) == doctest::Approx(1));
    check_kkt(p, s, 1e-9);
}

TEST_CASE("warm start: a violated row or a tightened bound resolves in far fewer iterations") {
    std::int64_t cold_total = 0, warm_row_total = 0, warm_bound_total = 0;
    for (const auto& [file, optimum] : test::known_optima("netlib/")) {
        CAPTURE(file);
        const lp::lp_problem p = io::read_mps(test::data_path(file));
        lp::simplex_solver s(p);
        REQUIRE(s.solve() == termination::optimal);
        const auto x = s.primal();
        // A row cutting off the optimum: sum of the nonzero columns <= 0.9 * their sum.
        std::vector<int> cols;
        std::vector<double> vals;
        double total = 0;
        for (int j = 0; j < p.num_cols(); ++j)
            if (std::abs(x[j]) > 1e-6) {
                cols.push_back(j);
                vals.push_back(x[j] > 0 ? 1.0 : -1.0);
                total += std::abs(x[j]);
            }
        REQUIRE(!cols.empty());
        lp::lp_problem cut = p;
        cut.add_row(-inf, 0.9 * total, cols, vals);
        lp::simplex_solver cold(cut);
        const termination tc = cold.solve();
        s.add_row(-inf, 0.9 * total, cols, vals);
        const termination tw = s.solve();
        CHECK(tw == tc);
        if (tc == termination::optimal) {
            CHECK(rel_error(s.objective(), cold.objective()) <= 1e-6);
            check_kkt(cut, s, 1e-6);
        }
        cold_total += cold.iterations();
        warm_row_total += s.iterations();

        // Tighten the upper bound of the largest column to half its value.
        lp::simplex_solver b(p);
        REQUIRE(b.solve() == termination::optimal);
        const int j = static_cast<int>(std::max_element(x.begin(), x.end()) - x.begin());
        if (x[j] <= 0) continue;
        const double new_upper = p.col_lower[j] + 0.5 * (x[j] - p.col_lower[j]);
        b.set_col_bounds(j, p.col_lower[j], new_upper);
        lp::lp_problem tight = p;
        tight.col_upper[j] = new_upper;
        lp::simplex_solver cold_b(tight);
        const termination tb = cold_b.solve();
        CHECK(b.solve() == tb);
        if (tb == termination::optimal) CHECK(rel_error(b.objective(), cold_b.objective()) <= 1e-6);
        warm_bound_total += b.iterations();
    }
    MESSAGE("cold ", cold_total, " vs warm after a row ", warm_row_total, ", after a bound ", warm_bound_total);
    CHECK(warm_row_total * 4 < cold_total);
    CHECK(warm_bound_total * 4 < cold_total);
}

TEST_CASE("a basis snapshot restores the optimum without iterations") {
    const lp::lp_problem p = io::read_mps(test::data_path("netlib/adlittle.mps.gz"));
    lp::simplex_solver s(p);
    REQUIRE(s.solve() == termination::optimal);
    const lp::basis snap = s.get_basis();
    CHECK(snap.basic_count() == p.num_rows());
    lp::simplex_solver fresh(p);
    fresh.set_basis(snap);
    REQUIRE(fresh.solve() == termination::optimal);
    CHECK(fresh.iterations() == 0);
    CHECK(rel_error(fresh.objective(), s.objective()) <= 1e-9);
    // A basis of the wrong shape is misuse.
    lp::basis bad = snap;
    bad.row_status.pop_back();
    CHECK_THROWS_AS(fresh.set_basis(bad), scanplan::invalid_argument);
}

TEST_CASE("columns added after a solve are priced in") {
    // min x + y s.t. x + y >= 1 (optimum 1); add z with cost 0.5 in the row: optimum 0.5.
    lp::lp_problem p = two_var(1.0);
    p.row_upper = {inf};
    lp::simplex_solver s(p);
    REQUIRE(s.solve() == termination::optimal);
    CHECK(s.objective() == doctest::Approx(1.0));
    const int r0[] = {0};
    const double one[] = {1.0};
    const int z = s.add_column(0.5, 0.0, inf, r0, one);
    REQUIRE(s.solve() == termination::optimal);
    CHECK(s.objective() == doctest::Approx(0.5));
    CHECK(s.primal(z) == doctest::Approx(1.0));
    s.set_cost(z, 2.0);
    REQUIRE(s.solve() == termination::optimal);
    CHECK(s.objective() == doctest::Approx(1.0));
}

TEST_CASE("iteration and stop limits end a solve with a limit status") {
    const lp::lp_problem p = io::read_mps(test::data_path("netlib/israel.mps.gz"));
    lp::simplex_options opt;
    opt.lim.iteration_limit = 5;
    lp::simplex_solver s(p, opt);
    CHECK(s.solve() == termination::iteration_limit);
    std::atomic<bool> stop{true};
    lp::simplex_options opt2;
    opt2.lim.time = budget::until_stopped(&stop);
    lp::simplex_solver s2(p, opt2);
    CHECK(s2.solve() == termination::interrupted);
}

TEST_CASE("basis factor: singleton columns peeled off, solves checked against a dense LU") {
    // Bases mixing logical-like columns (one nonzero, some in a shared row, so that
    // only one of them can leave the bump) with denser ones; ftran and btran after
    // a few eta updates must match Eigen's dense solves of the updated matrix.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> val(-2.0, 2.0);
    int tested = 0;
    for (int trial = 0; trial < 40; ++trial) {
        const int m = 5 + trial % 30;
        Eigen::MatrixXd B = Eigen::MatrixXd::Zero(m, m);
        for (int k = 0; k < m; ++k) {
            if (rng() % 2) {
                const int row = rng() % 6 == 0 ? static_cast<int>(rng() % m) : k; // mostly a logical's own row
                B(row, k) = (rng() % 2 ? -1.0 : 1.0) * (0.5 + std::abs(val(rng)));
            } else {
                for (int i = 0; i < m; ++i)
                    if (rng() % 3 == 0) B(i, k) = val(rng);
                B(k, k) += 3.0;
            }
        }
        if (std::abs(B.determinant()) < 1e-6) continue; // singular draws say nothing here
        ++tested;
        scanplan::lp::detail::basis_factor f;
        const Eigen::SparseMatrix<double> sb = B.sparseView();
        REQUIRE(f.factorize(sb, 1e-6));
        Eigen::MatrixXd current = B;
        for (int update = 0; update < 3; ++update) {
            Eigen::VectorXd a(m);
            for (int i = 0; i < m; ++i) a[i] = val(rng);
            Eigen::VectorXd alpha = a;
            f.ftran(alpha);
            CHECK((current * alpha - a).lpNorm<Eigen::Infinity>() < 1e-8);
            int r = 0;
            for (int i = 1; i < m; ++i)
                if (std::abs(alpha[i]) > std::abs(alpha[r])) r = i;
            f.update(r, alpha, 1e-14);
            current.col(r) = a;
            Eigen::VectorXd rhs(m);
            for (int i = 0; i < m; ++i) rhs[i] = val(rng);
            Eigen::VectorXd x = rhs, y = rhs;
            f.ftran(x);
            f.btran(y);
            CAPTURE(trial);
            CHECK((current * x - rhs).lpNorm<Eigen::Infinity>() < 1e-7);
            CHECK((current.transpose() * y - rhs).lpNorm<Eigen::Infinity>() < 1e-7);
        }
    }
    CHECK(tested >= 15);
}

namespace {

/// A random LP whose slack basis is dual feasible and primal infeasible (costs >= 0, columns
/// at 0, rows >= a positive right-hand side), with a few long columns, so that the dual
/// simplex starts at once and long structural columns enter and leave the basis.
lp::lp_problem dual_start_lp(std::mt19937& rng, int m, int n) {
    std::uniform_real_distribution<double> u(0.1, 3.0);
    std::uniform_int_distribution<int> pct(0, 99);
    lp::lp_problem p;
    for (int j = 0; j < n; ++j) p.add_column(u(rng), 0.0, pct(rng) < 30 ? u(rng) : inf);
    std::vector<lp::triplet> t;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < n; ++j) {
            const int density = j % 4 == 0 ? 80 : 25;
            if (pct(rng) < density) t.push_back({i, j, pct(rng) < 20 ? -u(rng) : u(rng)});
        }
    p.row_lower.assign(m, 0.0);
    p.row_upper.assign(m, inf);
    p.row_names.assign(m, "");
    for (int i = 0; i < m; ++i) p.row_lower[i] = u(rng);
    p.matrix = lp::csc_matrix::from_triplets(m, n, std::move(t));
    return p;
}

} // namespace

TEST_CASE("dual steepest-edge weights equal the squared norms of the rows of the basis inverse") {
    // Forrest and Goldfarb's update is exact; its floor must never lift a weight above the
    // true ||e_i^T B^{-1}||^2 (a floor without the leaving column's norm did, for long columns).
    std::mt19937 rng(7);
    int checked = 0, structural_left = 0;
    for (int trial = 0; trial < 30; ++trial) {
        const lp::lp_problem p = dual_start_lp(rng, 12, 24);
        std::vector<int> previous_head; // the basis after k - 1 pivots
        for (int k = 1; k <= 30; ++k) {
            lp::simplex_options opt;
            opt.lim.iteration_limit = k;
            opt.dual_phase1 = false;
            opt.perturb_dual = false;
            lp::simplex_solver s(p, opt);
            const termination t = s.solve();
            const auto& st = s.internal_state();
            if (st.stats.dual_iterations != k || t != termination::iteration_limit) break;
            for (int i = 0; i < st.m; ++i) {
                const double truth = lp::detail::btran_unit(st, i).squaredNorm();
                CAPTURE(trial);
                CAPTURE(k);
                CAPTURE(i);
                CHECK(std::abs(st.dse[i] - truth) <= 1e-7 * (1.0 + truth));
                ++checked;
            }
            for (int j : previous_head) // a structural basic after k - 1 pivots is not after k: it left
                if (j < st.n && std::find(st.head.begin(), st.head.end(), j) == st.head.end()) ++structural_left;
            previous_head = st.head;
        }
    }
    CHECK(checked > 1000);
    CHECK(structural_left > 0); // the case the floor got wrong was exercised
}

TEST_CASE("the dual phase 1 (auxiliary problem) gives the primal simplex's optimum on dual infeasible starts") {
    // Negative costs on columns without an upper bound make the slack basis dual infeasible
    // (bound flips cannot repair it); the automatic solve then runs the dual phase 1.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-2.0, 3.0);
    int phase1_runs = 0, optimal = 0;
    for (int trial = 0; trial < 300; ++trial) {
        lp::lp_problem p = dual_start_lp(rng, 3 + trial % 8, 4 + trial % 11);
        for (int j = 0; j < p.num_cols(); ++j) {
            p.cost[j] = u(rng);
            if (trial % 3 == 0 && j % 5 == 1) p.col_lower[j] = -inf; // free and upper-only columns too
            if (trial % 3 == 1 && j % 5 == 2) p.col_lower[j] = -inf, p.col_upper[j] = 2.0;
        }
        for (int i = 0; i < p.num_rows(); ++i)
            if (trial % 4 == 0 && i % 3 == 0) p.row_upper[i] = p.row_lower[i] + 5.0; // ranged rows
        // Rows keep most of these bounded: a budget row over every column, and a ranged
        // singleton row on each column without a lower bound (a row, so the column stays free).
        std::vector<int> all(static_cast<std::size_t>(p.num_cols()));
        std::iota(all.begin(), all.end(), 0);
        p.add_row(-inf, 40.0, all, std::vector<double>(all.size(), 1.0));
        for (int j = 0; j < p.num_cols(); ++j)
            if (!std::isfinite(p.col_lower[j])) {
                const int col[] = {j};
                const double one[] = {1.0};
                p.add_row(-10.0, 10.0, col, one);
            }
        lp::simplex_options primal_only;
        primal_only.algorithm = lp::simplex_algorithm::primal;
        lp::simplex_options with_phase1;
        with_phase1.dual_phase1 = true;
        with_phase1.perturb_dual = trial % 2 == 0;
        lp::simplex_solver ref(p, primal_only), s(p, with_phase1);
        const termination want = ref.solve(), got = s.solve();
        CAPTURE(trial);
        REQUIRE(got == want);
        phase1_runs += s.statistics().dual_phase1_runs > 0;
        if (got != termination::optimal) continue;
        ++optimal;
        CHECK(rel_error(s.objective(), ref.objective()) <= 1e-7);
        check_kkt(p, s, 1e-6);
    }
    CHECK(phase1_runs > 100);
    CHECK(optimal > 100);
}
