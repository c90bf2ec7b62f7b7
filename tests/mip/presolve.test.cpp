// Tests of mip/presolve.hpp: on many small random MIPs, the presolved problem has exactly the original's
// integer points (pure integer) or optimum (mixed), and branch-and-cut with presolve matches brute force.
#include <doctest/doctest.h>

#include "../support/integer_mask.hpp"

#include <scanplan/lp/simplex.hpp>
#include <scanplan/mip/branch_and_cut.hpp>
#include <scanplan/mip/presolve.hpp>
#include <scanplan/mip/solution_check.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <set>
#include <string>
#include <vector>

using namespace scanplan;

namespace {

using test_support::integer_mask;

/// A small random MIP: a few integer columns with small bounds (binaries among them), a few continuous ones,
/// rows of every kind with rhs around a random point (so most are feasible), large coefficients now and then
/// (so coefficient tightening has work), and now and then a row that fixes or bounds a column.
lp::lp_problem random_mip(std::mt19937& rng, bool pure_integer) {
    auto uni = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
    auto real = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    lp::lp_problem p;
    p.sense = uni(0, 3) == 0 ? lp::objective_sense::maximize : lp::objective_sense::minimize;
    p.objective_offset = uni(-3, 3);
    const int ni = uni(1, 5), nc = pure_integer ? 0 : uni(1, 2), m = uni(1, 5);
    std::vector<double> x0;
    for (int j = 0; j < ni; ++j) {
        const bool binary = uni(0, 1) == 0;
        const int lo = binary ? 0 : uni(-2, 1), up = binary ? 1 : lo + uni(0, 3);
        p.add_column(uni(-6, 6), lo, up, {}, {}, "x" + std::to_string(j), lp::var_kind::integer);
        x0.push_back(uni(lo, up));
    }
    for (int j = 0; j < nc; ++j) {
        const double lo = uni(-2, 0), up = lo + uni(0, 4);
        p.add_column(real(-4, 4), lo, up, {}, {}, "y" + std::to_string(j));
        x0.push_back(real(lo, up));
    }
    const int n = ni + nc;
    for (int i = 0; i < m; ++i) {
        std::vector<int> cols;
        std::vector<double> vals;
        const int len = uni(1, n);
        std::vector<int> perm(n);
        for (int j = 0; j < n; ++j) perm[j] = j;
        std::shuffle(perm.begin(), perm.end(), rng);
        double act = 0;
        for (int k = 0; k < len; ++k) {
            double a = uni(1, 0 == uni(0, 3) ? 20 : 6) * (uni(0, 1) ? 1.0 : -1.0);
            if (perm[k] >= ni && uni(0, 2) == 0) a += 0.5;
            cols.push_back(perm[k]);
            vals.push_back(a);
            act += a * x0[perm[k]];
        }
        const int kind = uni(0, 5);
        const double slack = uni(0, 1) == 0 ? 0.0 : uni(0, 8) + (uni(0, 3) == 0 ? 0.5 : 0.0);
        const double shift = uni(0, 6) == 0 ? uni(1, 4) : 0.0; // sometimes cut the point off
        if (kind <= 1)
            p.add_row(-lp::inf, act + slack - shift, cols, vals);
        else if (kind <= 3)
            p.add_row(act - slack + shift, lp::inf, cols, vals);
        else if (kind == 4)
            p.add_row(act + shift, act + shift, cols, vals);
        else
            p.add_row(act - slack, act + slack + uni(0, 2), cols, vals);
    }
    return p;
}

struct brute_result {
    bool feasible = false;
    double best = 0; ///< in the problem's sense
    std::vector<std::vector<double>> integer_points; ///< pure integer: every feasible point
};

/// Enumerates every integer point within the bounds; with continuous columns, the LP over them (the
/// integer columns fixed) is solved by the simplex. Bounds of integer columns are rounded inwards.
brute_result brute_force(const lp::lp_problem& p) {
    const auto is_int = integer_mask(p);
    const int n = p.num_cols();
    std::vector<int> ints;
    for (int j = 0; j < n; ++j)
        if (is_int[j]) ints.push_back(j);
    const bool pure = static_cast<int>(ints.size()) == n;
    const double sg = p.sense == lp::objective_sense::maximize ? -1.0 : 1.0;
    brute_result r;
    double best = lp::inf; // as a minimization
    std::vector<double> x(n, 0.0);
    std::function<void(std::size_t)> rec = [&](std::size_t k) {
        if (k == ints.size()) {
            if (pure) {
                if (mip::satisfies_problem(p, is_int, x, 1e-9, 1e-9)) {
                    r.feasible = true;
                    r.integer_points.push_back(x);
                    best = std::min(best, sg * mip::objective_at(p, x));
                }
                return;
            }
            lp::lp_problem q = p;
            for (int j : ints) {
                q.col_lower[j] = q.col_upper[j] = x[j];
                q.col_kind[j] = lp::var_kind::continuous;
            }
            lp::simplex_solver s(q);
            if (s.solve() == termination::optimal) {
                r.feasible = true;
                best = std::min(best, sg * s.objective());
            }
            return;
        }
        const int j = ints[k];
        const double lo = std::ceil(p.col_lower[j] - 1e-9), up = std::floor(p.col_upper[j] + 1e-9);
        for (double v = lo; v <= up; v += 1.0) {
            x[j] = v;
            rec(k + 1);
        }
    };
    rec(0);
    r.best = sg * best;
    return r;
}

mip::presolve_settings only(bool bounds, bool coefficients, bool probing) {
    mip::presolve_settings s;
    s.bounds = bounds;
    s.coefficients = coefficients;
    s.probing = probing;
    return s;
}

struct variant {
    const char* name;
    mip::presolve_settings settings;
};
const variant variants[] = {
    {"bounds", only(true, false, false)},
    {"coefficients", only(false, true, false)},
    {"probing", only(false, false, true)},
    {"all", only(true, true, true)},
};

std::string describe(const lp::lp_problem& p) {
    std::string s = p.sense == lp::objective_sense::maximize ? "max" : "min";
    for (int j = 0; j < p.num_cols(); ++j)
        s += " " + std::to_string(p.cost[j]) + (p.col_kind[j] == lp::var_kind::integer ? "i" : "c") + "[" +
             std::to_string(p.col_lower[j]) + "," + std::to_string(p.col_upper[j]) + "]";
    s += " |";
    for (int i = 0; i < p.num_rows(); ++i) {
        s += " " + std::to_string(p.row_lower[i]) + "<=";
        for (int j = 0; j < p.num_cols(); ++j)
            for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k)
                if (p.matrix.index[k] == i) s += std::to_string(p.matrix.value[k]) + "*" + std::to_string(j) + " ";
        s += "<=" + std::to_string(p.row_upper[i]) + ";";
    }
    return s;
}

} // namespace

