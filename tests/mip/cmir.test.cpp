// Tests of mip/detail/cmir.hpp against brute force: on random small mixed-integer sets (rows, bounded
// integers, continuous columns with simple and variable upper bounds) every c-MIR cut holds at every integer
// assignment for the best continuous completion (an LP), and cuts off the LP point it came from; a
// hand-made flow cover; and the driver with and without the cuts proving MIPLIB 3 optima.
#include <doctest/doctest.h>

#include <scanplan/io/mps.hpp>
#include <scanplan/lp/simplex.hpp>
#include <scanplan/mip.hpp>
#include <scanplan/mip/detail/cmir.hpp>

#include "../support/known_answers.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

using namespace scanplan;
using mip::cut;

namespace {

/// Multiples of 1/4 in [lo, hi]: exact in floating point.
double quarter(std::mt19937& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo * 4, hi * 4)(rng) / 4.0; }

/// A random small mixed-integer set: integer columns first (binaries and small general domains), then
/// continuous columns in [lo, up], some with a variable upper bound x <= u y (a row x - u y <= 0, y binary
/// or now and then a general integer >= 0) and a few with a variable lower bound x >= l y, and 2 to 4 rows (<=, >=, =, ranged; now and then a flow
/// balance over the continuous columns) whose sides are set around a feasible point, so the set is not empty.
struct mixed_set {
    lp::lp_problem p;
    int ints = 0, conts = 0, variable_bounds = 0;
};

