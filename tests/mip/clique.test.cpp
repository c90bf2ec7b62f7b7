// Tests of mip/detail/clique.hpp: every row clique holds at every integer point of random binary problems
// (enumerated), separation finds the triangle cut, and branch-and-cut with clique cuts matches brute force.
#include <doctest/doctest.h>

#include "../support/brute_force_mip.hpp"
#include "../support/integer_mask.hpp"

#include <scanplan/mip/branch_and_cut.hpp>
#include <scanplan/mip/detail/clique.hpp>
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

/// Random rows over binaries (and one bounded integer or continuous column now and then), with
/// coefficients of both signs, so that the rows imply conflicts between literals and their complements.
lp::lp_problem random_binary_problem(std::mt19937& rng) {
    auto uni = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
    lp::lp_problem p;
    const int nb = uni(2, 7), m = uni(1, 5);
    for (int j = 0; j < nb; ++j) p.add_column(uni(-5, 5), 0, 1, {}, {}, "b" + std::to_string(j), lp::var_kind::integer);
    const int extra = uni(0, 2); // 0: none, 1: general integer in [0, 2], 2: continuous in [0, 1.5]
    if (extra == 1) p.add_column(uni(-3, 3), 0, 2, {}, {}, "g", lp::var_kind::integer);
    if (extra == 2) p.add_column(uni(-3, 3), 0, 1.5, {}, {}, "c");
    const int n = p.num_cols();
    for (int i = 0; i < m; ++i) {
        std::vector<int> cols;
        std::vector<double> vals;
        for (int j = 0; j < n; ++j)
            if (uni(0, 2) != 0) {
                cols.push_back(j);
                vals.push_back(uni(1, 6) * (uni(0, 3) == 0 ? -1.0 : 1.0));
            }
        if (cols.empty()) continue;
        double pos = 0;
        for (double v : vals) pos += std::max(v, 0.0);
        const double b = uni(0, static_cast<int>(pos));
        const int kind = uni(0, 3);
        if (kind <= 1)
            p.add_row(-lp::inf, b, cols, vals);
        else if (kind == 2)
            p.add_row(b, lp::inf, cols, vals);
        else
            p.add_row(b, b + uni(0, 2), cols, vals);
    }
    return p;
}

double literal_value(int lit, const std::vector<double>& x) { return (lit & 1) ? 1.0 - x[lit >> 1] : x[lit >> 1]; }

} // namespace

