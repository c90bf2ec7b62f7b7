// Tests of the DSL's solve path as the library's models use it: MIP starts on the model,
// the proven bound and the node count on the solution, separators written against handles.
#include <scanplan/model.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace scanplan;

namespace {

/// max 5a + 4b + 3c + 2d s.t. 2a + 3b + c + 4d <= 5, binaries: the optimum is a = b = 1 (9),
/// by enumeration of the 16 points (a + c + ... checked below).
struct knapsack {
    model m{"knapsack"};
    std::vector<var> x = m.add_vars(4, 0.0, 1.0, var_type::binary, "x");
    knapsack() {
        m.add_constraint(2 * x[0] + 3 * x[1] + x[2] + 4 * x[3] <= 5);
        m.set_objective(5 * x[0] + 4 * x[1] + 3 * x[2] + 2 * x[3], objective_sense::maximize);
    }
};

double brute_force_knapsack() {
    double best = -1;
    for (int mask = 0; mask < 16; ++mask) {
        const int a = mask & 1, b = mask >> 1 & 1, c = mask >> 2 & 1, d = mask >> 3 & 1;
        if (2 * a + 3 * b + c + 4 * d <= 5) best = std::max(best, 5.0 * a + 4 * b + 3 * c + 2 * d);
    }
    return best;
}

/// "x_i + x_j <= 1 for every pair": a lazy family written against the handles.
struct at_most_one {
    std::vector<var> x;
    std::string name() const { return "at_most_one"; }
    bool check(std::span<const double> v) const {
        int on = 0;
        for (var xi : x) on += value_at(v, xi) > 0.5;
        return on <= 1;
    }
    void enforce(const mip::separation_point& p, mip::cut_sink& sink) {
        for (std::size_t i = 0; i < x.size(); ++i)
            for (std::size_t j = i + 1; j < x.size(); ++j)
                if (value_at(p.x, x[i]) + value_at(p.x, x[j]) > 1.0 + 1e-6) add_cut(sink, x[i] + x[j] <= 1);
    }
};

} // namespace

TEST_CASE("to_cut: a bounded expression over handles becomes the row over their columns, constant moved") {
    model m;
    const var a = m.add_binary("a"), b = m.add_binary("b");
    const mip::cut c = to_cut(2 * a + 3 * b + 1 >= 4);
    CHECK(c.index == std::vector<int>{a.index(), b.index()});
    CHECK(c.value == std::vector<double>{2.0, 3.0});
    CHECK(c.lower == 3.0);
    CHECK(std::isinf(c.upper));
    const mip::cut d = to_cut(a - b <= 0);
    CHECK(d.upper == 0.0);
    CHECK(std::isinf(d.lower));
    const std::vector<double> point{0.25, 0.75};
    CHECK(value_at(point, b) == 0.75);
}

TEST_CASE("solve: the bound and nodes of a MIP, the bound of an LP") {
    knapsack k;
    const solution s = solve(k.m);
    REQUIRE(s.status() == termination::optimal);
    CHECK(s.objective_value() == doctest::Approx(brute_force_knapsack()));
    CHECK(s.bound() == doctest::Approx(brute_force_knapsack()));
    CHECK(s.nodes() >= 1);

    model lp;
    const var x = lp.add_continuous(0, 3, "x"), y = lp.add_continuous(0, lp::inf, "y");
    lp.add_constraint(x + y <= 4);
    lp.set_objective(x + 2 * y, objective_sense::maximize);
    const solution t = solve(lp);
    REQUIRE(t.status() == termination::optimal);
    CHECK(t.objective_value() == doctest::Approx(8.0));
    CHECK(t.bound() == doctest::Approx(8.0));
    CHECK(t.nodes() == 0);
}

