// Tests of model/incremental_lp.hpp: a model's LP relaxation edited live (new
// constraints, new variables in old rows, bounds) and re-solved warm gives what a cold
// solve of the edited model gives, on hand-computed LPs and random ones; misuse is rejected.
#include <scanplan/model/incremental_lp.hpp>
#include <scanplan/model/solve.hpp>

#include <doctest/doctest.h>

#include "../support/kkt.hpp"

#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

using namespace scanplan;

namespace {

std::string error_id(const std::function<void()>& f) {
    try {
        f();
    } catch (const scanplan::error& e) {
        return e.id();
    }
    return "no error";
}

/// The live LP agrees with a cold solve of the (edited) model: status,
/// objective and every dual, and the values of `check_values`.
void check_same_as_cold(const incremental_lp& lp, const model& m, double tol = 1e-7) {
    const solution cold = solve(m);
    REQUIRE(cold.status() == termination::optimal);
    REQUIRE(lp.status() == termination::optimal);
    CHECK(lp.objective_value() == doctest::Approx(cold.objective_value()).epsilon(tol));
    REQUIRE(lp.duals().size() == cold.duals().size());
    for (int i = 0; i < m.num_constraints(); ++i)
        CHECK(lp.dual(m.constraint_at(i)) == doctest::Approx(cold.dual(m.constraint_at(i))).epsilon(tol).scale(1.0));
}

} // namespace

TEST_CASE("incremental_lp: a row, then a column, on a hand-computed maximization") {
    // max 3x + 2y  s.t.  c1: x + y <= 4,  c2: x + 3y <= 7,  0 <= x, y <= 10.
    // Optimum (4, 0) = 12, dual(c1) = 3, dual(c2) = 0.
    model m;
    const var x = m.add_continuous(0, 10, "x"), y = m.add_continuous(0, 10, "y");
    const constraint c1 = m.add_constraint(x + y <= 4, "c1");
    const constraint c2 = m.add_constraint(x + 3 * y <= 7, "c2");
    m.set_objective(3 * x + 2 * y, objective_sense::maximize);

    incremental_lp lp(m);
    CHECK(lp.status() == termination::not_solved);
    REQUIRE(lp.solve() == termination::optimal);
    CHECK(lp.objective_value() == doctest::Approx(12));
    CHECK(lp.value(x) == doctest::Approx(4));
    CHECK(lp.value(y) == doctest::Approx(0));
    CHECK(lp.dual(c1) == doctest::Approx(3));
    CHECK(lp.dual(c2) == doctest::Approx(0).scale(1));
    check_same_as_cold(lp, m);

    // c3: x <= 3 (as a row). Optimum (3, 1) = 11 with c1, c3 active: y1 = 2, y3 = 1.
    const constraint c3 = lp.add_constraint(x <= 3, "c3");
    CHECK(lp.status() == termination::not_solved);
    CHECK(m.num_constraints() == 3);
    CHECK(m.name(c3) == "c3");
    REQUIRE(lp.solve() == termination::optimal);
    CHECK(lp.objective_value() == doctest::Approx(11));
    CHECK(lp.value(x) == doctest::Approx(3));
    CHECK(lp.value(y) == doctest::Approx(1));
    CHECK(lp.dual(c1) == doctest::Approx(2));
    CHECK(lp.dual(c2) == doctest::Approx(0).scale(1));
    CHECK(lp.dual(c3) == doctest::Approx(1));
    check_same_as_cold(lp, m);

    // z with cost 4, entries 1 in c1 and 2 in c2 (reduced cost 4 - 2 > 0: it enters).
    // Optimum x = 1, y = 0, z = 3 = 15 with x, z basic: y1 = 2, y2 = 1, y3 = 0.
    const var z = lp.add_var(0, 10, var_type::continuous, 4.0, {{c1, 1.0}, {c2, 2.0}}, "z");
    CHECK(m.num_vars() == 3);
    CHECK(m.name(z) == "z");
    CHECK(m.expression(c1).coefficient(z) == 1.0);
    CHECK(m.expression(c2).coefficient(z) == 2.0);
    CHECK(m.expression(c3).coefficient(z) == 0.0);
    CHECK(m.objectives()[0].expr.coefficient(z) == 4.0);
    REQUIRE(lp.solve() == termination::optimal);
    CHECK(lp.objective_value() == doctest::Approx(15));
    CHECK(lp.value(x) == doctest::Approx(1));
    CHECK(lp.value(y) == doctest::Approx(0).scale(1));
    CHECK(lp.value(z) == doctest::Approx(3));
    CHECK(lp.dual(c1) == doctest::Approx(2));
    CHECK(lp.dual(c2) == doctest::Approx(1));
    CHECK(lp.dual(c3) == doctest::Approx(0).scale(1));
    CHECK(lp.reduced_cost(y) == doctest::Approx(-3)); // 2 - (2 + 3 * 1)
    check_same_as_cold(lp, m);
}

