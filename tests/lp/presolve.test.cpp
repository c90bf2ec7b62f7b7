// LP presolve (lp/presolve.hpp): thousands of random small LPs built so that every
// reduction fires, solved with and without presolve, and the Netlib LPs to their optima.
#include <doctest/doctest.h>

#include <scanplan/io/mps.hpp>
#include <scanplan/lp/presolve.hpp>
#include <scanplan/lp/simplex.hpp>

#include "../support/kkt.hpp"
#include "../support/known_answers.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace scanplan;
using lp::inf;

namespace {

/// A random LP with 2-6 rows and columns; `feature` adds structure for one rule.
lp::lp_problem random_lp(std::mt19937& rng, int feature) {
    auto pick = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
    const int m = pick(2, 6), n = pick(2, 6);
    lp::lp_problem p;
    p.sense = pick(0, 3) == 0 ? lp::objective_sense::maximize : lp::objective_sense::minimize;
    std::vector<double> x0(n);
    for (int j = 0; j < n; ++j) {
        double lo = pick(-3, 1), up = lo + pick(0, 5);
        switch (pick(0, 7)) {
        case 0: lo = -inf; break;
        case 1: up = inf; break;
        case 2: lo = -inf, up = inf; break;
        case 3: up = lo; break; // fixed
        default: break;
        }
        const double a = std::isfinite(lo) ? lo : (std::isfinite(up) ? up - 3 : -2);
        const double b = std::isfinite(up) ? up : a + 4;
        x0[j] = a + (b - a) * pick(0, 4) / 4.0;
        p.add_column(pick(-5, 5), lo, up);
    }
    std::vector<lp::triplet> t;
    std::vector<double> ax(m, 0.0);
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < n; ++j)
            if (pick(0, 9) < 5) {
                const double v = pick(0, 1) ? pick(1, 4) : -pick(1, 4);
                t.push_back({i, j, v});
                ax[i] += v * x0[j];
            }
    auto add_entry = [&](int i, int j, double v) {
        t.push_back({i, j, v});
        ax[i] += v * x0[j];
    };
    p.row_lower.assign(m, -inf);
    p.row_upper.assign(m, inf);
    p.row_names.assign(m, "");
    auto set_rows = [&] {
        for (int i = 0; i < m; ++i) {
            switch (pick(0, 4)) {
            case 0: p.row_lower[i] = p.row_upper[i] = ax[i]; break;
            case 1: p.row_upper[i] = ax[i] + pick(0, 3); break;
            case 2: p.row_lower[i] = ax[i] - pick(0, 3); break;
            case 3: p.row_lower[i] = ax[i] - pick(0, 2), p.row_upper[i] = ax[i] + pick(0, 2); break;
            default: break; // free row
            }
        }
    };
    const int target = pick(0, n - 1), row = pick(0, m - 1);
    switch (feature) {
    case 0: // singleton rows: a row with one nonzero
        std::erase_if(t, [&](const lp::triplet& e) { return e.row == row; });
        ax[row] = 0;
        add_entry(row, target, pick(1, 3) * (pick(0, 1) ? 1.0 : -1.0));
        break;
    case 1: // fixed columns
        p.col_lower[target] = p.col_upper[target] = x0[target] = pick(-2, 2);
        ax.assign(m, 0.0);
        for (auto& e : t) ax[e.row] += e.value * x0[e.col];
        break;
    case 2: // empty columns
        std::erase_if(t, [&](const lp::triplet& e) { return e.col == target; });
        ax.assign(m, 0.0);
        for (auto& e : t) ax[e.row] += e.value * x0[e.col];
        break;
    case 3: { // free column singletons
        std::erase_if(t, [&](const lp::triplet& e) { return e.col == target; });
        p.col_lower[target] = -inf, p.col_upper[target] = inf;
        ax.assign(m, 0.0);
        for (auto& e : t) ax[e.row] += e.value * x0[e.col];
        add_entry(row, target, pick(1, 3) * (pick(0, 1) ? 1.0 : -1.0));
        break;
    }
    case 4: { // implied free: a column singleton with loose bounds in an equality of bounded columns
        std::erase_if(t, [&](const lp::triplet& e) { return e.row == row || e.col == target; });
        for (int j = 0; j < n; ++j)
            if (j != target) {
                if (!std::isfinite(p.col_lower[j])) p.col_lower[j] = x0[j] - 1;
                if (!std::isfinite(p.col_upper[j])) p.col_upper[j] = x0[j] + 1;
            }
        p.col_lower[target] = -100, p.col_upper[target] = 100;
        ax.assign(m, 0.0);
        for (auto& e : t) ax[e.row] += e.value * x0[e.col];
        for (int j = 0; j < n; ++j)
            if (j != target && pick(0, 1)) add_entry(row, j, pick(1, 2));
        add_entry(row, target, 1.0);
        break;
    }
    default: break;
    }
    set_rows();
    if (feature == 4) p.row_lower[row] = p.row_upper[row] = ax[row];
    if (feature == 5) { // forcing rows: the row's bound is its smallest activity
        for (int j = 0; j < n; ++j) {
            if (!std::isfinite(p.col_lower[j])) p.col_lower[j] = -1;
            if (!std::isfinite(p.col_upper[j])) p.col_upper[j] = p.col_lower[j] + 2;
        }
        double amin = 0;
        bool any = false;
        for (auto& e : t)
            if (e.row == row) amin += e.value * (e.value > 0 ? p.col_lower[e.col] : p.col_upper[e.col]), any = true;
        if (any) p.row_lower[row] = -inf, p.row_upper[row] = amin;
    }
    if (feature == 6) { // infeasible: a singleton row against the column's bounds
        if (std::isfinite(p.col_upper[target])) {
            p.add_row(p.col_upper[target] + 1, inf);
            t.push_back({m, target, 1.0});
        }
    }
    if (feature == 7) { // unbounded: an empty column with a cost that pulls it to an infinite bound
        p.add_column(p.sense == lp::objective_sense::minimize ? -1.0 : 1.0, 0, inf);
    }
    p.matrix = lp::csc_matrix::from_triplets(p.num_rows(), p.num_cols(), t);
    return p;
}