TEST_SUITE("mip.presolve") {

TEST_CASE("mip presolve keeps exactly the integer points of random pure-integer MIPs, per reduction and together") {
    for (const variant& v : variants) {
        const std::string name = v.name;
        CAPTURE(name);
        std::mt19937 rng(1234);
        mip::presolve_counts total;
        int infeasible = 0, feasible = 0, fewer_rows = 0;
        for (int trial = 0; trial < 2000; ++trial) {
            const lp::lp_problem p = random_mip(rng, true);
            CAPTURE(trial);
            CAPTURE(describe(p));
            const brute_result orig = brute_force(p);
            mip::mip_presolver pre(p, integer_mask(p), v.settings);
            const mip::presolve_status st = pre.run();
            const auto& c = pre.counts();
            total.bounds_tightened += c.bounds_tightened;
            total.coefficients_tightened += c.coefficients_tightened;
            total.probing_fixings += c.probing_fixings;
            total.rows_removed += c.rows_removed;
            total.columns_removed += c.columns_removed;
            if (st == mip::presolve_status::infeasible) {
                ++infeasible;
                REQUIRE_FALSE(orig.feasible); // never makes a feasible instance infeasible
                continue;
            }
            const lp::lp_problem& r = pre.reduced();
            if (r.num_rows() < p.num_rows()) ++fewer_rows;
            // The reduced problem's integer points, mapped back, are exactly the original's.
            std::set<std::vector<double>> want(orig.integer_points.begin(), orig.integer_points.end());
            std::set<std::vector<double>> got;
            if (r.num_cols() == 0) {
                std::vector<double> x = pre.postsolve({});
                if (mip::satisfies_problem(r, integer_mask(r), {}, 1e-9, 1e-9)) got.insert(x);
            } else {
                for (const auto& xr : brute_force(r).integer_points) got.insert(pre.postsolve(xr));
            }
            REQUIRE(got == want);
            if (orig.feasible) ++feasible;
        }
        MESSAGE(v.name << ": " << feasible << " feasible, " << infeasible << " found infeasible, bounds "
                       << total.bounds_tightened << ", coefficients " << total.coefficients_tightened << ", probing fixings "
                       << total.probing_fixings << ", rows removed " << total.rows_removed << ", columns removed "
                       << total.columns_removed);
        // The reductions under test did fire (a test that never reduces anything cannot fail).
        CHECK(feasible > 500);
        if (v.settings.bounds) {
            CHECK(total.bounds_tightened > 100);
            CHECK(total.columns_removed > 50);
            CHECK(fewer_rows > 50);
            CHECK(infeasible > 10);
        }
        if (v.settings.coefficients) CHECK(total.coefficients_tightened > 50);
        if (v.settings.probing) CHECK(total.probing_fixings > (v.settings.bounds ? 0 : 100)); // propagation gets most first
    }
}

TEST_CASE("mip presolve keeps the optimum of random mixed-integer MIPs, per reduction and together") {
    for (const variant& v : variants) {
        const std::string name = v.name;
        CAPTURE(name);
        std::mt19937 rng(99);
        for (int trial = 0; trial < 400; ++trial) {
            const lp::lp_problem p = random_mip(rng, false);
            CAPTURE(trial);
            CAPTURE(describe(p));
            const brute_result orig = brute_force(p);
            mip::mip_presolver pre(p, integer_mask(p), v.settings);
            if (pre.run() == mip::presolve_status::infeasible) {
                REQUIRE_FALSE(orig.feasible);
                continue;
            }
            const lp::lp_problem& r = pre.reduced();
            if (r.num_cols() == 0) {
                const std::vector<double> x = pre.postsolve({});
                REQUIRE(orig.feasible == mip::satisfies_problem(p, integer_mask(p), x, 1e-7, 1e-9));
                if (orig.feasible) CHECK(mip::objective_at(p, x) == doctest::Approx(orig.best).epsilon(1e-7));
                continue;
            }
            const brute_result red = brute_force(r);
            REQUIRE(red.feasible == orig.feasible);
            if (orig.feasible) CHECK(red.best == doctest::Approx(orig.best).epsilon(1e-7));
        }
    }
}

TEST_CASE("branch-and-cut with mip presolve matches brute force on random MIPs, per reduction and together") {
    for (const variant& v : variants) {
        const std::string name = v.name;
        CAPTURE(name);
        std::mt19937 rng(4321);
        int presolved = 0;
        for (int trial = 0; trial < 300; ++trial) {
            const lp::lp_problem p = random_mip(rng, trial % 2 == 0);
            CAPTURE(trial);
            CAPTURE(describe(p));
            const brute_result orig = brute_force(p);
            mip::mip_options o;
            o.presolve = true;
            o.presolve_bounds = v.settings.bounds;
            o.presolve_coefficients = v.settings.coefficients;
            o.presolve_probing = v.settings.probing;
            mip::branch_and_cut<> bc(p, o);
            const termination t = bc.solve();
            if (bc.statistics().presolved) ++presolved;
            if (!orig.feasible) {
                CHECK(t == termination::infeasible);
                CHECK_FALSE(bc.has_solution());
                continue;
            }
            REQUIRE(t == termination::optimal);
            REQUIRE(bc.has_solution());
            const auto& x = bc.solution();
            REQUIRE(static_cast<int>(x.size()) == p.num_cols()); // the original's space
            CHECK(mip::satisfies_problem(p, integer_mask(p), x, 1e-6, 1e-6));
            CHECK(bc.objective() == doctest::Approx(orig.best).epsilon(1e-6));
            CHECK(mip::objective_at(p, x) == doctest::Approx(orig.best).epsilon(1e-6));
            CHECK(bc.bound() == doctest::Approx(orig.best).epsilon(1e-6));
        }
        CHECK(presolved == 300);
    }
}

TEST_CASE("mip presolve tightens the coefficients of a knapsack row on binaries") {
    // 10 x1 + 4 x2 <= 12 (x binary) has the integer points of x1 + x2 <= 1: the presolve finds 2 x1 + 2 x2 <= 2.
    lp::lp_problem p;
    p.sense = lp::objective_sense::maximize;
    p.add_column(3, 0, 1, {}, {}, "x1", lp::var_kind::integer);
    p.add_column(2, 0, 1, {}, {}, "x2", lp::var_kind::integer);
    const int cols[] = {0, 1};
    const double vals[] = {10, 4};
    p.add_row(-lp::inf, 12, cols, vals);
    mip::mip_presolver pre(p, integer_mask(p), only(false, true, false));
    REQUIRE(pre.run() == mip::presolve_status::reduced);
    const lp::lp_problem& r = pre.reduced();
    REQUIRE(r.num_rows() == 1);
    REQUIRE(r.num_cols() == 2);
    CHECK(pre.counts().coefficients_tightened == 2);
    CHECK(r.matrix.value[0] == doctest::Approx(2));
    CHECK(r.matrix.value[1] == doctest::Approx(2));
    CHECK(r.row_upper[0] == doctest::Approx(2));
    // The LP relaxation is tighter: max 3 x1 + 2 x2 is 3 now (it was 3 + 2 * 0.5 = 4).
    lp::lp_problem relaxed = r;
    for (auto& k : relaxed.col_kind) k = lp::var_kind::continuous;
    lp::simplex_solver s(relaxed);
    REQUIRE(s.solve() == termination::optimal);
    CHECK(s.objective() == doctest::Approx(3));
}

TEST_CASE("mip presolve: bound propagation, singleton rows and fixed columns on a small example") {
    // x + y + z <= 1.5 and 2 x >= 1 (x, y, z binary): x = 1, then y = z = 0; nothing is left.
    lp::lp_problem p;
    for (const char* name : {"x", "y", "z"}) p.add_column(-1, 0, 1, {}, {}, name, lp::var_kind::integer);
    const int c3[] = {0, 1, 2};
    const double ones[] = {1, 1, 1};
    p.add_row(-lp::inf, 1.5, c3, ones);
    const int c1[] = {0};
    const double two[] = {2};
    p.add_row(1, lp::inf, c1, two);
    mip::mip_presolver pre(p, integer_mask(p), only(true, false, false));
    REQUIRE(pre.run() == mip::presolve_status::reduced);
    CHECK(pre.reduced().num_cols() == 0);
    CHECK(pre.reduced().num_rows() == 0);
    CHECK(pre.counts().rows_removed == 2);
    CHECK(pre.counts().columns_removed == 3);
    const std::vector<double> x = pre.postsolve({});
    CHECK(x == std::vector<double>{1, 0, 0});
    CHECK(pre.reduced().objective_offset == doctest::Approx(-1));
    mip::branch_and_cut<> bc(p);
    REQUIRE(bc.solve() == termination::optimal);
    CHECK(bc.objective() == doctest::Approx(-1));
    CHECK(bc.statistics().presolve_columns_removed == 3);
}

TEST_CASE("mip presolve: probing fixes a binary whose one value is infeasible") {
    // x + y <= 1, x - z >= 0, y + z >= 1... with z binary: z = 1 forces x = 1 then y = 0 (fine); z = 0 forces y = 1,
    // x = 0. Add x + y + 2 z <= 2: z = 1 with x = 1 breaks it, so z = 0 and the rest follows.
    lp::lp_problem p;
    for (const char* name : {"x", "y", "z"}) p.add_column(1, 0, 1, {}, {}, name, lp::var_kind::integer);
    const int a[] = {0, 1};
    const double a1[] = {1, 1};
    p.add_row(-lp::inf, 1, a, a1);
    const int b[] = {0, 2};
    const double b1[] = {1, -1};
    p.add_row(0, lp::inf, b, b1);
    const int c[] = {1, 2};
    const double c1[] = {1, 1};
    p.add_row(1, lp::inf, c, c1);
    const int d[] = {0, 1, 2};
    const double d1[] = {1, 1, 2};
    p.add_row(-lp::inf, 2, d, d1);
    mip::mip_presolver pre(p, integer_mask(p), only(false, false, true));
    REQUIRE(pre.run() == mip::presolve_status::reduced);
    CHECK(pre.counts().probing_fixings >= 1);
    CHECK(pre.reduced().num_cols() == 0);
    CHECK(pre.postsolve({}) == std::vector<double>{0, 1, 0});
}

TEST_CASE("mip presolve finds a small infeasible MIP infeasible, and can be turned off") {
    // 2 x + 2 y = 3 with x, y integer and x <= 0.5: x = 0, then y = 1.5, not integer (propagation with rounding sees it).
    lp::lp_problem p;
    p.add_column(1, 0, 3, {}, {}, "x", lp::var_kind::integer);
    p.add_column(1, 0, 3, {}, {}, "y", lp::var_kind::integer);
    const int c[] = {0, 1};
    const double v[] = {2, 2};
    p.add_row(3, 3, c, v);
    const int c0[] = {0};
    const double one[] = {1};
    p.add_row(-lp::inf, 0.5, c0, one); // x <= 0.5: x = 0, then 2 y = 3: y = 1.5, not integer
    mip::mip_presolver pre(p, integer_mask(p));
    CHECK(pre.run() == mip::presolve_status::infeasible);
    mip::branch_and_cut<> on(p);
    CHECK(on.solve() == termination::infeasible);
    CHECK(on.statistics().presolved);
    mip::mip_options o;
    o.presolve = false;
    mip::branch_and_cut<> off(p, o);
    CHECK(off.solve() == termination::infeasible);
    CHECK_FALSE(off.statistics().presolved);
}

} // TEST_SUITE