TEST_CASE("incremental_lp: constants in constraints, a column into an equality row, bounds") {
    // min 2a + 3b  s.t.  e1: a + b + 1 == 5,  0 <= a <= 3,  b >= 0.  Optimum a = 3, b = 1 = 9, dual(e1) = 3.
    model m;
    const var a = m.add_continuous(0, 3, "a"), b = m.add_continuous(0, inf, "b");
    const constraint e1 = m.add_constraint(a + b + 1 == 5, "e1");
    m.set_objective(2 * a + 3 * b);
    incremental_lp lp(m);
    REQUIRE(lp.solve() == termination::optimal);
    CHECK(lp.objective_value() == doctest::Approx(9));
    CHECK(lp.dual(e1) == doctest::Approx(3));

    // r: a - b + 2 <= 3 (a - b <= 1): a = 2.5, b = 1.5 = 9.5, y(e1) = 2.5, y(r) = -0.5.
    const constraint r = lp.add_constraint(a - b + 2 <= 3, "r");
    REQUIRE(lp.solve() == termination::optimal);
    CHECK(lp.objective_value() == doctest::Approx(9.5));
    CHECK(lp.value(a) == doctest::Approx(2.5));
    CHECK(lp.dual(e1) == doctest::Approx(2.5));
    CHECK(lp.dual(r) == doctest::Approx(-0.5));
    check_same_as_cold(lp, m);

    // w with cost 1 in e1 (named twice: 0.5 + 0.5): w = 4 = 4, y(e1) = 1, y(r) = 0.
    const var w = lp.add_var(0, inf, var_type::continuous, 1.0, {{e1, 0.5}, {e1, 0.5}}, "w");
    CHECK(m.expression(e1).coefficient(w) == 1.0);
    REQUIRE(lp.solve() == termination::optimal);
    CHECK(lp.objective_value() == doctest::Approx(4));
    CHECK(lp.value(w) == doctest::Approx(4));
    CHECK(lp.dual(e1) == doctest::Approx(1));
    CHECK(lp.dual(r) == doctest::Approx(0).scale(1));
    check_same_as_cold(lp, m);

    // w <= 1: a + b = 3, a - b <= 1: a = 2, b = 1, w = 1 = 8, y(e1) = 2.5, y(r) = -0.5.
    lp.set_bounds(w, 0, 1);
    CHECK(m.upper(w) == 1.0);
    REQUIRE(lp.solve() == termination::optimal);
    CHECK(lp.objective_value() == doctest::Approx(8));
    CHECK(lp.value(a) == doctest::Approx(2));
    CHECK(lp.value(w) == doctest::Approx(1));
    CHECK(lp.dual(e1) == doctest::Approx(2.5));
    check_same_as_cold(lp, m);

    // r's bounds moved (on the expression with its constant): a - b + 2 <= 2, i.e. a <= b:
    // a = b = 1.5, w = 1 = 8.5, y(e1) = 2.5, y(r) = -0.5.
    lp.set_bounds(r, -inf, 2);
    CHECK(m.upper(r) == 2.0);
    REQUIRE(lp.solve() == termination::optimal);
    CHECK(lp.objective_value() == doctest::Approx(8.5));
    CHECK(lp.value(a) == doctest::Approx(1.5));
    check_same_as_cold(lp, m);
}