mixed_set make_set(std::mt19937& rng) {
    mixed_set s;
    std::bernoulli_distribution coin(0.5);
    s.ints = std::uniform_int_distribution<int>(2, 5)(rng);
    s.conts = std::uniform_int_distribution<int>(1, 4)(rng);
    std::vector<int> binaries, nonnegative; // candidates for y in x <= u y: binaries, and general integers >= 0
    for (int j = 0; j < s.ints; ++j) {
        double lo = 0, up = 1;
        if (!coin(rng)) {
            lo = std::uniform_int_distribution<int>(-2, 1)(rng);
            up = lo + std::uniform_int_distribution<int>(1, 3)(rng);
            if (lo >= 0) nonnegative.push_back(j);
        } else {
            binaries.push_back(j);
        }
        s.p.add_column(0.0, lo, up, {}, {}, {}, lp::var_kind::integer);
    }
    auto pick_y = [&]() {
        const std::vector<int>& from = !nonnegative.empty() && std::bernoulli_distribution(0.25)(rng) ? nonnegative : binaries;
        return from[std::uniform_int_distribution<int>(0, static_cast<int>(from.size()) - 1)(rng)];
    };
    struct vbound {
        int x, y;
        double coef;
        bool upper;
    };
    std::vector<vbound> vbs;
    for (int k = 0; k < s.conts; ++k) {
        const int j = s.ints + k;
        double lo = coin(rng) ? 0.0 : quarter(rng, -2, 1), up = lo + quarter(rng, 1, 6);
        if (!binaries.empty() && std::bernoulli_distribution(0.6)(rng)) {
            const int y = pick_y();
            lo = 0.0; // x <= u y: x is 0 when y is
            up = std::bernoulli_distribution(0.3)(rng) ? lp::inf : quarter(rng, 1, 8);
            vbs.push_back({j, y, quarter(rng, 1, 8), true});
        }
        if (!binaries.empty() && std::bernoulli_distribution(0.15)(rng)) {
            vbs.push_back({j, pick_y(), quarter(rng, 0, 2), false}); // x >= l y
        }
        s.p.add_column(0.0, lo, up);
    }
    const int n = s.ints + s.conts;
    // A feasible point: integers at random, each continuous column inside its simple and variable bounds.
    std::vector<double> pt(n);
    for (int tries = 0;; ++tries) {
        for (int j = 0; j < s.ints; ++j)
            pt[j] = std::uniform_int_distribution<int>(static_cast<int>(s.p.col_lower[j]), static_cast<int>(s.p.col_upper[j]))(rng);
        bool ok = true;
        for (int j = s.ints; j < n && ok; ++j) {
            double lo = s.p.col_lower[j], up = std::isfinite(s.p.col_upper[j]) ? s.p.col_upper[j] : 10.0;
            for (const vbound& v : vbs) {
                if (v.x != j) continue;
                if (v.upper)
                    up = std::min(up, v.coef * pt[v.y]);
                else
                    lo = std::max(lo, v.coef * pt[v.y]);
            }
            if (lo > up) {
                ok = false;
                break;
            }
            pt[j] = lo + (up - lo) * std::uniform_int_distribution<int>(0, 4)(rng) / 4.0;
        }
        if (ok) break;
        if (tries > 50) { // drop the variable lower bounds: y = 0 always fits then
            std::erase_if(vbs, [](const vbound& v) { return !v.upper; });
            tries = 0;
        }
    }
    for (const vbound& v : vbs) {
        const std::vector<int> cols{v.x, v.y};
        const std::vector<double> vals{1.0, -v.coef};
        if (v.upper)
            s.p.add_row(-lp::inf, 0.0, cols, vals);
        else
            s.p.add_row(0.0, lp::inf, cols, vals);
        ++s.variable_bounds;
    }
    const int m = std::uniform_int_distribution<int>(2, 4)(rng);
    for (int i = 0; i < m; ++i) {
        std::vector<int> cols;
        std::vector<double> vals;
        const bool flow = i == 0 && s.conts >= 2 && std::bernoulli_distribution(0.4)(rng);
        for (int j = 0; j < n; ++j) {
            const bool take = flow ? j >= s.ints || std::bernoulli_distribution(0.3)(rng) : std::bernoulli_distribution(0.6)(rng);
            if (!take) continue;
            double a = flow && j >= s.ints ? (coin(rng) ? 1.0 : -1.0) : quarter(rng, -6, 6);
            if (a == 0.0) a = 1.0;
            if (!flow && std::bernoulli_distribution(0.3)(rng)) a = std::round(a);
            if (a == 0.0) a = -1.0;
            cols.push_back(j);
            vals.push_back(a);
        }
        if (cols.size() < 2) continue;
        double act = 0.0;
        for (std::size_t t = 0; t < cols.size(); ++t) act += vals[t] * pt[cols[t]];
        const int kind = flow ? 2 : std::uniform_int_distribution<int>(0, 3)(rng);
        const double r1 = coin(rng) ? 0.0 : quarter(rng, 0, 3), r2 = quarter(rng, 0, 3);
        if (kind == 0) s.p.add_row(-lp::inf, act + r1, cols, vals);
        if (kind == 1) s.p.add_row(act - r1, lp::inf, cols, vals);
        if (kind == 2) s.p.add_row(act, act, cols, vals);
        if (kind == 3) s.p.add_row(act - r1, act + r2, cols, vals);
    }
    return s;
}

/// The LP optimum of the set's relaxation for a random objective, or (now and then) the midpoint of two;
/// empty when the LP fails.
std::vector<double> relaxation_point(std::mt19937& rng, const lp::lp_problem& p) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto vertex = [&]() -> std::vector<double> {
        lp::lp_problem q = p;
        q.sense = lp::objective_sense::maximize;
        for (double& c : q.cost) c = u(rng);
        lp::simplex_solver s(q);
        if (s.solve() != termination::optimal) return {};
        return s.primal();
    };
    std::vector<double> x = vertex();
    if (x.empty() || std::bernoulli_distribution(0.7)(rng)) return x;
    const std::vector<double> y = vertex();
    if (y.empty()) return x;
    for (std::size_t j = 0; j < x.size(); ++j) x[j] = 0.5 * (x[j] + y[j]);
    return x;
}

/// The brute-force checker: for every assignment of the integer columns (0..ints-1) within their bounds, the
/// largest value of the cut's activity over the continuous columns subject to the rows and bounds (an LP);
/// counts the assignments at which it exceeds the right-hand side by more than 1e-7 max(1, |rhs|).
struct brute_force_result {
    int assignments = 0, feasible = 0, violated = 0;
};