TEST_CASE("solve: the model's MIP start is the first incumbent, an infeasible one is refused") {
    knapsack k;
    mip::mip_options opt;
    opt.lim.node_limit = 0; // no node processed: whatever incumbent there is comes from the start
    CHECK_FALSE(k.m.has_start());
    const solution none = solve(k.m, opt);
    CHECK(none.status() == termination::node_limit);
    CHECK_FALSE(none.has_values());

    k.m.set_start(k.x[0], 1.0); // a = c = 1: 8, feasible (weight 3); b and d start at 0
    k.m.set_start(k.x[2], 1.0);
    REQUIRE(k.m.has_start());
    CHECK(k.m.start_values() == std::vector<double>{1.0, 0.0, 1.0, 0.0});
    const solution started = solve(k.m, opt);
    REQUIRE(started.has_values());
    CHECK(started.objective_value() == doctest::Approx(8.0));
    CHECK(started.value(k.x[0]) == 1.0);
    CHECK(started.value(k.x[2]) == 1.0);
    CHECK(solve(k.m).objective_value() == doctest::Approx(brute_force_knapsack())); // and the search improves on it

    k.m.set_start(k.x[3], 1.0); // weight 7 > 5: infeasible, refused
    const solution refused = solve(k.m, opt);
    CHECK_FALSE(refused.has_values());
    k.m.clear_start();
    CHECK_FALSE(k.m.has_start());
    CHECK_THROWS_AS(k.m.set_start(k.x[1], std::nan("")), invalid_argument);
}

TEST_CASE("solve: a lazy family written against handles is enforced, the optimum matches brute force") {
    knapsack k;
    at_most_one pick{k.x};
    const solution s = solve(k.m, mip::mip_options{}, pick);
    REQUIRE(s.status() == termination::optimal);
    int on = 0;
    for (var v : k.x) on += s.value(v) > 0.5;
    CHECK(on == 1);
    CHECK(s.objective_value() == doctest::Approx(5.0)); // the best single item of weight <= 5: a (5)
}

TEST_CASE("solve_options: separators added at run time and heuristics, the same optimum as the variadic call") {
    knapsack k;
    at_most_one pick{k.x};
    solve_options so;
    so.add_separator(pick);
    const solution s = solve(k.m, so);
    REQUIRE(s.status() == termination::optimal);
    CHECK(s.objective_value() == doctest::Approx(5.0)); // as solve(k.m, {}, pick) above
    CHECK(s.gap() == doctest::Approx(0.0));

    // The options' heuristics reach the search (the root LP is fractional: c = a = 1, b = 2/3, with
    // no cuts: a knapsack cover cut alone makes it integral); an infeasible proposal (b + d weighs
    // 7 > 5) does not disturb the optimum.
    solve_options plain;
    plain.mip.gomory_cuts = false;
    plain.mip.knapsack_cuts = false;
    plain.mip.cmir_cuts = false; // c-MIR cuts make this root integral as well
    int calls = 0;
    plain.add_heuristic([&](const mip::heuristic_context&, std::vector<std::vector<double>>& out) {
        ++calls;
        out.push_back({0.0, 1.0, 0.0, 1.0});
        out.push_back({0.0, 0.0, 1.0, 0.0});
    });
    const solution h = solve(k.m, plain);
    CHECK(calls >= 1);
    REQUIRE(h.status() == termination::optimal);
    CHECK(h.objective_value() == doctest::Approx(brute_force_knapsack()));

    solve_options stopped;
    stopped.mip.lim.node_limit = 0; // no node: no point, so no gap
    const solution none = solve(k.m, stopped);
    CHECK_FALSE(none.has_values());
    CHECK(std::isinf(none.gap()));
}

TEST_CASE("set_start by column: the whole point at once, checked for size and finiteness") {
    knapsack k;
    const std::vector<double> start{1.0, 0.0, 1.0, 0.0};
    k.m.set_start(start);
    CHECK(k.m.start_values() == start);
    CHECK_THROWS_AS(k.m.set_start(std::vector<double>{1.0, 0.0}), invalid_argument);
    CHECK_THROWS_AS(k.m.set_start(std::vector<double>{1.0, 0.0, std::nan(""), 0.0}), invalid_argument);
    CHECK(columns_of(k.x) == std::vector<int>{0, 1, 2, 3});
}

TEST_CASE("linear_expr_builder: terms in any order and repeated make the normal form") {
    model m;
    const std::vector<var> x = m.add_vars(3, 0.0, 1.0);
    linear_expr_builder b;
    b.add(x[2], 2.0);
    b.add(x[0]);
    b.add(x[2], -0.5);
    b.add(4.0);
    const linear_expr e = std::move(b).finish();
    CHECK(e.terms().size() == 2);
    CHECK(e.coefficient(x[0]) == 1.0);
    CHECK(e.coefficient(x[2]) == 1.5);
    CHECK(e.constant() == 4.0);
}
