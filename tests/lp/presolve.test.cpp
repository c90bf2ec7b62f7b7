// LP presolve (lp/presolve.hpp): thousands of random small LPs built so that every
// reduction fires, solved with and without presolve, and the Netlib LPs to their optima.
#include <doctest/doctest.h>

#include <scanplan/io/mps.hpp>
#include <scanplan/lp/presolve.hpp>
#include <scanplan/lp/simplex.hpp>

#include <Eigen/Dense>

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

/// The reduced LP's solve (an LP without columns is its objective offset, optimal).
struct reduced_solution {
    termination status = termination::optimal;
    std::vector<double> x, y;
    lp::basis b;
    double objective = 0.0;
};

reduced_solution solve_reduced(const lp::lp_problem& red) {
    reduced_solution r;
    r.objective = red.objective_offset;
    if (red.num_cols() == 0) return r;
    lp::simplex_solver rs(red);
    r.status = rs.solve();
    r.x = rs.primal();
    r.y = rs.row_duals();
    r.b = rs.get_basis();
    r.objective = rs.objective();
    return r;
}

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
            const reduced_solution rsol = solve_reduced(red);
            if (t0 == termination::optimal) {
                REQUIRE(rsol.status == termination::optimal);
                CHECK(rsol.objective == doctest::Approx(plain.objective()).epsilon(1e-7));
                const auto s = pre.postsolve(rsol.x, rsol.b);
                CHECK(s.b.basic_count() == p.num_rows());
                CHECK(max_violation(p, s.x) <= 1e-7);
                CHECK(objective_of(p, s.x) == doctest::Approx(plain.objective()).epsilon(1e-7));
            } else if (t0 == termination::infeasible) {
                CHECK(rsol.status == termination::infeasible);
            } else {
                CHECK(rsol.status != termination::optimal);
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

/// The random LP of random_lp with planted duplicates: `rows` copies of rows as lambda a_i with
/// bounds lambda times row i's (sides swapped for lambda < 0), shifted, loosened, fixed or half
/// infinite at random (so the merged bounds can be equal, tighter on one side, or cross), and
/// `cols` copies of columns as lambda a_j with cost lambda c_j or not and random bounds (the
/// original sometimes made half infinite, for the dominance rule); rows and columns shuffled.
lp::lp_problem planted_duplicates(std::mt19937& rng, int rows, int cols) {
    auto pick = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
    lp::lp_problem p = random_lp(rng, pick(0, 8));
    auto lambda = [&] {
        static constexpr double choices[] = {1, -1, 2, -2, 0.5, -0.5, 3, -3, 0.1, -1.5, 7, -0.25};
        return choices[pick(0, 11)];
    };
    std::vector<lp::triplet> t = p.matrix.to_triplets();
    for (int c = 0; c < rows; ++c) {
        std::vector<int> count(p.num_rows(), 0);
        for (auto& e : t) ++count[e.row];
        std::vector<int> cand;
        for (int i = 0; i < p.num_rows(); ++i)
            if (count[i] >= 2) cand.push_back(i);
        if (cand.empty()) break;
        const int i = cand[pick(0, static_cast<int>(cand.size()) - 1)];
        double lo = p.row_lower[i], up = p.row_upper[i];
        switch (pick(0, 5)) {
        case 0: break; // the same bounds
        case 1: // shifted sides
            lo += pick(-2, 2), up += pick(-2, 2);
            if (lo > up) lo = up = (pick(0, 1) ? lo : up);
            break;
        case 2: lo = std::isfinite(lo) ? lo - pick(0, 2) : lo, up = inf; break;
        case 3: lo = -inf, up = std::isfinite(up) ? up + pick(-1, 2) : up; break;
        case 4: { // an equality, maybe outside row i's range
            const double base = std::isfinite(lo) ? lo : std::isfinite(up) ? up : 0.0;
            lo = up = base + pick(-2, 2);
            break;
        }
        default: lo = std::isfinite(lo) ? lo - 1 : lo, up = std::isfinite(up) ? up + 1 : up; break; // looser
        }
        const double l = lambda();
        const int k = p.num_rows();
        p.row_lower.push_back(l > 0 ? l * lo : l * up);
        p.row_upper.push_back(l > 0 ? l * up : l * lo);
        p.row_names.emplace_back();
        const std::size_t before = t.size();
        for (std::size_t q = 0; q < before; ++q)
            if (t[q].row == i) t.push_back({k, t[q].col, l * t[q].value});
    }
    for (int c = 0; c < cols; ++c) {
        std::vector<int> count(p.num_cols(), 0);
        for (auto& e : t) ++count[e.col];
        std::vector<int> cand;
        for (int j = 0; j < p.num_cols(); ++j)
            if (count[j] >= 1) cand.push_back(j);
        if (cand.empty()) break;
        const int j = cand[pick(0, static_cast<int>(cand.size()) - 1)];
        switch (pick(0, 5)) { // the original half infinite (or free) now and then
        case 0: p.col_upper[j] = inf; break;
        case 1: p.col_lower[j] = -inf; break;
        case 2: p.col_lower[j] = -inf, p.col_upper[j] = inf; break;
        default: break;
        }
        const double l = lambda();
        double lo = pick(-3, 1), up = lo + pick(0, 5);
        switch (pick(0, 6)) {
        case 0: lo = -inf; break;
        case 1: up = inf; break;
        case 2: lo = -inf, up = inf; break;
        default: break;
        }
        const double cost = pick(0, 1) ? l * p.cost[j] : l * p.cost[j] + (pick(0, 1) ? 1 : -1) * pick(1, 3);
        const int k = p.add_column(cost, lo, up);
        const std::size_t before = t.size();
        for (std::size_t q = 0; q < before; ++q)
            if (t[q].col == j) t.push_back({t[q].row, k, l * t[q].value});
    }
    // Shuffle, so that the copy is as often before its original as after.
    const int m = p.num_rows(), n = p.num_cols();
    std::vector<int> rp(m), cp(n);
    for (int i = 0; i < m; ++i) rp[i] = i;
    for (int j = 0; j < n; ++j) cp[j] = j;
    std::shuffle(rp.begin(), rp.end(), rng);
    std::shuffle(cp.begin(), cp.end(), rng);
    lp::lp_problem q;
    q.sense = p.sense;
    q.cost.resize(n), q.col_lower.resize(n), q.col_upper.resize(n);
    q.col_kind.assign(n, p.col_kind.empty() ? lp::var_kind{} : p.col_kind[0]);
    q.col_names.assign(n, "");
    for (int j = 0; j < n; ++j) {
        q.cost[cp[j]] = p.cost[j];
        q.col_lower[cp[j]] = p.col_lower[j];
        q.col_upper[cp[j]] = p.col_upper[j];
        q.col_kind[cp[j]] = p.col_kind[j];
    }
    q.row_lower.resize(m), q.row_upper.resize(m);
    q.row_names.assign(m, "");
    for (int i = 0; i < m; ++i) q.row_lower[rp[i]] = p.row_lower[i], q.row_upper[rp[i]] = p.row_upper[i];
    for (auto& e : t) e.row = rp[e.row], e.col = cp[e.col];
    q.matrix = lp::csc_matrix::from_triplets(m, n, std::move(t));
    return q;
}

/// The basis b of p in dense arithmetic (A x - s = 0 with the logicals s): whether it has m
/// basics and is nonsingular, how far its basic solution is from the point x (relative), and
/// how far its reduced costs are from optimal signs (nonbasic at lower >= 0, at upper <= 0,
/// at zero 0, in minimization form; fixed variables excepted).
struct basis_check {
    bool nonsingular = false;
    double mismatch = 0, dual = 0;
};
basis_check check_basis(const lp::lp_problem& p, const lp::basis& b, const std::vector<double>& x) {
    basis_check out;
    const int m = p.num_rows(), n = p.num_cols();
    const double sense = p.sense == lp::objective_sense::maximize ? -1.0 : 1.0;
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, n + m);
    for (int j = 0; j < n; ++j)
        for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k) a(p.matrix.index[k], j) = p.matrix.value[k];
    for (int i = 0; i < m; ++i) a(i, n + i) = -1.0;
    std::vector<double> lo(p.col_lower), up(p.col_upper), c(n + m, 0.0);
    lo.insert(lo.end(), p.row_lower.begin(), p.row_lower.end());
    up.insert(up.end(), p.row_upper.begin(), p.row_upper.end());
    for (int j = 0; j < n; ++j) c[j] = sense * p.cost[j];
    std::vector<lp::basis_status> st(b.col_status);
    st.insert(st.end(), b.row_status.begin(), b.row_status.end());
    std::vector<int> basic;
    Eigen::VectorXd z = Eigen::VectorXd::Zero(n + m), rhs = Eigen::VectorXd::Zero(m);
    for (int v = 0; v < n + m; ++v) {
        if (st[v] == lp::basis_status::basic) {
            basic.push_back(v);
            continue;
        }
        z(v) = st[v] == lp::basis_status::at_lower ? lo[v] : st[v] == lp::basis_status::at_upper ? up[v] : 0.0;
        if (!std::isfinite(z(v))) return out; // nonbasic at an infinite bound
        rhs -= a.col(v) * z(v);
    }
    if (static_cast<int>(basic.size()) != m) return out;
    Eigen::MatrixXd bm(m, m);
    Eigen::VectorXd cb(m);
    for (int q = 0; q < m; ++q) bm.col(q) = a.col(basic[q]), cb(q) = c[basic[q]];
    if (m > 0) {
        const Eigen::FullPivLU<Eigen::MatrixXd> lu(bm);
        if (lu.rank() < m) return out;
        const Eigen::VectorXd zb = lu.solve(rhs);
        for (int q = 0; q < m; ++q) z(basic[q]) = zb(q);
    }
    out.nonsingular = true;
    Eigen::VectorXd xv(n + m);
    for (int j = 0; j < n; ++j) xv(j) = x[j];
    for (int i = 0; i < m; ++i) xv(n + i) = a.row(i).head(n).dot(xv.head(n));
    for (int v = 0; v < n + m; ++v) out.mismatch = std::max(out.mismatch, std::abs(z(v) - xv(v)) / (1 + std::abs(xv(v))));
    const Eigen::VectorXd y = m > 0 ? Eigen::VectorXd(bm.transpose().fullPivLu().solve(cb)) : Eigen::VectorXd(0);
    for (int v = 0; v < n + m; ++v) {
        if (st[v] == lp::basis_status::basic || lo[v] == up[v]) continue;
        const double d = c[v] - (m > 0 ? a.col(v).dot(y) : 0.0);
        const double w = st[v] == lp::basis_status::at_lower ? -d : st[v] == lp::basis_status::at_upper ? d : std::abs(d);
        out.dual = std::max(out.dual, w);
    }
    return out;
}

} // namespace