brute_force_result brute_force(const lp::lp_problem& p, int ints, const cut& c) {
    lp::lp_problem q = p;
    q.sense = lp::objective_sense::maximize;
    std::fill(q.cost.begin(), q.cost.end(), 0.0);
    for (std::size_t t = 0; t < c.index.size(); ++t)
        if (c.index[t] >= ints) q.cost[c.index[t]] = c.value[t];
    lp::simplex_solver s(q);
    brute_force_result r;
    std::vector<double> v(ints);
    for (int j = 0; j < ints; ++j) v[j] = p.col_lower[j];
    for (;;) {
        for (int j = 0; j < ints; ++j) s.set_col_bounds(j, v[j], v[j]);
        ++r.assignments;
        const termination t = s.solve();
        if (t == termination::optimal) {
            ++r.feasible;
            double lhs = s.objective();
            for (std::size_t k = 0; k < c.index.size(); ++k)
                if (c.index[k] < ints) lhs += c.value[k] * v[c.index[k]];
            if (lhs > c.upper + 1e-7 * std::max(1.0, std::abs(c.upper))) ++r.violated;
        } else if (t != termination::infeasible) {
            ++r.violated; // unbounded (or a failed LP): the cut's side is not shown to hold
        }
        int j = 0;
        while (j < ints && v[j] >= p.col_upper[j]) {
            v[j] = p.col_lower[j];
            ++j;
        }
        if (j == ints) break;
        v[j] += 1.0;
    }
    return r;
}

struct tally {
    int sets = 0, points = 0, cuts = 0, assignments = 0, feasible = 0;
    mip::detail::cmir_separator::trace trace;
};

/// Separates at random LP points of `count` random sets, checks every cut by brute force and its
/// violation at the point; returns the counts.
tally check_random_sets(unsigned seed, int count) {
    std::mt19937 rng(seed);
    tally tl;
    for (int trial = 0; trial < count; ++trial) {
        const mixed_set s = make_set(rng);
        const int n = s.p.num_cols();
        std::vector<char> is_int(n, 0);
        for (int j = 0; j < s.ints; ++j) is_int[j] = 1;
        const mip::detail::cmir_separator sep(s.p, s.p.col_lower, s.p.col_upper, is_int);
        ++tl.sets;
        for (int k = 0; k < 3; ++k) {
            const std::vector<double> x = relaxation_point(rng, s.p);
            if (x.empty()) continue;
            bool fractional = false;
            for (int j = 0; j < s.ints; ++j) fractional = fractional || std::abs(x[j] - std::round(x[j])) > 1e-6;
            if (!fractional) continue;
            ++tl.points;
            const std::vector<cut> cuts = sep.separate(x, 50, &tl.trace);
            for (const cut& c : cuts) {
                CAPTURE(trial);
                CAPTURE(k);
                ++tl.cuts;
                REQUIRE(c.lower == -lp::inf);
                REQUIRE(std::isfinite(c.upper));
                // As claimed: x is cut off, with efficacy at least the separator's minimum.
                CHECK(c.efficacy(x) >= sep.settings().min_efficacy);
                const brute_force_result r = brute_force(s.p, s.ints, c);
                tl.assignments += r.assignments;
                tl.feasible += r.feasible;
                CHECK(r.violated == 0); // valid at every mixed-integer point
                CHECK(r.feasible > 0);  // the set is not empty (its point was built feasible)
            }
        }
    }
    return tl;
}

} // namespace