TEST_SUITE("mip.clique") {

TEST_CASE("every row clique holds at every feasible point of random binary problems") {
    std::mt19937 rng(2024);
    int cliques = 0, with_complement = 0, problems_with_points = 0;
    for (int trial = 0; trial < 1500; ++trial) {
        const lp::lp_problem p = random_binary_problem(rng);
        CAPTURE(trial);
        const auto is_int = integer_mask(p);
        const mip::detail::clique_separator sep(p, p.col_lower, p.col_upper, is_int);
        const auto points = feasible_points(p, 0.5);
        if (!points.empty()) ++problems_with_points;
        for (const auto& c : sep.cliques()) {
            ++cliques;
            bool comp = false;
            for (int lit : c) comp = comp || (lit & 1);
            if (comp) ++with_complement;
            for (const auto& x : points) {
                double s = 0;
                for (int lit : c) s += literal_value(lit, x);
                REQUIRE(s <= 1.0 + 1e-9);
            }
        }
        // Every cut the separator returns at a random fractional point is valid too.
        std::vector<double> y(p.num_cols());
        for (int j = 0; j < p.num_cols(); ++j) y[j] = std::uniform_real_distribution<double>(0, p.col_upper[j])(rng);
        for (const auto& cut : sep.separate(y, 50))
            test_support::require_holds_at_every_point(cut, points);
    }
    MESSAGE(cliques << " row cliques (" << with_complement << " with complemented literals) on " << problems_with_points
                    << " problems with feasible points");
    CHECK(cliques > 500);
    CHECK(with_complement > 100);
    CHECK(problems_with_points > 500);
}

TEST_CASE("separated cliques are valid, maximal, and at least as violated as the best clique by brute force") {
    // Random binary problems at random points with some values at exactly 0 or 1 (so that lifting adds literals):
    // every cut holds at every feasible point, its literals are a maximal clique of the conflict graph, and the
    // most violated cut is at least as violated as the heaviest clique through a fractional literal (enumerated).
    std::mt19937 rng(4242);
    int separated = 0, lifted = 0, compared = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const lp::lp_problem p = random_binary_problem(rng);
        CAPTURE(trial);
        const auto is_int = integer_mask(p);
        const mip::detail::clique_separator sep(p, p.col_lower, p.col_upper, is_int);
        if (sep.empty()) continue;
        const int n = p.num_cols();
        std::vector<double> y(n);
        for (int j = 0; j < n; ++j) {
            const int kind = std::uniform_int_distribution<int>(0, 3)(rng);
            y[j] = kind == 0 ? p.col_lower[j] : kind == 1 ? p.col_upper[j]
                                                          : std::uniform_real_distribution<double>(0, p.col_upper[j])(rng);
        }
        const auto points = feasible_points(p, 0.5);
        const auto cuts = sep.separate(y, 1000);
        std::vector<int> binaries;
        for (int j = 0; j < n; ++j)
            if (is_int[j] && p.col_lower[j] == 0 && p.col_upper[j] == 1) binaries.push_back(j);
        double most_violated = 0.0;
        for (const auto& c : cuts) {
            ++separated;
            test_support::require_holds_at_every_point(c, points);
            most_violated = std::max(most_violated, c.violation(y));
            std::vector<int> lits;
            for (std::size_t k = 0; k < c.index.size(); ++k) lits.push_back(2 * c.index[k] + (c.value[k] < 0 ? 1 : 0));
            double at_y = 0.0;
            for (int lit : lits) at_y += literal_value(lit, y);
            if (std::any_of(lits.begin(), lits.end(), [&](int lit) { return literal_value(lit, y) == 0.0; })) ++lifted;
            CHECK(at_y > 1.0);
            for (int a = 0; a < static_cast<int>(lits.size()); ++a)
                for (int b = a + 1; b < static_cast<int>(lits.size()); ++b) REQUIRE(sep.adjacent(lits[a], lits[b]));
            for (int j : binaries)
                for (int lit : {2 * j, 2 * j + 1}) {
                    if (std::find(lits.begin(), lits.end(), lit) != lits.end()) continue;
                    bool all = true;
                    for (int u : lits) all = all && u != (lit ^ 1) && sep.adjacent(u, lit);
                    CHECK_FALSE(all); // maximal: no literal outside conflicts with every member
                }
        }
        // Brute force over subsets of the literals of the binaries: the heaviest clique holding a fractional one.
        std::vector<int> all_lits;
        for (int j : binaries) {
            all_lits.push_back(2 * j);
            all_lits.push_back(2 * j + 1);
        }
        const int L = static_cast<int>(all_lits.size());
        double best = 0.0;
        for (std::uint32_t m = 1; m < (std::uint32_t{1} << L); ++m) {
            std::vector<int> s;
            for (int a = 0; a < L; ++a)
                if (m >> a & 1) s.push_back(all_lits[a]);
            bool clique = s.size() >= 2, fractional = false;
            double w = 0.0;
            for (std::size_t a = 0; a < s.size() && clique; ++a) {
                const double v = literal_value(s[a], y);
                fractional = fractional || (v > 1e-6 && v < 1 - 1e-6);
                w += v;
                for (std::size_t b = a + 1; b < s.size() && clique; ++b) clique = sep.adjacent(s[a], s[b]);
            }
            if (clique && fractional) best = std::max(best, w - 1.0);
        }
        if (best > 1e-4) {
            ++compared;
            CHECK(most_violated >= best - 1e-9);
        }
    }
    MESSAGE(separated << " cuts, " << lifted << " lifted with a literal at 0, " << compared << " compared with brute force");
    CHECK(separated > 300);
    CHECK(lifted > 50);
    CHECK(compared > 100);
}