TEST_SUITE("lp.presolve") {

TEST_CASE("presolve: planted duplicate rows and columns") {
    std::mt19937 rng(20261224u);
    // Only the rules whose postsolve keeps an optimal basis optimal (the duplicate ones among them),
    // so the postsolved basis is checked for optimality too; then every rule.
    lp::presolve_options dual_exact;
    dual_exact.forcing_rows = false;
    dual_exact.column_singletons = false;
    dual_exact.dominated_columns = false;
    dual_exact.doubleton_equations = false;
    int dup_rows = 0, dup_cols = 0, dom_cols = 0, optimal = 0, infeasible = 0, unbounded = 0, proved_infeasible = 0,
        proved_unbounded = 0, zero_warm = 0, warm = 0, dual_checked = 0;
    const int instances = 6000;
    for (int k = 0; k < instances; ++k) {
        const int shape = k % 3;
        const lp::lp_problem p = planted_duplicates(rng, shape == 1 ? 0 : 1 + k % 2, shape == 0 ? 0 : 1 + (k / 3) % 2);
        const bool exact = (k / 2) % 2 == 0;
        const lp::presolve_options opt = exact ? dual_exact : lp::presolve_options{};
        CAPTURE(k);
        CAPTURE(exact);
        lp::simplex_solver plain(p);
        const termination t0 = plain.solve();
        REQUIRE((t0 == termination::optimal || t0 == termination::infeasible || t0 == termination::unbounded));
        lp::presolver pre(p, opt);
        const lp::presolve_outcome outcome = pre.run();
        const auto& st = pre.statistics();
        dup_rows += st.duplicate_rows;
        dup_cols += st.duplicate_columns;
        dom_cols += st.dominated_duplicate_columns;
        if (outcome == lp::presolve_outcome::infeasible) {
            ++proved_infeasible;
            CHECK(t0 == termination::infeasible);
        } else if (outcome == lp::presolve_outcome::unbounded) {
            ++proved_unbounded;
            CHECK(t0 != termination::optimal);
        } else {
            const lp::lp_problem& red = pre.reduced();
            CHECK(red.num_rows() == p.num_rows() - st.rows_removed);
            CHECK(red.num_cols() == p.num_cols() - st.columns_removed);
            const reduced_solution rsol = solve_reduced(red);
            if (t0 == termination::optimal) {
                REQUIRE(rsol.status == termination::optimal);
                CHECK(rsol.objective == doctest::Approx(plain.objective()).epsilon(1e-7));
                const auto s = pre.postsolve(rsol.x, rsol.b, true, rsol.y);
                CHECK(s.b.basic_count() == p.num_rows());
                CHECK(max_violation(p, s.x) <= 1e-7);
                CHECK(objective_of(p, s.x) == doctest::Approx(plain.objective()).epsilon(1e-7));
                const basis_check bc = check_basis(p, s.b, s.x);
                CHECK(bc.nonsingular);
                CHECK(bc.mismatch <= 1e-7); // the point is the basis's basic solution
                if (exact) {
                    // The basis is optimal whenever it is without the duplicate rules (the other
                    // rules here may postsolve an optimal basis to a non-optimal one).
                    lp::presolve_options without = opt;
                    without.duplicate_rows = without.duplicate_columns = false;
                    lp::presolver base(p, without);
                    REQUIRE(base.run() == lp::presolve_outcome::reduced);
                    std::vector<double> xb, yb;
                    lp::basis bb;
                    if (base.reduced().num_cols() > 0) {
                        lp::simplex_solver bs(base.reduced());
                        REQUIRE(bs.solve() == termination::optimal);
                        xb = bs.primal(), yb = bs.row_duals(), bb = bs.get_basis();
                    }
                    const auto sb = base.postsolve(xb, bb, true, yb);
                    if (check_basis(p, sb.b, sb.x).dual <= 1e-7) {
                        ++dual_checked;
                        CHECK(bc.dual <= 1e-7);
                    }
                }
            } else if (t0 == termination::infeasible) {
                CHECK(rsol.status == termination::infeasible);
            } else {
                CHECK(rsol.status != termination::optimal);
            }
        }
        const lp::presolved_solve r = lp::solve_with_presolve(p, lp::simplex_options{}, opt);
        CHECK(r.status == t0);
        if (t0 == termination::optimal) {
            ++optimal;
            CHECK(r.solver.objective() == doctest::Approx(plain.objective()).epsilon(1e-7));
            CHECK(max_violation(p, r.solver.primal()) <= 1e-7);
            const test::kkt_violations v = test::kkt_report(p, r.solver, 1e-7);
            CHECK(v.reduced_cost <= 1e-7);
            CHECK(v.dual_sign_column <= 1e-7);
            CHECK(v.dual_sign_row <= 1e-7);
            CHECK_FALSE(r.fell_back);
            if (!r.fell_back) ++warm, zero_warm += r.final_iterations == 0;
        }
        infeasible += t0 == termination::infeasible;
        unbounded += t0 == termination::unbounded;
    }
    MESSAGE("optimal " << optimal << ", infeasible " << infeasible << ", unbounded " << unbounded
                       << "; presolve proved infeasible " << proved_infeasible << ", unbounded " << proved_unbounded
                       << "; duplicate rows " << dup_rows << ", duplicate columns merged " << dup_cols
                       << ", fixed by dominance " << dom_cols << "; warm solves " << warm << ", with 0 iterations "
                       << zero_warm << "; postsolved bases checked optimal " << dual_checked);
    CHECK(optimal > instances / 4);
    CHECK(dual_checked > instances / 10);
    CHECK(proved_infeasible > 0);
    CHECK(dup_rows > instances / 4);
    CHECK(dup_cols > instances / 15);
    CHECK(dom_cols > instances / 20);
}

TEST_CASE("presolve: duplicate rows and columns by hand") {
    // x + 2y in [1, 4] and -2x - 4y in [-6, -3] (the same row times -2: x + 2y in [1.5, 3]);
    // z = 2w in every row with the cost ratio 2 (merged), u = -w in every row with cost 0: raising
    // w and u together keeps A x and lowers the cost, and u has no upper bound, so w' = w + 2z
    // sits at its upper bound 4 (dominance). Optimum: y = 0.75, x = 0, w' = 4.
    lp::lp_problem p;
    p.add_column(1, 0, 10);   // x
    p.add_column(1, 0, 10);   // y
    p.add_column(-1, 0, 2);   // w
    p.add_column(-2, 0, 1);   // z = 2 w
    p.add_column(0, -3, inf); // u = -w, c_u - (-1) c_w = -1
    p.row_lower = {1, -6, -inf};
    p.row_upper = {4, -3, 5};
    p.row_names = {"", "", ""};
    p.matrix = lp::csc_matrix::from_triplets(3, 5, {{0, 0, 1}, {0, 1, 2}, {1, 0, -2}, {1, 1, -4}, {2, 0, 1},
                                                    {2, 2, 1}, {2, 3, 2}, {2, 4, -1}});
    lp::presolve_options opt;
    opt.dominated_columns = false;
    opt.doubleton_equations = false;
    opt.column_singletons = false;
    opt.forcing_rows = false;
    lp::presolver pre(p, opt);
    REQUIRE(pre.run() == lp::presolve_outcome::reduced);
    CHECK(pre.statistics().duplicate_rows == 1);
    CHECK(pre.statistics().duplicate_columns == 1);
    CHECK(pre.statistics().dominated_duplicate_columns == 1);
    lp::simplex_solver plain(p);
    REQUIRE(plain.solve() == termination::optimal);
    const auto r = lp::solve_with_presolve(p, {}, opt);
    REQUIRE(r.status == termination::optimal);
    CHECK(r.solver.objective() == doctest::Approx(plain.objective()));
    CHECK(r.solver.objective() == doctest::Approx(0.75 - 4.0));
    CHECK(r.final_iterations == 0);
    // The same rows with crossing bounds: infeasible.
    p.row_lower[1] = -1, p.row_upper[1] = 0; // x + 2y in [0, 0.5]
    lp::presolver bad(p, opt);
    CHECK(bad.run() == lp::presolve_outcome::infeasible);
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