TEST_SUITE("mip.cmir") {

TEST_CASE("every c-MIR cut holds at every mixed-integer point of random small sets and cuts off its LP point") {
    const tally tl = check_random_sets(20261223u, 3000);
    MESSAGE("sets ", tl.sets, ", fractional LP points ", tl.points, ", cuts ", tl.cuts, " (from several rows ",
            tl.trace.aggregated, ", with a variable bound ", tl.trace.variable_bound, ", with a row slack ", tl.trace.slack,
            ", with a complementation flipped ", tl.trace.flipped, "), integer assignments checked ", tl.assignments,
            " (feasible: LPs solved to optimality ", tl.feasible, ")");
    // The test exercises every part of the separator, not an empty loop.
    CHECK(tl.cuts > 2000);
    CHECK(tl.trace.aggregated > 100);
    CHECK(tl.trace.variable_bound > 300);
    CHECK(tl.trace.slack > 10);
    CHECK(tl.trace.flipped > 50);
}

TEST_CASE("variable bounds are read off two-column rows") {
    // y0 binary, y1 integer in [0, 3], x2, x3 continuous.
    lp::lp_problem p;
    p.add_column(0.0, 0.0, 1.0, {}, {}, {}, lp::var_kind::integer);
    p.add_column(0.0, 0.0, 3.0, {}, {}, {}, lp::var_kind::integer);
    p.add_column(0.0, 0.0, 10.0);
    p.add_column(0.0, 0.0, lp::inf);
    p.add_row(-lp::inf, 0.0, std::vector<int>{0, 2}, std::vector<double>{-4, 1});  // x2 <= 4 y0
    p.add_row(1.0, 6.0, std::vector<int>{1, 3}, std::vector<double>{1, -2});       // 1 <= y1 - 2 x3 <= 6
    p.add_row(-lp::inf, 5.0, std::vector<int>{2, 3}, std::vector<double>{1, 1});   // two continuous: none
    p.add_row(-lp::inf, 5.0, std::vector<int>{0, 1, 2}, std::vector<double>{1, 1, 1}); // three columns: none
    const std::vector<char> is_int{1, 1, 0, 0};
    const mip::detail::cmir_separator sep(p, p.col_lower, p.col_upper, is_int);
    const auto& vb = sep.bounds();
    REQUIRE(vb.upper[2].size() == 1);
    CHECK(vb.upper[2][0].col == 0);
    CHECK(vb.upper[2][0].coef == doctest::Approx(4));
    CHECK(vb.upper[2][0].constant == doctest::Approx(0));
    CHECK(vb.lower[2].empty());
    // y1 - 2 x3 <= 6: x3 >= (y1 - 6) / 2; y1 - 2 x3 >= 1: x3 <= (y1 - 1) / 2.
    REQUIRE(vb.lower[3].size() == 1);
    REQUIRE(vb.upper[3].size() == 1);
    CHECK(vb.lower[3][0].coef == doctest::Approx(0.5));
    CHECK(vb.lower[3][0].constant == doctest::Approx(-3));
    CHECK(vb.upper[3][0].coef == doctest::Approx(0.5));
    CHECK(vb.upper[3][0].constant == doctest::Approx(-0.5));
}

TEST_CASE("a single-node flow with variable upper bounds gives the flow cover y1 + y2 >= 2") {
    // x1 + x2 = 3, x1 <= 2 y1, x2 <= 2 y2: neither arc alone carries the demand, so both must open.
    // At the LP point y = (0.75, 0.75), x = (1.5, 1.5): the equality's >= side with both variable upper
    // bounds substituted is -2 y1 - 2 y2 <= -3, and its MIR with delta 2 (f0 = 1/2) is -y1 - y2 <= -2.
    lp::lp_problem p;
    p.add_column(1.0, 0.0, 1.0, {}, {}, {}, lp::var_kind::integer);
    p.add_column(1.0, 0.0, 1.0, {}, {}, {}, lp::var_kind::integer);
    p.add_column(0.0, 0.0, 5.0);
    p.add_column(0.0, 0.0, 5.0);
    p.add_row(3.0, 3.0, std::vector<int>{2, 3}, std::vector<double>{1, 1});
    p.add_row(-lp::inf, 0.0, std::vector<int>{2, 0}, std::vector<double>{1, -2});
    p.add_row(-lp::inf, 0.0, std::vector<int>{3, 1}, std::vector<double>{1, -2});
    const std::vector<char> is_int{1, 1, 0, 0};
    const mip::detail::cmir_separator sep(p, p.col_lower, p.col_upper, is_int);
    const std::vector<double> x{0.75, 0.75, 1.5, 1.5};
    const std::vector<cut> cuts = sep.separate(x, 10);
    bool found = false;
    for (const cut& c : cuts) {
        CHECK(brute_force(p, 2, c).violated == 0);
        if (c.index == std::vector<int>{0, 1} && c.value[0] < 0 && c.value[0] == doctest::Approx(c.value[1])) {
            CHECK(c.upper / -c.value[0] == doctest::Approx(-2.0).epsilon(1e-6)); // y1 + y2 >= 2
            found = true;
        }
    }
    CHECK(found);
}

TEST_CASE("with and without c-MIR cuts the driver proves the known MIPLIB 3 optima") {
    const auto optima = test::known_optima("miplib3/");
    for (const std::string file : {"miplib3/p0033.mps.gz", "miplib3/lseu.mps.gz", "miplib3/mod008.mps.gz",
                                   "miplib3/egout.mps.gz", "miplib3/flugpl.mps.gz", "miplib3/gt2.mps.gz",
                                   "miplib3/khb05250.mps.gz", "miplib3/vpm1.mps.gz"}) {
        CAPTURE(file);
        const lp::lp_problem p = io::read_mps(test::data_path(file));
        double root_off = 0.0, root_on = 0.0;
        for (const bool cmir : {false, true}) {
            mip::mip_options o;
            o.cmir_cuts = cmir;
            mip::branch_and_cut<> bc(p, o);
            REQUIRE(bc.solve() == termination::optimal);
            const double scale = std::max(1.0, std::abs(optima.at(file)));
            CHECK(std::abs(bc.objective() - optima.at(file)) <= std::max(1e-6 * scale, test::known_units("miplib3/").at(file)));
            CHECK(bc.bound() == doctest::Approx(bc.objective()));
            const auto& st = bc.statistics();
            CHECK((st.cmir > 0) == cmir); // mixed-integer rows: the cuts are found
            CHECK(st.cmir_tree <= st.cmir);
            (cmir ? root_on : root_off) = st.root_bound;
        }
        MESSAGE("root bound without c-MIR cuts ", root_off, ", with ", root_on);
    }
}

} // TEST_SUITE

