// Tests of mip/detail/zero_half.hpp: on random small integer, binary and set-cover models every zero-half cut
// holds at every feasible integer point (enumerated) and is violated by the LP point it was separated at;
// the odd cycle of a set cover gives its known cut; branch-and-cut with the family matches brute force.
#include <doctest/doctest.h>

#include "../support/brute_force_mip.hpp"
#include "../support/integer_mask.hpp"

#include <scanplan/lp/simplex.hpp>
#include <scanplan/mip/branch_and_cut.hpp>
#include <scanplan/mip/detail/zero_half.hpp>
#include <scanplan/mip/solution_check.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

using namespace scanplan;

namespace {

using test_support::feasible_points;
using test_support::integer_mask;

int uniform(std::mt19937& rng, int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); }

/// Random rows over integer columns (binaries, now and then one in [-1, 2] or [0, 3]) with small integer
/// coefficients of both signs (sometimes halves, which the separator must scale), every kind of row,
/// and now and then a continuous column (rows holding it cannot be used).
lp::lp_problem random_integer_problem(std::mt19937& rng) {
    lp::lp_problem p;
    const int n = uniform(rng, 2, 6), m = uniform(rng, 1, 6);
    for (int j = 0; j < n; ++j) {
        const int kind = uniform(rng, 0, 5);
        const double lo = kind == 4 ? -1 : 0, up = kind == 4 ? 2 : kind == 5 ? 3 : 1;
        p.add_column(uniform(rng, -5, 5), lo, up, {}, {}, "x" + std::to_string(j), lp::var_kind::integer);
    }
    if (uniform(rng, 0, 4) == 0) p.add_column(uniform(rng, -3, 3), 0, 1.5, {}, {}, "c");
    const bool halves = uniform(rng, 0, 3) == 0;
    for (int i = 0; i < m; ++i) {
        std::vector<int> cols;
        std::vector<double> vals;
        for (int j = 0; j < p.num_cols(); ++j)
            if (uniform(rng, 0, 2) != 0) {
                cols.push_back(j);
                vals.push_back(uniform(rng, 1, 4) * (uniform(rng, 0, 3) == 0 ? -1.0 : 1.0) * (halves ? 0.5 : 1.0));
            }
        if (cols.empty()) continue;
        double pos = 0;
        for (double v : vals) pos += std::max(v, 0.0);
        const double b = uniform(rng, 0, static_cast<int>(2 * pos)) * 0.5; // sometimes fractional
        switch (uniform(rng, 0, 3)) {
        case 0:
        case 1: p.add_row(-lp::inf, b, cols, vals); break;
        case 2: p.add_row(b, lp::inf, cols, vals); break;
        default: p.add_row(b, b + uniform(rng, 0, 2), cols, vals); break;
        }
    }
    return p;
}

/// A set cover over binaries: each row  sum_{j in S} x_j >= 1  over a random subset S of 2 or 3 columns,
/// sometimes with a coefficient 2 or a right-hand side 2 (a multi-cover row).
lp::lp_problem random_set_cover(std::mt19937& rng) {
    lp::lp_problem p;
    const int n = uniform(rng, 3, 8), m = uniform(rng, 3, 9);
    for (int j = 0; j < n; ++j) p.add_column(uniform(rng, 1, 3), 0, 1, {}, {}, "x" + std::to_string(j), lp::var_kind::integer);
    for (int i = 0; i < m; ++i) {
        std::vector<int> cols;
        const int size = uniform(rng, 2, 3);
        while (static_cast<int>(cols.size()) < size) {
            const int j = uniform(rng, 0, n - 1);
            if (std::find(cols.begin(), cols.end(), j) == cols.end()) cols.push_back(j);
        }
        std::vector<double> vals(cols.size(), 1.0);
        if (uniform(rng, 0, 5) == 0) vals[0] = 2.0;
        p.add_row(uniform(rng, 0, 5) == 0 ? 2.0 : 1.0, lp::inf, cols, vals);
    }
    return p;
}

/// The LP optimum of p under a random objective with costs in [lowest_cost, 6] (empty when the LP is not
/// solved to optimality).
std::vector<double> lp_point(lp::lp_problem p, std::mt19937& rng, int lowest_cost) {
    for (double& c : p.cost) c = uniform(rng, lowest_cost, 6);
    lp::simplex_solver s(p, {});
    if (s.solve() != termination::optimal) return {};
    return s.primal();
}

struct check_counts {
    int points = 0;       ///< LP points separated at
    int cuts = 0;         ///< cuts returned
    std::int64_t checked = 0; ///< cut-point pairs checked
};

