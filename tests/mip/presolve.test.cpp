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
    bool unbounded = false; ///< an LP over the continuous columns was unbounded (best is then meaningless)
    double best = 0; ///< in the problem's sense
    std::vector<std::vector<double>> integer_points; ///< pure integer: every feasible point
};

/// Enumerates every integer point within the bounds; with continuous columns, the LP over them (the
/// integer columns fixed) is solved by the simplex. Bounds of integer columns are rounded inwards.
/// `box`: enumeration bounds of integer columns with an infinite bound (implied by the rows, the caller
/// knows); `on_point`: each feasible point (the LP's optimum with continuous columns).
brute_result brute_force(const lp::lp_problem& p, const std::vector<std::pair<double, double>>* box = nullptr,
                         const std::function<void(const std::vector<double>&)>& on_point = {}) {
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
                    if (on_point) on_point(x);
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
            const termination t = s.solve();
            if (t == termination::optimal) {
                r.feasible = true;
                best = std::min(best, sg * s.objective());
                if (on_point) {
                    std::vector<double> y = s.primal();
                    for (int j : ints) y[j] = x[j];
                    on_point(y);
                }
            } else if (t == termination::unbounded || t == termination::infeasible_or_unbounded) {
                r.unbounded = true;
            }
            return;
        }
        const int j = ints[k];
        double lo = std::ceil(p.col_lower[j] - 1e-9), up = std::floor(p.col_upper[j] + 1e-9);
        if (box && !std::isfinite(lo)) lo = (*box)[j].first;
        if (box && !std::isfinite(up)) up = (*box)[j].second;
        REQUIRE((std::isfinite(lo) && std::isfinite(up)));
        for (double v = lo; v <= up; v += 1.0) {
            x[j] = v;
            rec(k + 1);
        }
    };
    rec(0);
    r.best = sg * best;
    return r;
}