namespace {

/// The driver with c-MIR cuts (the default) proves the known optimum of `file`.
void check_with_cmir(const std::string& file) {
    const auto optima = test::known_optima("miplib3/");
    const lp::lp_problem p = io::read_mps(test::data_path(file));
    mip::branch_and_cut<> bc(p);
    REQUIRE(bc.solve() == termination::optimal);
    const double scale = std::max(1.0, std::abs(optima.at(file)));
    CHECK(std::abs(bc.objective() - optima.at(file)) <= std::max(1e-6 * scale, test::known_units("miplib3/").at(file)));
    CHECK(bc.bound() == doctest::Approx(bc.objective()));
    CHECK(bc.statistics().cmir > 0);
    MESSAGE(file, ": root bound ", bc.statistics().root_bound, ", c-MIR cuts ", bc.statistics().cmir, ", nodes ",
            bc.statistics().nodes, ", ", bc.statistics().seconds, " s");
}

} // namespace

// Without c-MIR cuts the driver does not prove these within minutes (bench/mip), with them in seconds.
TEST_SUITE("mip.cmir") {
TEST_CASE("with c-MIR cuts the driver proves MIPLIB 3 pp08a") { check_with_cmir("miplib3/pp08a.mps.gz"); }
TEST_CASE("with c-MIR cuts the driver proves MIPLIB 3 gesa2") { check_with_cmir("miplib3/gesa2.mps.gz"); }
} // TEST_SUITE

// fixnet6 takes minutes even with the cuts (181 s here, 55 000 nodes): long only.
TEST_SUITE("long") {
TEST_CASE("mip.cmir: with c-MIR cuts the driver proves MIPLIB 3 fixnet6") { check_with_cmir("miplib3/fixnet6.mps.gz"); }
} // TEST_SUITE