/// Separates at x and checks every cut against every feasible point and against x.
void check_cuts_at(const mip::detail::zero_half_separator& sep, const std::vector<double>& x,
                   const std::vector<std::vector<double>>& points, check_counts& counts) {
    ++counts.points;
    const mip::detail::zero_half_settings settings{};
    for (const mip::cut& c : sep.separate(x, 100)) {
        ++counts.cuts;
        REQUIRE(c.index.size() == c.value.size());
        for (double v : c.value) CHECK(v == std::round(v)); // integer coefficients
        CHECK(c.upper == std::round(c.upper));
        CHECK(c.violation(x) > settings.min_violation); // violated by the point given
        counts.checked += static_cast<std::int64_t>(points.size());
        test_support::require_holds_at_every_point(c, points);
    }
}

} // namespace

TEST_SUITE("mip.zero_half") {

TEST_CASE("every zero-half cut holds at every feasible point and is violated at its LP point: random integer models") {
    std::mt19937 rng(515);
    check_counts counts, at_lp;
    int problems = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const lp::lp_problem p = random_integer_problem(rng);
        CAPTURE(trial);
        const auto is_int = integer_mask(p);
        const mip::detail::zero_half_separator sep(p, p.col_lower, p.col_upper, is_int);
        if (sep.empty()) continue;
        ++problems;
        const auto points = feasible_points(p, 0.25);
        for (int k = 0; k < 3; ++k) {
            const std::vector<double> x = lp_point(p, rng, -6);
            if (!x.empty()) check_cuts_at(sep, x, points, at_lp);
        }
        // A random point of the box (not LP-feasible in general): the cuts must still be valid.
        std::vector<double> y(p.num_cols());
        for (int j = 0; j < p.num_cols(); ++j)
            y[j] = std::uniform_real_distribution<double>(p.col_lower[j], p.col_upper[j])(rng);
        check_cuts_at(sep, y, points, counts);
    }
    MESSAGE(at_lp.cuts << " cuts at " << at_lp.points << " LP points and " << counts.cuts << " at " << counts.points
                       << " random points of " << problems << " problems, " << at_lp.checked + counts.checked
                       << " cut-point checks");
    CHECK(problems > 2000);
    CHECK(at_lp.cuts > 300);
    CHECK(counts.cuts > 300);
}

TEST_CASE("every zero-half cut holds at every feasible point and is violated at its LP point: random set covers") {
    std::mt19937 rng(8080);
    check_counts counts, at_lp;
    for (int trial = 0; trial < 2000; ++trial) {
        const lp::lp_problem p = random_set_cover(rng);
        CAPTURE(trial);
        const mip::detail::zero_half_separator sep(p, p.col_lower, p.col_upper, integer_mask(p));
        REQUIRE(!sep.empty());
        const auto points = feasible_points(p, 0.25);
        const std::vector<double> x = lp_point(p, rng, 1); // a covering LP: positive costs
        if (!x.empty()) check_cuts_at(sep, x, points, at_lp);
        std::vector<double> y(p.num_cols());
        for (double& v : y) v = std::uniform_real_distribution<double>(0, 1)(rng);
        check_cuts_at(sep, y, points, counts);
    }
    MESSAGE(at_lp.cuts << " cuts at " << at_lp.points << " LP points and " << counts.cuts << " at " << counts.points
                       << " random points, " << at_lp.checked + counts.checked << " cut-point checks");
    CHECK(at_lp.cuts > 200);
    CHECK(counts.cuts > 300);
}

TEST_CASE("rounds of cuts from the model's rows and the earlier cuts (higher rank) hold at every feasible point") {
    // The LP of each round holds the earlier rounds' cuts, and they are extra rows of the separation
    // (as the cut loop passes the LP's cut rows), so later cuts can be of rank 2 and more.
    std::mt19937 rng(4242);
    int later_cuts = 0;
    for (int trial = 0; trial < 1200; ++trial) {
        lp::lp_problem p = trial % 2 == 0 ? random_set_cover(rng) : random_integer_problem(rng);
        CAPTURE(trial);
        const auto is_int = integer_mask(p);
        const mip::detail::zero_half_separator sep(p, p.col_lower, p.col_upper, is_int);
        const auto points = feasible_points(p, 0.25);
        for (double& c : p.cost) c = uniform(rng, trial % 2 == 0 ? 1 : -6, 6);
        std::vector<mip::detail::zero_half_row> extra;
        for (int round = 0; round < 6; ++round) {
            lp::simplex_solver lp(p, {});
            if (lp.solve() != termination::optimal) break;
            const std::vector<double> x = lp.primal();
            const auto cuts = sep.separate(x, 20, extra);
            if (cuts.empty()) break;
            for (const mip::cut& c : cuts) {
                CHECK(c.violation(x) > mip::detail::zero_half_settings{}.min_violation);
                for (const auto& y : points) REQUIRE(c.activity(y) <= c.upper + 1e-9);
                if (round > 0) ++later_cuts;
                sep.append_rows_of(c, extra);
                p.add_row(c.lower, c.upper, c.index, c.value);
            }
        }
    }
    MESSAGE(later_cuts << " cuts after the first round");
    CHECK(later_cuts > 150);
}