TEST_CASE("heaviest_clique finds a clique of maximum weight on random graphs (brute force)") {
    std::mt19937 rng(99);
    for (int trial = 0; trial < 400; ++trial) {
        CAPTURE(trial);
        const int k = std::uniform_int_distribution<int>(1, 14)(rng);
        const double density = std::uniform_real_distribution<double>(0.2, 0.95)(rng);
        std::vector<std::uint64_t> adj(k, 0);
        std::vector<double> w(k);
        for (int a = 0; a < k; ++a) {
            w[a] = std::uniform_int_distribution<int>(0, 3)(rng) == 0 ? 0.0 : std::uniform_real_distribution<double>(0, 1)(rng);
            for (int b = a + 1; b < k; ++b)
                if (std::uniform_real_distribution<double>(0, 1)(rng) < density) {
                    adj[a] |= std::uint64_t{1} << b;
                    adj[b] |= std::uint64_t{1} << a;
                }
        }
        double best = 0.0;
        for (std::uint64_t m = 1; m < (std::uint64_t{1} << k); ++m) {
            bool clique = true;
            double t = 0.0;
            for (int a = 0; a < k && clique; ++a)
                if (m >> a & 1) {
                    t += w[a];
                    clique = (adj[a] | (std::uint64_t{1} << a) | ~m) == ~std::uint64_t{0};
                }
            if (clique) best = std::max(best, t);
        }
        const std::uint64_t got = mip::detail::heaviest_clique(adj, w, 1 << 30);
        double t = 0.0;
        for (int a = 0; a < k; ++a)
            if (got >> a & 1) {
                t += w[a];
                REQUIRE((adj[a] | (std::uint64_t{1} << a) | ~got) == ~std::uint64_t{0}); // a clique
            }
        CHECK(t == doctest::Approx(best));
    }
}

TEST_CASE("clique separation joins three pairwise conflicts into one cut") {
    // x + y <= 1, y + z <= 1, x + z <= 1 hold at (1/2, 1/2, 1/2); x + y + z <= 1 cuts it off.
    lp::lp_problem p;
    for (const char* name : {"x", "y", "z"}) p.add_column(-1, 0, 1, {}, {}, name, lp::var_kind::integer);
    const double ones[] = {1, 1};
    const int xy[] = {0, 1}, yz[] = {1, 2}, xz[] = {0, 2};
    p.add_row(-lp::inf, 1, xy, ones);
    p.add_row(-lp::inf, 1, yz, ones);
    p.add_row(-lp::inf, 1, xz, ones);
    const auto is_int = integer_mask(p);
    const mip::detail::clique_separator sep(p, p.col_lower, p.col_upper, is_int);
    CHECK(sep.cliques().size() == 3);
    const std::vector<double> half{0.5, 0.5, 0.5};
    const auto cuts = sep.separate(half, 10);
    REQUIRE(cuts.size() == 1);
    CHECK(cuts[0].index == std::vector<int>{0, 1, 2});
    CHECK(cuts[0].upper == doctest::Approx(1));
    CHECK(cuts[0].violation(half) == doctest::Approx(0.5));
    // The root bound of min -(x + y + z) is -1 with the cut (the LP alone: -1.5).
    mip::mip_options o;
    o.presolve = false;
    mip::branch_and_cut<> bc(p, o);
    REQUIRE(bc.solve() == termination::optimal);
    CHECK(bc.objective() == doctest::Approx(-1));
    CHECK(bc.statistics().root_bound == doctest::Approx(-1));
    CHECK(bc.statistics().cliques >= 1);
}

TEST_CASE("a complemented literal: x <= y is the clique {x, 1 - y}") {
    lp::lp_problem p;
    p.add_column(0, 0, 1, {}, {}, "x", lp::var_kind::integer);
    p.add_column(0, 0, 1, {}, {}, "y", lp::var_kind::integer);
    const int c[] = {0, 1};
    const double v[] = {1, -1};
    p.add_row(-lp::inf, 0, c, v);
    const mip::detail::clique_separator sep(p, p.col_lower, p.col_upper, integer_mask(p));
    REQUIRE(sep.cliques().size() == 1);
    CHECK(sep.cliques()[0] == std::vector<int>{0, 3}); // x (2*0) and 1 - y (2*1 + 1)
}

TEST_CASE("branch-and-cut with clique cuts matches brute force on random binary problems") {
    std::mt19937 rng(77);
    std::int64_t cuts = 0;
    for (int trial = 0; trial < 400; ++trial) {
        const lp::lp_problem p = random_binary_problem(rng);
        CAPTURE(trial);
        if (!test_support::all_columns_integer(p)) continue; // the enumeration is exact for integer columns only
        mip::mip_options o;
        o.presolve = trial % 2 == 0;
        cuts += test_support::check_branch_and_cut_by_enumeration(p, o).cliques;
    }
    MESSAGE(cuts << " clique cuts");
    CHECK(cuts > 20);
}

} // TEST_SUITE
