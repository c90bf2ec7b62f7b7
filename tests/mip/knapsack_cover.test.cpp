// Tests of mip/detail/knapsack_cover.hpp against brute force: every lifted cover cut holds at every
// 0/1 point of its row, each lifted coefficient is as large as valid, and the checker catches invalid cuts;
// and the driver with and without them proving MIPLIB 3 optima.
#include <doctest/doctest.h>

#include <scanplan/io/mps.hpp>
#include <scanplan/mip.hpp>
#include <scanplan/mip/detail/knapsack_cover.hpp>

#include "../support/known_answers.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace scanplan;
using mip::cut;

namespace {

/// One random model row  lower <= a'x <= upper  over a few columns: binaries, fixed columns, and
/// now and then a continuous or a small general-integer column.
struct random_row {
    std::vector<int> col;
    std::vector<double> value;
    double lower = -lp::inf, upper = lp::inf;
    std::vector<double> lo, up; // bounds of every column of the row's little problem
    std::vector<char> is_int;
};

/// Weights are multiples of 1/4, so sums are exact in floating point and "fits" means exactly fits.
double quarter(std::mt19937& rng, int lo, int hi) {
    return std::uniform_int_distribution<int>(lo * 4, hi * 4)(rng) / 4.0;
}

/// kind: 0 = <= row, 1 = >= row, 2 = equality, 3 = ranged. Binaries only unless `mixed`.
random_row make_row(std::mt19937& rng, int kind, bool mixed) {
    random_row r;
    const int nb = std::uniform_int_distribution<int>(2, 12)(rng);
    std::bernoulli_distribution coin(0.5), rare(0.15);
    auto add = [&](double a, double lo, double up, bool integer) {
        r.col.push_back(static_cast<int>(r.lo.size()));
        r.value.push_back(a);
        r.lo.push_back(lo);
        r.up.push_back(up);
        r.is_int.push_back(integer ? 1 : 0);
    };
    for (int t = 0; t < nb; ++t) {
        double a = quarter(rng, 1, 20);
        if (rare(rng)) a = std::floor(a); // integer weights too (ties between covers)
        if (a == 0.0) a = 1.0;
        if (rare(rng)) a = -a; // complemented in the knapsack
        if (rare(rng)) {       // fixed binary (at 0 or 1): part of the right-hand side
            const double v = coin(rng) ? 1.0 : 0.0;
            add(a, v, v, true);
        } else {
            add(a, 0.0, 1.0, true);
        }
    }
    if (mixed) {
        if (coin(rng)) add(coin(rng) ? quarter(rng, 1, 5) : -quarter(rng, 1, 5), 0.0, quarter(rng, 0, 2), false);
        if (coin(rng)) add(coin(rng) ? quarter(rng, 1, 3) : -quarter(rng, 1, 3), -1.0, 2.0, true); // general integer
    }
    // A right-hand side between none and all of the positive weight: covers exist in most rows.
    double total = 0.0;
    for (double a : r.value) total += std::abs(a);
    const double b = std::floor(total * std::uniform_real_distribution<double>(0.2, 0.8)(rng) * 4) / 4;
    const double sign = kind == 1 ? -1.0 : 1.0; // a >= row: the same knapsack, written negated
    if (kind == 1)
        for (double& a : r.value) a = -a;
    if (kind == 0) r.upper = b;
    if (kind == 1) r.lower = sign * b;
    if (kind == 2) r.lower = r.upper = b;
    if (kind == 3) {
        r.upper = b;
        r.lower = b - quarter(rng, 1, 6);
    }
    return r;
}

/// Every binary point of the row's binary columns (non-binary columns: -1) for which some values of
/// the other columns within their bounds satisfy the row: general integers enumerated, continuous
/// columns by the interval they span.
std::vector<std::vector<double>> feasible_binary_points(const random_row& r) {
    std::vector<int> bins, ints, conts;
    for (std::size_t t = 0; t < r.col.size(); ++t) {
        const int j = r.col[t];
        if (r.is_int[j] && r.lo[j] >= 0 && r.up[j] <= 1)
            bins.push_back(static_cast<int>(t));
        else if (r.is_int[j])
            ints.push_back(static_cast<int>(t));
        else
            conts.push_back(static_cast<int>(t));
    }
    std::vector<std::vector<double>> out;
    const int nb = static_cast<int>(bins.size());
    for (long mask = 0; mask < (1L << nb); ++mask) {
        std::vector<double> x(r.lo.size(), -1.0);
        double act = 0.0;
        bool in_bounds = true;
        for (int k = 0; k < nb; ++k) {
            const int t = bins[k], j = r.col[t];
            x[j] = (mask >> k) & 1 ? 1.0 : 0.0;
            in_bounds = in_bounds && x[j] >= r.lo[j] && x[j] <= r.up[j];
            act += r.value[t] * x[j];
        }
        if (!in_bounds) continue;
        double cmin = 0.0, cmax = 0.0;
        for (int t : conts) {
            const double a = r.value[t], lo = r.lo[r.col[t]], up = r.up[r.col[t]];
            cmin += std::min(a * lo, a * up);
            cmax += std::max(a * lo, a * up);
        }
        // General integers: every combination of their values (at most two of them, range 4 each).
        std::vector<double> sums{0.0};
        for (int t : ints) {
            std::vector<double> next;
            for (double s : sums)
                for (double v = r.lo[r.col[t]]; v <= r.up[r.col[t]]; v += 1.0) next.push_back(s + r.value[t] * v);
            sums = std::move(next);
        }
        bool feasible = false;
        for (double s : sums) {
            const double amin = act + s + cmin, amax = act + s + cmax;
            if (amax >= r.lower && amin <= r.upper) feasible = true;
        }
        if (feasible) out.push_back(std::move(x));
    }
    return out;
}

/// The checker: how many of `points` violate `c` (c holds only binary columns of the points).
int violations(const cut& c, const std::vector<std::vector<double>>& points) {
    int bad = 0;
    for (const auto& x : points) {
        const double a = c.activity(x);
        if (a > c.upper + 1e-9 || a < c.lower - 1e-9) ++bad;
    }
    return bad;
}

/// A fractional point for the knapsack: the LP optimum of a random objective over the row's
/// knapsack (items by ratio, the last one fractional), or uniform in the box.
std::vector<double> fractional_point(std::mt19937& rng, const mip::detail::knapsack_row& k, std::size_t n) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> x(n, 0.0);
    for (double& v : x) v = u(rng);
    if (std::bernoulli_distribution(0.3)(rng)) return x;
    const int m = static_cast<int>(k.col.size());
    std::vector<double> profit(m);
    for (double& p : profit) p = u(rng) + 0.1;
    std::vector<int> order(m);
    for (int t = 0; t < m; ++t) order[t] = t;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return profit[a] / k.weight[a] > profit[b] / k.weight[b]; });
    double room = k.capacity;
    for (int t : order) {
        const double z = std::clamp(room / k.weight[t], 0.0, 1.0);
        room -= z * k.weight[t];
        x[k.col[t]] = k.complemented[t] ? 1 - z : z;
    }
    return x;
}