TEST_CASE("the odd cycle of a set cover: x1 + x2 >= 1, x2 + x3 >= 1, x1 + x3 >= 1 give x1 + x2 + x3 >= 2") {
    lp::lp_problem p;
    for (const char* name : {"x1", "x2", "x3"}) p.add_column(1, 0, 1, {}, {}, name, lp::var_kind::integer);
    const double ones[] = {1, 1};
    const int a[] = {0, 1}, b[] = {1, 2}, c[] = {0, 2};
    p.add_row(1, lp::inf, a, ones);
    p.add_row(1, lp::inf, b, ones);
    p.add_row(1, lp::inf, c, ones);
    const mip::detail::zero_half_separator sep(p, p.col_lower, p.col_upper, integer_mask(p));
    CHECK(sep.rows().size() == 3);
    const std::vector<double> half{0.5, 0.5, 0.5};
    const auto cuts = sep.separate(half, 10);
    REQUIRE(cuts.size() == 1);
    CHECK(cuts[0].index == std::vector<int>{0, 1, 2});
    CHECK(cuts[0].value == std::vector<double>{-1, -1, -1});
    CHECK(cuts[0].upper == -2);
    CHECK(cuts[0].violation(half) == doctest::Approx(0.5));
    // At an integer point nothing is violated, so nothing is returned.
    CHECK(sep.separate(std::vector<double>{1, 1, 0}, 10).empty());
}

TEST_CASE("rows with halves are scaled to integers: the five-cycle of packing rows gives sum x <= 2") {
    // x_i + x_{i+1} <= 1 around a 5-cycle, written with halves: 0.5 x_i + 0.5 x_{i+1} <= 0.5. At x = 1/2 the
    // zero-half cut of all five rows is  sum x_i <= 2  (violated by 1/2).
    lp::lp_problem p;
    for (int j = 0; j < 5; ++j) p.add_column(-1, 0, 1, {}, {}, "x" + std::to_string(j), lp::var_kind::integer);
    const double halves[] = {0.5, 0.5};
    for (int j = 0; j < 5; ++j) {
        int cols[] = {j, (j + 1) % 5};
        if (cols[0] > cols[1]) std::swap(cols[0], cols[1]);
        p.add_row(-lp::inf, 0.5, cols, halves);
    }
    const mip::detail::zero_half_separator sep(p, p.col_lower, p.col_upper, integer_mask(p));
    REQUIRE(sep.rows().size() == 5);
    for (const auto& r : sep.rows()) CHECK(r.coef == std::vector<std::int64_t>{1, 1});
    const std::vector<double> half(5, 0.5);
    const auto cuts = sep.separate(half, 10);
    REQUIRE(!cuts.empty());
    CHECK(cuts[0].index == std::vector<int>{0, 1, 2, 3, 4});
    CHECK(cuts[0].upper == 2);
    CHECK(cuts[0].violation(half) == doctest::Approx(0.5));
}

TEST_CASE("rows with a continuous column are not zero-half rows") {
    lp::lp_problem p;
    p.add_column(0, 0, 1, {}, {}, "x", lp::var_kind::integer);
    p.add_column(0, 0, 1, {}, {}, "c");
    const int cols[] = {0, 1};
    const double vals[] = {1, 1};
    p.add_row(-lp::inf, 1, cols, vals);
    const mip::detail::zero_half_separator sep(p, p.col_lower, p.col_upper, integer_mask(p));
    CHECK(sep.empty());
}

TEST_CASE("branch-and-cut with zero-half cuts matches brute force on random set covers and integer models") {
    std::mt19937 rng(99);
    std::int64_t cuts = 0;
    for (int trial = 0; trial < 600; ++trial) {
        const lp::lp_problem p = trial % 2 == 0 ? random_set_cover(rng) : random_integer_problem(rng);
        CAPTURE(trial);
        if (!test_support::all_columns_integer(p)) continue; // the enumeration is exact for integer columns only
        mip::mip_options o;
        o.presolve = trial % 4 < 2;
        o.zero_half_cuts = true;
        o.zero_half_pool_rows = trial % 3 != 2; // cuts of higher rank too
        o.zero_half_tree_cuts = trial % 5 < 3 ? 100 : 0;
        o.gomory_cuts = trial % 3 == 0;
        cuts += test_support::check_branch_and_cut_by_enumeration(p, o).zero_half;
    }
    MESSAGE(cuts << " zero-half cuts");
    CHECK(cuts > 50);
}

} // TEST_SUITE