double max_violation(const lp::lp_problem& p, const std::vector<double>& x) {
    double worst = 0;
    for (int j = 0; j < p.num_cols(); ++j)
        worst = std::max({worst, p.col_lower[j] - x[j], x[j] - p.col_upper[j]});
    std::vector<double> ax(p.num_rows(), 0.0);
    for (int j = 0; j < p.num_cols(); ++j)
        for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k) ax[p.matrix.index[k]] += p.matrix.value[k] * x[j];
    for (int i = 0; i < p.num_rows(); ++i) worst = std::max({worst, p.row_lower[i] - ax[i], ax[i] - p.row_upper[i]});
    return worst;
}

double objective_of(const lp::lp_problem& p, const std::vector<double>& x) {
    double z = p.objective_offset;
    for (int j = 0; j < p.num_cols(); ++j) z += p.cost[j] * x[j];
    return z;
}

} // namespace

TEST_SUITE("lp.presolve") {

TEST_CASE("presolve: random small LPs give the status and optimum of the unpresolved solve") {
    std::mt19937 rng(424242u);
    lp::presolve_statistics total;
    int optimal = 0, infeasible = 0, unbounded = 0, proved_infeasible = 0, proved_unbounded = 0, warm = 0;
    std::int64_t final_iterations = 0, repairs = 0;
    const int instances = 4000;
    for (int k = 0; k < instances; ++k) {
        const lp::lp_problem p = random_lp(rng, k % 9);
        CAPTURE(k);
        lp::simplex_solver plain(p);
        const termination t0 = plain.solve();
        REQUIRE((t0 == termination::optimal || t0 == termination::infeasible || t0 == termination::unbounded));

        // The presolve itself, its reduced LP and its postsolved point.
        lp::presolver pre(p);
        const lp::presolve_outcome outcome = pre.run();
        const auto& st = pre.statistics();
        total.empty_rows += st.empty_rows;
        total.empty_columns += st.empty_columns;
        total.fixed_columns += st.fixed_columns;
        total.singleton_rows += st.singleton_rows;
        total.forcing_rows += st.forcing_rows;
        total.redundant_rows += st.redundant_rows;
        total.redundant_sides += st.redundant_sides;
        total.free_column_singletons += st.free_column_singletons;
        total.implied_free_column_singletons += st.implied_free_column_singletons;
        total.dominated_columns += st.dominated_columns;
        total.doubleton_equations += st.doubleton_equations;
        if (outcome == lp::presolve_outcome::infeasible) {
            ++proved_infeasible;
            CHECK(t0 == termination::infeasible); // a proof of infeasibility must be right
        } else if (outcome == lp::presolve_outcome::unbounded) {
            ++proved_unbounded;
            CHECK(t0 != termination::optimal); // unbounded if feasible
        } else {
            const lp::lp_problem& red = pre.reduced();
            CHECK(red.num_rows() == p.num_rows() - st.rows_removed);
            CHECK(red.num_cols() == p.num_cols() - st.columns_removed);
            termination rt = termination::optimal;
            std::vector<double> xr;
            lp::basis br;
            double zr = red.objective_offset;
            if (red.num_cols() > 0) {
                lp::simplex_solver rs(red);
                rt = rs.solve();
                xr = rs.primal();
                br = rs.get_basis();
                zr = rs.objective();
            }
            if (t0 == termination::optimal) {
                REQUIRE(rt == termination::optimal);
                CHECK(zr == doctest::Approx(plain.objective()).epsilon(1e-7));
                const auto s = pre.postsolve(xr, br);
                CHECK(s.b.basic_count() == p.num_rows());
                CHECK(max_violation(p, s.x) <= 1e-7);
                CHECK(objective_of(p, s.x) == doctest::Approx(plain.objective()).epsilon(1e-7));
            } else if (t0 == termination::infeasible) {
                CHECK(rt == termination::infeasible);
            } else {
                CHECK(rt != termination::optimal);
            }
        }

        // The whole path: presolve, reduced solve, postsolve, warm solve of the original.
        const lp::presolved_solve r = lp::solve_with_presolve(p, lp::simplex_options{});
        CHECK(r.status == t0);
        if (t0 == termination::optimal) {
            ++optimal;
            CHECK(r.solver.objective() == doctest::Approx(plain.objective()).epsilon(1e-7));
            CHECK(max_violation(p, r.solver.primal()) <= 1e-7);
            if (!r.fell_back) {
                ++warm, final_iterations += r.final_iterations;
                repairs += r.solver.statistics().basis_repairs;
            }
        }
        infeasible += t0 == termination::infeasible;
        unbounded += t0 == termination::unbounded;
    }
    MESSAGE("optimal " << optimal << ", infeasible " << infeasible << ", unbounded " << unbounded
                       << "; presolve proved infeasible " << proved_infeasible << ", unbounded " << proved_unbounded
                       << "; warm final solves " << warm << " with " << final_iterations << " iterations, "
                       << repairs << " basis repairs");
    MESSAGE("rules: empty rows " << total.empty_rows << ", empty columns " << total.empty_columns << ", fixed "
                                 << total.fixed_columns << ", singleton rows " << total.singleton_rows << ", forcing "
                                 << total.forcing_rows << ", redundant " << total.redundant_rows << ", redundant sides " << total.redundant_sides << ", free singletons "
                                 << total.free_column_singletons << ", implied free "
                                 << total.implied_free_column_singletons << ", dominated " << total.dominated_columns
                                 << ", doubletons " << total.doubleton_equations);
    CHECK(optimal > instances / 4);
    CHECK(infeasible > 0);
    CHECK(unbounded > 0);
    CHECK(proved_infeasible > 0);
    CHECK(proved_unbounded > 0);
    CHECK(warm == optimal); // an optimal LP is never solved by the fallback
    CHECK(total.empty_rows > 0);
    CHECK(total.empty_columns > 0);
    CHECK(total.fixed_columns > 0);
    CHECK(total.singleton_rows > 0);
    CHECK(total.forcing_rows > 0);
    CHECK(total.redundant_rows > 0);
    CHECK(total.redundant_sides > 0);
    CHECK(total.free_column_singletons > 0);
    CHECK(total.implied_free_column_singletons > 0);
    CHECK(total.dominated_columns > 0);
    CHECK(total.doubleton_equations > 0);
}

TEST_CASE("presolve: a forcing row fixes its columns and postsolve restores them") {
    // x + y <= 0 with x, y >= 0: both fixed at 0; z free in z - x = 1 (a free singleton).
    lp::lp_problem p;
    p.add_column(1, 0, 10);
    p.add_column(1, 0, 10);
    p.add_column(2, -inf, inf);
    p.row_lower = {-inf, 1};
    p.row_upper = {0, 1};
    p.row_names = {"", ""};
    p.matrix = lp::csc_matrix::from_triplets(2, 3, {{0, 0, 1}, {0, 1, 1}, {1, 2, 1}, {1, 0, -1}});
    lp::presolver pre(p);
    REQUIRE(pre.run() == lp::presolve_outcome::reduced);
    CHECK(pre.statistics().forcing_rows >= 1);
    CHECK(pre.reduced().num_rows() == 0);
    CHECK(pre.reduced().num_cols() == 0);
    CHECK(pre.reduced().objective_offset == doctest::Approx(2.0));
    const auto s = pre.postsolve({}, {});
    CHECK(s.x[0] == 0.0);
    CHECK(s.x[1] == 0.0);
    CHECK(s.x[2] == doctest::Approx(1.0));
    const auto r = lp::solve_with_presolve(p, {});
    CHECK(r.status == termination::optimal);
    CHECK(r.solver.objective() == doctest::Approx(2.0));
    CHECK(r.final_iterations == 0); // the postsolved basis is optimal
}

} // TEST_SUITE