struct tally {
    int rows = 0, knapsacks = 0, cuts = 0, lifted_terms = 0, points = 0;
};

} // namespace

TEST_SUITE("mip.knapsack_cover") {

TEST_CASE("every lifted cover cut holds at every 0/1 point of its row, each coefficient is maximal") {
    std::mt19937 rng(19);
    tally tl;
    for (int trial = 0; trial < 1500; ++trial) {
        const int kind = trial % 4;
        const random_row r = make_row(rng, kind, trial % 3 == 0);
        lp::lp_problem p;
        for (std::size_t j = 0; j < r.lo.size(); ++j)
            p.add_column(0.0, r.lo[j], r.up[j], {}, {}, {}, r.is_int[j] ? lp::var_kind::integer : lp::var_kind::continuous);
        p.add_row(r.lower, r.upper, r.col, r.value);
        const std::vector<char> is_int = r.is_int;
        const mip::detail::knapsack_cover_separator sep(p, r.lo, r.up, is_int);
        const auto points = feasible_binary_points(r);
        ++tl.rows;
        tl.points += static_cast<int>(points.size());
        for (const auto& k : sep.rows()) {
            ++tl.knapsacks;
            // The knapsack itself is a relaxation: every feasible point satisfies it.
            for (const auto& x : points) {
                double w = 0.0;
                for (std::size_t t = 0; t < k.col.size(); ++t)
                    w += k.weight[t] * (k.complemented[t] ? 1 - x[k.col[t]] : x[k.col[t]]);
                REQUIRE(w <= k.capacity + 1e-9);
            }
            for (int s = 0; s < 6; ++s) {
                const std::vector<double> x = fractional_point(rng, k, r.lo.size());
                const auto c = mip::detail::lifted_cover_cut(k, x, 1e-4);
                if (!c) continue;
                ++tl.cuts;
                for (int j : c->index) REQUIRE((r.is_int[j] && r.lo[j] == 0.0 && r.up[j] == 1.0)); // binaries only
                CHECK(c->violation(x) > 1e-4);                                                     // cuts off x
                REQUIRE(violations(*c, points) == 0);                                              // valid
                // Maximal: one more on any coefficient of an item that fits alone cuts off a feasible
                // point (one-sided rows only: the other side of a two-sided row may forbid that point).
                if (kind == 2 || kind == 3) continue;
                for (std::size_t t = 0; t < c->index.size(); ++t) {
                    const int j = c->index[t];
                    std::size_t item = 0;
                    while (k.col[item] != j) ++item;
                    if (k.weight[item] > k.capacity) continue; // never 1: any coefficient is valid
                    cut stronger = *c;
                    const double step = c->value[t] > 0 ? 1.0 : -1.0; // complemented: alpha (1 - x)
                    stronger.value[t] += step;
                    if (step < 0) stronger.upper -= 1.0;
                    CHECK(violations(stronger, points) > 0);
                    ++tl.lifted_terms;
                }
            }
        }
    }
    MESSAGE("rows ", tl.rows, ", knapsacks ", tl.knapsacks, ", cuts ", tl.cuts, ", coefficients tried one higher ",
            tl.lifted_terms, ", feasible 0/1 points ", tl.points);
    CHECK(tl.cuts > 1000); // the test exercises the separator, not an empty loop
}

TEST_CASE("the checker catches an invalid cut: the unlifted cover with right-hand side |C| - 2") {
    std::mt19937 rng(23);
    int checked = 0;
    for (int trial = 0; trial < 600; ++trial) {
        const random_row r = make_row(rng, trial % 2, false); // one-sided rows: C minus an item is feasible
        lp::lp_problem p;
        for (std::size_t j = 0; j < r.lo.size(); ++j) p.add_column(0.0, r.lo[j], r.up[j], {}, {}, {}, lp::var_kind::integer);
        p.add_row(r.lower, r.upper, r.col, r.value);
        const mip::detail::knapsack_cover_separator sep(p, r.lo, r.up, r.is_int);
        const auto points = feasible_binary_points(r);
        for (const auto& k : sep.rows()) {
            const std::vector<double> x = fractional_point(rng, k, r.lo.size());
            std::vector<double> z(k.col.size());
            for (std::size_t t = 0; t < z.size(); ++t)
                z[t] = k.complemented[t] ? 1 - std::clamp(x[k.col[t]], 0.0, 1.0) : std::clamp(x[k.col[t]], 0.0, 1.0);
            const std::vector<int> cover = mip::detail::minimal_cover(k, z);
            if (cover.size() < 2) continue;
            // A minimal cover: over the capacity, and every item of it needed.
            double w = 0.0;
            for (int t : cover) w += k.weight[t];
            CHECK(w > k.capacity);
            for (int t : cover) CHECK(w - k.weight[t] <= k.capacity);
            auto cover_cut = [&](double rhs_of_z) {
                cut c;
                c.upper = rhs_of_z;
                for (int t : cover) {
                    c.index.push_back(k.col[t]);
                    c.value.push_back(k.complemented[t] ? -1.0 : 1.0);
                    if (k.complemented[t]) c.upper -= 1.0;
                }
                return c;
            };
            const double size = static_cast<double>(cover.size());
            CHECK(violations(cover_cut(size - 1), points) == 0); // the cover inequality is valid
            CHECK(violations(cover_cut(size - 2), points) > 0);  // one less is not, and the checker says so
            ++checked;
        }
    }
    MESSAGE("covers checked both ways: ", checked);
    CHECK(checked > 300);
}

TEST_CASE("rows become knapsacks on both sides, with fixed, continuous and unbounded columns handled") {
    // x0..x3 binary, x4 fixed at 1 (integer), y continuous in [0, 2], u continuous unbounded above.
    lp::lp_problem p;
    for (int j = 0; j < 4; ++j) p.add_column(0.0, 0.0, 1.0, {}, {}, {}, lp::var_kind::integer);
    p.add_column(0.0, 1.0, 1.0, {}, {}, {}, lp::var_kind::integer);
    p.add_column(0.0, 0.0, 2.0);
    p.add_column(0.0, 0.0, lp::inf);
    const std::vector<int> c5{0, 1, 2, 3, 4};
    p.add_row(-lp::inf, 9, c5, std::vector<double>{3, 4, 5, -6, 2}); // 3x0 + 4x1 + 5x2 + 6(1-x3) <= 13
    p.add_row(2, lp::inf, std::vector<int>{0, 1, 5}, std::vector<double>{-3, -4, 1}); // 3x0 + 4x1 <= y - 2 <= 0
    p.add_row(1, 1, std::vector<int>{0, 1, 2}, std::vector<double>{1, 1, 1});         // both sides
    p.add_row(-lp::inf, 4, std::vector<int>{0, 1, 6}, std::vector<double>{3, 4, -1}); // u unbounded: no knapsack
    const std::vector<char> is_int{1, 1, 1, 1, 1, 0, 0};
    const mip::detail::knapsack_cover_separator sep(p, p.col_lower, p.col_upper, is_int);
    const auto& ks = sep.rows();
    // Row 0; row 1 (>=); row 2 both sides (x0 + x1 + x2 <= 1, and (1-x0) + (1-x1) + (1-x2) <= 2); not row 3.
    REQUIRE(ks.size() == 4);
    CHECK(ks[0].capacity == doctest::Approx(13));
    CHECK(ks[0].complemented == std::vector<char>{0, 0, 0, 1});
    CHECK(ks[0].weight == std::vector<double>{3, 4, 5, 6});
    CHECK(ks[1].capacity == doctest::Approx(0)); // 3x0 + 4x1 <= y - 2 <= 0
    CHECK(ks[2].capacity == doctest::Approx(1));
    CHECK(ks[3].capacity == doctest::Approx(2));
    CHECK(ks[3].complemented == std::vector<char>{1, 1, 1});
    // At x = (1/3, 1/3, 1/3): the row x0 + x1 + x2 <= 1 is tight; no cover cut is violated.
    const std::vector<double> third{1.0 / 3, 1.0 / 3, 1.0 / 3, 0, 1, 0, 0};
    CHECK(!mip::detail::lifted_cover_cut(ks[2], third, 1e-4));
    // Row 0 at x = (1, 1, 0.8, 0.5), z = (1, 1, 0.8, 0.5), weight 12.4 <= 13: the minimal cover is
    // {1, 2, 3} (15 > 13), z1 + z2 + z3 <= 2, i.e. x1 + x2 - x3 <= 1, violated by 0.3; x0 lifts to 0
    // (with x0 = 1 there is room 10 for two of the cover: 4 + 5).
    const std::vector<double> x{1, 1, 0.8, 0.5, 1, 0, 0};
    const auto c = mip::detail::lifted_cover_cut(ks[0], x, 1e-4);
    REQUIRE(c);
    CHECK(c->index == std::vector<int>{1, 2, 3});
    CHECK(c->value == std::vector<double>{1, 1, -1});
    CHECK(c->upper == doctest::Approx(1));
    CHECK(c->violation(x) == doctest::Approx(0.3));
}

TEST_CASE("with and without knapsack cover cuts the driver proves the known MIPLIB 3 optima") {
    const auto optima = test::known_optima("miplib3/");
    for (const std::string file : {"miplib3/p0033.mps.gz", "miplib3/lseu.mps.gz", "miplib3/mod008.mps.gz",
                                   "miplib3/p0282.mps.gz"}) {
        CAPTURE(file);
        const lp::lp_problem p = io::read_mps(test::data_path(file));
        double root_off = 0.0, root_on = 0.0;
        for (const bool knapsack : {false, true}) {
            mip::mip_options o;
            o.knapsack_cuts = knapsack;
            mip::branch_and_cut<> bc(p, o);
            REQUIRE(bc.solve() == termination::optimal);
            CHECK(bc.objective() == doctest::Approx(optima.at(file)));
            CHECK(bc.bound() == doctest::Approx(bc.objective()));
            const auto& st = bc.statistics();
            CHECK((st.knapsack_covers > 0) == knapsack); // these rows are knapsacks: the cuts are found
            CHECK(st.knapsack_tree <= st.knapsack_covers);
            (knapsack ? root_on : root_off) = st.root_bound;
        }
        MESSAGE("root bound without knapsack cuts ", root_off, ", with ", root_on);
    }
}

} // TEST_SUITE