TEST_CASE("incremental_lp: a model without objective gets one with the first cost, binaries are [0, 1] in the LP") {
    model m;
    const var x = m.add_continuous(0, 1, "x");
    const constraint c = m.add_constraint(x <= 1);
    incremental_lp lp(m);
    REQUIRE(lp.solve() == termination::optimal);
    CHECK(lp.objective_value() == doctest::Approx(0).scale(1));
    const var y = lp.add_var(-5, 5, var_type::binary, -1.0, {{c, 1.0}});
    CHECK(m.num_objectives() == 1);
    CHECK(m.objectives()[0].sense == objective_sense::minimize);
    REQUIRE(lp.solve() == termination::optimal);
    CHECK(lp.objective_value() == doctest::Approx(-1)); // y <= 1 as a binary, though its bounds say 5
    CHECK(lp.value(y) == doctest::Approx(1));
    CHECK(lp.value(x) == doctest::Approx(0).scale(1));
    const solution cold = solve(m); // a MIP now (y is binary)
    REQUIRE(cold.status() == termination::optimal);
    CHECK(cold.objective_value() == doctest::Approx(-1));
}

TEST_CASE("incremental_lp: the edited model is then solved as a MIP by solve()") {
    // max 5a + 4b + 3c s.t. 2a + 3b + c <= 5, binaries; the LP adds d (cost 2, weight 4)
    // and the cut a + b + c + d <= 2. Integer optimum by enumeration.
    model m;
    std::vector<var> x = m.add_vars(3, 0, 1, var_type::binary, "x");
    const constraint w = m.add_constraint(2 * x[0] + 3 * x[1] + x[2] <= 5);
    m.set_objective(5 * x[0] + 4 * x[1] + 3 * x[2], objective_sense::maximize);
    incremental_lp lp(m);
    REQUIRE(lp.solve() == termination::optimal);
    const constraint card = lp.add_constraint(x[0] + x[1] + x[2] <= 2);
    const var d = lp.add_var(0, 1, var_type::binary, 2.0, {{w, 4.0}, {card, 1.0}});
    x.push_back(d);
    REQUIRE(lp.solve() == termination::optimal);
    CHECK(lp.objective_value() >= 9.0 - 1e-9); // a relaxation of the integer optimum (9, below)
    m.set_start(x[0], 1.0);
    const solution s = solve(m);
    REQUIRE(s.status() == termination::optimal);
    double best = -1;
    for (int mask = 0; mask < 16; ++mask) {
        const int v[4] = {mask & 1, mask >> 1 & 1, mask >> 2 & 1, mask >> 3 & 1};
        if (2 * v[0] + 3 * v[1] + v[2] + 4 * v[3] <= 5 && v[0] + v[1] + v[2] + v[3] <= 2)
            best = std::max(best, 5.0 * v[0] + 4 * v[1] + 3 * v[2] + 2 * v[3]);
    }
    CHECK(s.objective_value() == doctest::Approx(best));
    CHECK(best == 9.0);
}