/// The branch-and-cut's answer against brute force: infeasible when it is, else optimal
/// with a point of the original problem at the brute-force optimum and the bound there.
void check_like_brute_force(const mip::branch_and_cut<>& bc, termination t, const lp::lp_problem& p,
                            const brute_result& orig) {
    if (!orig.feasible) {
        CHECK(t == termination::infeasible);
        CHECK_FALSE(bc.has_solution());
        return;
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

mip::presolve_settings only(bool bounds, bool coefficients, bool probing, bool parallel = false, bool dominated = false,
                            bool implied = false) {
    mip::presolve_settings s;
    s.bounds = bounds;
    s.coefficients = coefficients;
    s.probing = probing;
    s.parallel = parallel;
    s.dominated = dominated;
    s.implied_integers = implied;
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


/// Column j's entries (row, value).
std::vector<std::pair<int, double>> column_of(const lp::lp_problem& p, int j) {
    std::vector<std::pair<int, double>> c;
    for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k) c.push_back({p.matrix.index[k], p.matrix.value[k]});
    return c;
}

/// A random MIP (random_mip) with planted columns for the column reductions. `box` gets the enumeration
/// bounds of integer columns left with an infinite bound (implied by a planted row, see below).
/// - parallel: a copy k of a column j, a_k = lambda a_j (integers: lambda = +-1), costs proportional or
///   not, bounds finite or not; with `infinite_integer` an integer j gets an infinite bound, and a row on j and
///   k alone bounds it (with x_k's bounds), so brute force can enumerate.
/// - dominated: a column k dominated by a continuous j unbounded in the direction s (s = +1: up): on each
///   <= side s a_ik >= s a_ij, on each >= side <=, equal on both; costs s c_k >= s c_j (as a minimization).
/// - implied: a continuous y with an equality row a y + a sum m_k x_k = a b (x integer, m and b integers).
lp::lp_problem planted_mip(std::mt19937& rng, bool pure_integer, const std::string& what, bool infinite_integer,
                           std::vector<std::pair<double, double>>& box) {
    auto uni = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
    lp::lp_problem p = random_mip(rng, pure_integer);
    const double msense = p.sense == lp::objective_sense::maximize ? -1.0 : 1.0;
    const int n0 = p.num_cols();
    const auto kind_of = [&](int j) { return p.col_kind[j]; };
    const auto col_bounds = [&](bool integer, double& lo, double& up, bool may_be_infinite) {
        lo = uni(-2, 1);
        up = lo + uni(0, 3);
        if (!integer && may_be_infinite) {
            const int w = uni(0, 3);
            if (w == 0) lo = -lp::inf;
            if (w == 1) up = lp::inf;
        }
    };
    if (what == "parallel") {
        const int copies = uni(1, 2);
        for (int c = 0; c < copies; ++c) {
            const int j = uni(0, n0 - 1);
            const bool integer = kind_of(j) == lp::var_kind::integer;
            const double lams[] = {1, -1, 2, -0.5, 3, -1.5};
            const double lam = integer ? (uni(0, 1) ? 1.0 : -1.0) : lams[uni(0, 5)];
            auto col = column_of(p, j);
            std::vector<int> rows;
            std::vector<double> vals;
            for (auto& [i, a] : col) {
                rows.push_back(i);
                vals.push_back(lam * a);
            }
            const double cost = uni(0, 1) ? lam * p.cost[j] : p.cost[j] * lam + uni(-3, 3);
            double lo, up;
            col_bounds(integer, lo, up, true);
            const int k = p.add_column(cost, lo, up, rows, vals, "k" + std::to_string(c),
                                       integer ? lp::var_kind::integer : lp::var_kind::continuous);
            // x_j's bound in one direction infinite now and then (continuous), or with infinite_integer
            if (!integer && uni(0, 2) == 0) {
                if (uni(0, 1))
                    p.col_upper[j] = lp::inf;
                else
                    p.col_lower[j] = -lp::inf;
            }
            // (the last copy: a later one could copy the row below, which must hold x_j and x_k alone)
            if (integer && infinite_integer && c == copies - 1) {
                // a x_j + lam a x_k <= U (or >= L): x_j <= (U - lam a x_k) / a, bounded with x_k's bounds.
                const bool upper = uni(0, 1) == 1;
                const double a = uni(1, 3);
                const double xk = uni(static_cast<int>(lo), static_cast<int>(up));
                const double xj = upper ? std::max(p.col_lower[j], -2.0) + uni(0, 2) : std::min(p.col_upper[j], 2.0) - uni(0, 2);
                const double act = a * xj + lam * a * xk;
                const int cols[] = {j, k};
                const double vs[] = {a, lam * a};
                const double ext = lam > 0 ? (upper ? lo : up) : (upper ? up : lo); // x_k's value that lets x_j go furthest
                if (upper) {
                    const double U = act + uni(0, 3);
                    p.add_row(-lp::inf, U, cols, vs);
                    p.col_upper[j] = lp::inf;
                    box.resize(p.num_cols(), {0, 0});
                    box[j] = {0, std::floor((U - lam * a * ext) / a)};
                } else {
                    const double L = act - uni(0, 3);
                    p.add_row(L, lp::inf, cols, vs);
                    p.col_lower[j] = -lp::inf;
                    box.resize(p.num_cols(), {0, 0});
                    box[j] = {std::ceil((L - lam * a * ext) / a), 0};
                }
            }
        }
    } else if (what == "dominated") {
        const int copies = uni(1, 2);
        for (int c = 0; c < copies; ++c) {
            // a continuous dominating column j (a new one, so the base problem's integer columns stay as they are)
            const double s = uni(0, 1) ? 1.0 : -1.0;
            std::vector<int> rows;
            std::vector<double> vj, vk;
            for (int i = 0; i < p.num_rows(); ++i) {
                if (uni(0, 2) == 0) continue;
                const double a = uni(-4, 4);
                const bool le = p.row_upper[i] < lp::inf, ge = p.row_lower[i] > -lp::inf;
                const double d = uni(0, 2) == 0 ? 0.0 : uni(1, 3);
                // s (a_ij - a_ik) <= 0 on <= sides, >= 0 on >= sides
                double b = a;
                if (le && !ge) b = a + s * d;
                if (ge && !le) b = a - s * d;
                rows.push_back(i);
                vj.push_back(a);
                vk.push_back(b);
            }
            const bool k_integer = pure_integer || uni(0, 1) == 0;
            const double cj = uni(-4, 4);
            const double ck = cj + msense * s * uni(0, 2); // s (c_j - c_k) <= 0 as a minimization
            double lo, up;
            col_bounds(k_integer, lo, up, false);
            double jl = uni(-2, 0), ju = jl + uni(0, 4);
            (s > 0 ? ju : jl) = s > 0 ? lp::inf : -lp::inf;
            std::vector<int> rj, rk;
            std::vector<double> wj, wk;
            for (std::size_t t = 0; t < rows.size(); ++t) {
                if (vj[t] != 0) { rj.push_back(rows[t]); wj.push_back(vj[t]); }
                if (vk[t] != 0) { rk.push_back(rows[t]); wk.push_back(vk[t]); }
            }
            p.add_column(cj, jl, ju, rj, wj, "dj" + std::to_string(c), lp::var_kind::continuous);
            p.add_column(ck, lo, up, rk, wk, "dk" + std::to_string(c), k_integer ? lp::var_kind::integer : lp::var_kind::continuous);
        }
    } else if (what == "implied") {
        std::vector<int> ints;
        for (int j = 0; j < n0; ++j)
            if (p.col_kind[j] == lp::var_kind::integer) ints.push_back(j);
        const double scales[] = {1, 2, 0.5, 3, -0.25};
        const double a = scales[uni(0, 4)];
        std::vector<int> cols;
        std::vector<double> vals;
        double act = 0;
        for (int j : ints)
            if (uni(0, 1)) {
                const double m = uni(-3, 3);
                if (m == 0) continue;
                cols.push_back(j);
                vals.push_back(a * m);
                act += m * std::max(p.col_lower[j], 0.0);
            }
        const double b = std::round(act) + uni(-1, 1);
        const double ylo = uni(-3, 0) - (uni(0, 1) ? 0.5 : 0.0), yup = ylo + uni(0, 6) + (uni(0, 1) ? 0.25 : 0.0);
        const int y = p.add_column(uni(-3, 3), ylo, yup, {}, {}, "y_implied", lp::var_kind::continuous);
        cols.push_back(y);
        vals.push_back(a);
        // now and then a non-integral ratio or right-hand side: not implied integer
        const bool spoil = uni(0, 3) == 0;
        p.add_row(a * b + (spoil ? 0.5 * a : 0.0), a * b + (spoil ? 0.5 * a : 0.0), cols, vals);
    }
    return p;
}

struct column_variant {
    const char* name;
    mip::presolve_settings settings;
    const char* planted;
};
const column_variant column_variants[] = {
    {"parallel", only(false, false, false, true, false, false), "parallel"},
    {"parallel+all", only(true, true, true, true, true, true), "parallel"},
    {"dominated", only(false, false, false, false, true, false), "dominated"},
    {"dominated+all", only(true, true, true, true, true, true), "dominated"},
    {"implied", only(false, false, false, false, false, true), "implied"},
    {"implied+all", only(true, true, true, true, true, true), "implied"},
};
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
            o.presolve_parallel = v.settings.parallel;
            o.presolve_dominated = v.settings.dominated;
            o.presolve_implied_integers = v.settings.implied_integers;
            mip::branch_and_cut<> bc(p, o);
            const termination t = bc.solve();
            if (bc.statistics().presolved) ++presolved;
            check_like_brute_force(bc, t, p, orig);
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

TEST_SUITE("mip.presolve.columns") {

/// Does the reduced problem have an integer column with an infinite bound (brute force cannot enumerate it)?
static bool unbounded_integer(const lp::lp_problem& r) {
    for (int j = 0; j < r.num_cols(); ++j)
        if (r.col_kind[j] == lp::var_kind::integer && !(std::isfinite(r.col_lower[j]) && std::isfinite(r.col_upper[j])))
            return true;
    return false;
}

TEST_CASE("mip presolve column reductions (parallel, dominated, implied integers) keep the optimum of planted MIPs") {
    for (const column_variant& v : column_variants) {
        const std::string name = v.name;
        CAPTURE(name);
        for (const bool pure : {true, false})
            for (const bool inf_int : {false, true}) {
                if (inf_int && std::string(v.planted) != "parallel") continue;
                CAPTURE(pure);
                CAPTURE(inf_int);
                std::mt19937 rng(pure ? 777 : 778);
                mip::presolve_counts total;
                int compared = 0, unbounded = 0, by_search = 0, integral_checked = 0;
                for (int trial = 0; trial < (pure ? 700 : 300); ++trial) {
                    std::vector<std::pair<double, double>> box;
                    const lp::lp_problem p = planted_mip(rng, pure, v.planted, inf_int, box);
                    box.resize(p.num_cols(), {0, 0});
                    CAPTURE(trial);
                    CAPTURE(describe(p));
                    const brute_result orig = brute_force(p, &box);
                    if (orig.unbounded) {
                        ++unbounded;
                        continue;
                    }
                    mip::mip_presolver pre(p, integer_mask(p), v.settings);
                    const mip::presolve_status st = pre.run();
                    const auto& c = pre.counts();
                    total.parallel_merged += c.parallel_merged;
                    total.parallel_fixed += c.parallel_fixed;
                    total.dominated_fixed += c.dominated_fixed;
                    total.implied_integers += c.implied_integers;
                    if (st == mip::presolve_status::infeasible) {
                        REQUIRE_FALSE(orig.feasible);
                        continue;
                    }
                    const lp::lp_problem& r = pre.reduced();
                    REQUIRE(pre.implied_integer().size() == static_cast<std::size_t>(r.num_cols()));
                    ++compared;
                    if (r.num_cols() == 0) {
                        const std::vector<double> x = pre.postsolve({});
                        REQUIRE(orig.feasible == mip::satisfies_problem(p, integer_mask(p), x, 1e-7, 1e-9));
                        if (orig.feasible) CHECK(mip::objective_at(p, x) == doctest::Approx(orig.best).epsilon(1e-7));
                        continue;
                    }
                    if (unbounded_integer(r)) { // the reduced problem by the search (presolve off), the original by brute force
                        ++by_search;
                        mip::mip_options o;
                        o.presolve = false;
                        mip::branch_and_cut<> bc(r, o);
                        const termination t = bc.solve();
                        if (!orig.feasible) {
                            CHECK(t == termination::infeasible);
                            continue;
                        }
                        REQUIRE(t == termination::optimal);
                        const std::vector<double> x = pre.postsolve(bc.solution());
                        CHECK(mip::satisfies_problem(p, integer_mask(p), x, 1e-6, 1e-6));
                        CHECK(mip::objective_at(p, x) == doctest::Approx(orig.best).epsilon(1e-6));
                        continue;
                    }
                    // Every feasible point of the reduced problem (with continuous columns: the LP optimum for each
                    // integer assignment) maps back to a feasible point of the original with the same objective, and
                    // the optima agree; flagged implied integers are integral at each.
                    const auto& implied = pre.implied_integer();
                    const brute_result red = brute_force(r, nullptr, [&](const std::vector<double>& xr) {
                        const std::vector<double> x = pre.postsolve(xr);
                        // (1e-6: the propagation relaxes continuous bounds by 1e-8 relative against round-off)
                        REQUIRE(mip::satisfies_problem(p, integer_mask(p), x, 1e-6, 1e-7));
                        CHECK(mip::objective_at(p, x) == doctest::Approx(mip::objective_at(r, xr)).epsilon(1e-9));
                        for (int j = 0; j < r.num_cols(); ++j)
                            if (implied[j]) {
                                ++integral_checked;
                                CHECK(std::abs(xr[j] - std::round(xr[j])) <= 1e-6);
                            }
                    });
                    REQUIRE_FALSE(red.unbounded);
                    REQUIRE(red.feasible == orig.feasible);
                    if (orig.feasible) CHECK(red.best == doctest::Approx(orig.best).epsilon(1e-6));
                }
                const std::string label = name + (pure ? " pure" : " mixed") + (inf_int ? " (infinite integer bounds)" : "");
                MESSAGE(label << ": "
                               << compared << " compared (" << by_search << " by the search), " << unbounded
                               << " unbounded skipped; merged " << total.parallel_merged << ", parallel fixed "
                               << total.parallel_fixed << ", dominated fixed " << total.dominated_fixed
                               << ", implied integers " << total.implied_integers << " (" << integral_checked
                               << " values checked integral)");
                // The rule under test fired (a test where it never does cannot fail).
                CHECK(compared > (pure ? 300 : 100));
                const std::string planted = v.planted;
                if (planted == "parallel") {
                    if (v.settings.parallel) CHECK(total.parallel_merged > 50);
                    // (with the bound propagation on, the planted rows bound x_j first)
                    if (v.settings.parallel && !v.settings.bounds && (!pure || inf_int)) CHECK(total.parallel_fixed > 5);
                }
                if (planted == "dominated") CHECK(total.dominated_fixed > (v.settings.bounds ? 10 : 100));
                if (planted == "implied") {
                    CHECK(total.implied_integers > 20);
                    CHECK(integral_checked > 100);
                }
            }
    }
}

TEST_CASE("branch-and-cut with every mip presolve reduction matches brute force on planted MIPs") {
    std::mt19937 rng(2468);
    const char* kinds[] = {"parallel", "dominated", "implied"};
    int presolved = 0, column_reductions = 0, solved = 0;
    for (int trial = 0; trial < 300; ++trial) {
        std::vector<std::pair<double, double>> box;
        const std::string what = kinds[trial % 3];
        const lp::lp_problem p = planted_mip(rng, trial % 2 == 0, what, trial % 6 == 0, box);
        box.resize(p.num_cols(), {0, 0});
        CAPTURE(trial);
        CAPTURE(describe(p));
        const brute_result orig = brute_force(p, &box);
        if (orig.unbounded) continue;
        mip::branch_and_cut<> bc(p); // every reduction on by default
        const termination t = bc.solve();
        const auto& st = bc.statistics();
        if (st.presolved) ++presolved;
        column_reductions += st.presolve_parallel_merged + st.presolve_parallel_fixed + st.presolve_dominated_fixed +
                             st.presolve_implied_integers;
        ++solved;
        check_like_brute_force(bc, t, p, orig);
    }
    MESSAGE(solved << " solved, " << presolved << " presolved, " << column_reductions << " column reductions");
    CHECK(presolved > 200);
    CHECK(column_reductions > 30);
}

} // TEST_SUITE