namespace {

void check_netlib_presolved(const std::string& file) {
    const auto optima = test::known_optima(file.substr(0, file.find('/') + 1));
    REQUIRE(optima.count(file) == 1);
    const double optimum = optima.at(file);
    const lp::lp_problem p = io::read_mps(test::data_path(file));
    const lp::presolved_solve r = lp::solve_with_presolve(p, lp::simplex_options{});
    MESSAGE(file << ": removed " << r.presolve.rows_removed << " rows, " << r.presolve.columns_removed
                 << " columns; iterations " << r.reduced_iterations << " + " << r.final_iterations
                 << (r.fell_back ? " (fallback: " + r.fallback_reason + ")" : std::string()));
    REQUIRE(r.status == termination::optimal);
    CHECK_FALSE(r.fell_back);
    const double scale = std::max(1.0, std::abs(optimum));
    CHECK(std::abs(r.solver.objective() - optimum) <= 1e-6 * scale);
    const test::kkt_violations v = test::kkt_report(p, r.solver, 1e-6);
    CHECK(v.primal <= 1e-6);
    CHECK(v.reduced_cost <= 1e-6);
    CHECK(v.dual_sign_column <= 1e-6);
    CHECK(v.dual_sign_row <= 1e-6);
}

} // namespace

TEST_SUITE("lp.presolve") {
TEST_CASE("presolve: the small Netlib LPs reach their known optima") {
    for (const char* name : {"afiro", "adlittle", "blend", "sc50a", "sc50b", "sc105", "share2b", "stocfor1", "kb2",
                             "israel", "recipe"}) {
        const std::string shown = name;
        CAPTURE(shown);
        check_netlib_presolved(std::string("netlib/") + name + ".mps.gz");
    }
}
TEST_CASE("presolve: Netlib czprob, sctap3, ship12l, woodw, nesm, perold") {
    for (const char* name : {"czprob", "sctap3", "ship12l", "woodw", "nesm", "perold"}) {
        const std::string shown = name;
        CAPTURE(shown);
        check_netlib_presolved(std::string("netlib-large/") + name + ".mps.gz");
    }
}
} // TEST_SUITE

TEST_SUITE("long") {
TEST_CASE("presolve: the larger Netlib LPs reach their known optima") {
    for (const char* name : {"25fv47", "80bau3b", "bnl2", "cycle", "d2q06c", "degen3", "greenbea", "pilot", "pilot87",
                             "maros-r7", "fit2p", "dfl001"}) {
        const std::string shown = name;
        CAPTURE(shown);
        check_netlib_presolved(std::string("netlib-large/") + name + ".mps.gz");
    }
}
} // TEST_SUITE