TEST_CASE("incremental_lp: random LPs edited live match a cold solve of the edited model") {
    std::mt19937 rng(20261222);
    std::uniform_real_distribution<double> coef(-1.0, 1.0), pos(0.5, 2.0), upper(1.0, 4.0);
    std::uniform_int_distribution<int> coin(0, 3);
    int compared = 0;
    for (int seed = 0; seed < 60; ++seed) {
        CAPTURE(seed);
        model m;
        const int nv = 2 + seed % 5, nr = 1 + seed % 4;
        std::vector<var> x;
        for (int j = 0; j < nv; ++j) x.push_back(m.add_continuous(0, upper(rng)));
        std::vector<constraint> rows;
        auto random_row = [&](const std::vector<var>& vs) {
            linear_expr e;
            for (var v : vs)
                if (coin(rng) != 0) e.add_term(v, coef(rng));
            const double rhs = pos(rng);
            // Mostly <= rows (x = 0 stays feasible), some >= rows with a negative right side, a few ranges.
            switch (coin(rng)) {
            case 0: return std::move(e) >= -rhs;
            case 1: return -rhs <= std::move(e) <= rhs;
            default: return std::move(e) <= rhs;
            }
        };
        for (int i = 0; i < nr; ++i) rows.push_back(m.add_constraint(random_row(x)));
        linear_expr obj;
        for (var v : x) obj.add_term(v, coef(rng));
        const auto sense = seed % 2 ? objective_sense::maximize : objective_sense::minimize;
        m.set_objective(std::move(obj), sense);

        incremental_lp lp(m);
        REQUIRE(lp.solve() == termination::optimal);
        check_same_as_cold(lp, m, 1e-6);
        for (int edit = 0; edit < 4; ++edit) {
            CAPTURE(edit);
            if (edit % 2 == 0) {
                rows.push_back(lp.add_constraint(random_row(x)));
            } else {
                std::vector<column_entry> column;
                for (constraint c : rows)
                    if (coin(rng) != 0) column.push_back({c, coef(rng)});
                x.push_back(lp.add_var(0, upper(rng), var_type::continuous, coef(rng), column));
            }
            REQUIRE(lp.solve() == termination::optimal);
            check_same_as_cold(lp, m, 1e-6);
            // An independent certificate from the edited model's own data.
            const lp::lp_problem p = m.lower();
            test::check_kkt(p, lp.solver(), 1e-7);
            ++compared;
        }
    }
    CHECK(compared == 240);
}

TEST_CASE("incremental_lp: handles of another model, stale results and direct edits are rejected") {
    model m, other;
    const var x = m.add_continuous(0, 1, "x");
    const constraint c = m.add_constraint(x <= 1);
    m.set_objective(-1.0 * x);
    const var z = other.add_continuous(0, 1);
    const constraint cz = other.add_constraint(z <= 1);
    const double nan = std::numeric_limits<double>::quiet_NaN();

    incremental_lp lp(m);
    CHECK(error_id([&] { (void)lp.values(); }) == "scanplan.invalid_argument.model.no_value");
    CHECK(error_id([&] { (void)lp.dual(c); }) == "scanplan.invalid_argument.model.no_duals");
    REQUIRE(lp.solve() == termination::optimal);

    CHECK(error_id([&] { lp.add_constraint(z <= 1); }) == "scanplan.invalid_argument.model.foreign_var");
    CHECK(error_id([&] { lp.add_constraint(x + z <= 1); }) == "scanplan.invalid_argument.model.foreign_var");
    CHECK(error_id([&] { lp.add_var(0, 1, var_type::continuous, 1.0, {{cz, 1.0}}); }) ==
          "scanplan.invalid_argument.model.foreign_constraint");
    CHECK(error_id([&] { lp.add_var(0, 1, var_type::continuous, 1.0, {{constraint(m.id(), 7), 1.0}}); }) ==
          "scanplan.invalid_argument.model.invalid_constraint");
    CHECK(error_id([&] { lp.add_var(0, 1, var_type::continuous, 1.0, {{c, nan}}); }) ==
          "scanplan.invalid_argument.model.nonfinite");
    CHECK(error_id([&] { lp.add_var(0, 1, var_type::continuous, inf, {}); }) ==
          "scanplan.invalid_argument.model.nonfinite");
    CHECK(error_id([&] { lp.add_var(1, -inf, var_type::continuous, 1.0, {}); }) ==
          "scanplan.invalid_argument.model.bounds");
    CHECK(error_id([&] { lp.add_constraint(x <= nan); }) == "scanplan.invalid_argument.model.bounds");
    CHECK(error_id([&] { lp.set_bounds(z, 0, 1); }) == "scanplan.invalid_argument.model.foreign_var");
    CHECK(error_id([&] { lp.set_bounds(cz, 0, 1); }) == "scanplan.invalid_argument.model.foreign_constraint");
    CHECK(error_id([&] { (void)lp.value(z); }) == "scanplan.invalid_argument.model.foreign_var");
    CHECK(error_id([&] { (void)lp.dual(cz); }) == "scanplan.invalid_argument.model.foreign_constraint");
    CHECK(error_id([&] { (void)lp.reduced_cost(z); }) == "scanplan.invalid_argument.model.foreign_var");
    // Nothing was added by the failed calls, and the LP still answers.
    CHECK(m.num_vars() == 1);
    CHECK(m.num_constraints() == 1);
    CHECK(lp.solver().num_cols() == 1);
    CHECK(lp.solver().num_rows() == 1);
    CHECK(lp.value(x) == doctest::Approx(1));

    // The model's own new members check handles the same way.
    CHECK(error_id([&] { m.add_term(cz, x, 1.0); }) == "scanplan.invalid_argument.model.foreign_constraint");
    CHECK(error_id([&] { m.add_term(c, z, 1.0); }) == "scanplan.invalid_argument.model.foreign_var");
    CHECK(error_id([&] { m.add_term(c, x, nan); }) == "scanplan.invalid_argument.model.nonfinite");
    CHECK(error_id([&] { m.add_objective_term(0, z, 1.0); }) == "scanplan.invalid_argument.model.foreign_var");
    CHECK(error_id([&] { m.add_objective_term(1, x, 1.0); }) == "scanplan.invalid_argument.model.invalid_objective");
    CHECK(error_id([&] { other.add_objective_term(0, z, 1.0); }) == "scanplan.invalid_argument.model.invalid_objective");

    // An edit resets the results until the next solve.
    lp.add_constraint(x <= 0.5);
    CHECK(error_id([&] { (void)lp.value(x); }) == "scanplan.invalid_argument.model.no_value");
    REQUIRE(lp.solve() == termination::optimal);
    CHECK(lp.value(x) == doctest::Approx(0.5));

    // A variable or constraint added to the model directly puts the two out of step.
    m.add_continuous(0, 1);
    CHECK(error_id([&] { lp.solve(); }) == "scanplan.invalid_argument.model.lp_out_of_sync");
    CHECK(error_id([&] { lp.add_constraint(x <= 1); }) == "scanplan.invalid_argument.model.lp_out_of_sync");
}

TEST_CASE("incremental_lp: a moved-from model is detected") {
    model m;
    const var x = m.add_continuous(0, 1);
    m.add_constraint(x <= 1);
    incremental_lp lp(m);
    model moved = std::move(m);
    CHECK(error_id([&] { lp.solve(); }) == "scanplan.invalid_argument.model.lp_out_of_sync");
}

TEST_CASE("model::add_term and add_objective_term edit expressions in place") {
    model m;
    const var x = m.add_continuous(), y = m.add_continuous();
    const constraint c = m.add_constraint(x + 1 <= 3);
    m.set_objective(2 * x);
    m.add_term(c, y, 4.0);
    m.add_term(c, x, -1.0); // cancels: the term is dropped
    CHECK(m.expression(c).identical(4 * y + 1));
    m.add_objective_term(0, y, -1.0);
    CHECK(m.objectives()[0].expr.identical(2 * x - y));
    const lp::lp_problem p = m.lower();
    CHECK(p.cost == std::vector<double>{2.0, -1.0});
    CHECK(p.row_upper[0] == 2.0);
}
