// Tests of model/objective.hpp: objective defaults and the priority order of
// several objectives.
#include <scanplan/model/model.hpp>
#include <scanplan/model/objective.hpp>

#include <doctest/doctest.h>

#include <string>
#include <vector>

using scanplan::objective;
using scanplan::objective_sense;

TEST_CASE("objective: defaults") {
    objective o;
    CHECK(o.expr.empty());
    CHECK(o.sense == objective_sense::minimize);
    CHECK(o.priority == 0);
    CHECK(o.abs_tol == 0.0);
    CHECK(o.rel_tol == 0.0);
    CHECK(o.name.empty());
}

TEST_CASE("objective: priority order is decreasing and stable") {
    std::vector<objective> objs(5);
    objs[0].priority = 1;
    objs[1].priority = 5;
    objs[2].priority = 1;
    objs[3].priority = -2;
    objs[4].priority = 5;
    CHECK(scanplan::priority_order(objs) == std::vector<std::size_t>{1, 4, 0, 2, 3});
    CHECK(scanplan::priority_order({}).empty());
}

TEST_CASE("objective: a model keeps several objectives") {
    scanplan::model m;
    auto x = m.add_binary("x"), y = m.add_binary("y");

    m.set_objective(x + y, objective_sense::maximize, "first");
    CHECK(m.num_objectives() == 1);
    CHECK(m.objectives()[0].name == "first");
    CHECK(m.objectives()[0].sense == objective_sense::maximize);

    m.set_objective(x, objective_sense::minimize, "only"); // replaces all
    CHECK(m.num_objectives() == 1);
    CHECK(m.objectives()[0].name == "only");

    m.clear_objectives();
    CHECK(m.add_objective(x + 2 * y, objective_sense::minimize, 1, 0.5, 0.01, "cost") == 0);
    CHECK(m.add_objective(-y, objective_sense::maximize, 10, 0.0, 0.0, "coverage") == 1);
    CHECK(m.add_objective(x, objective_sense::minimize, 1, 0.0, 0.0, "tie") == 2);
    CHECK(m.add_objective({y + 3, objective_sense::minimize, 0, 0.0, 0.0, "last"}) == 3);
    CHECK(m.num_objectives() == 4);

    std::vector<objective> ordered = m.objectives_by_priority();
    REQUIRE(ordered.size() == 4);
    CHECK(ordered[0].name == "coverage");
    CHECK(ordered[1].name == "cost");
    CHECK(ordered[1].abs_tol == 0.5);
    CHECK(ordered[1].rel_tol == 0.01);
    CHECK(ordered[1].expr.identical(x + 2 * y));
    CHECK(ordered[2].name == "tie");
    CHECK(ordered[3].name == "last");
    CHECK(ordered[3].expr.constant() == 3.0);

    // lower() uses the objective of highest priority
    auto p = m.lower();
    CHECK(p.objective_name == "coverage");
    CHECK(p.sense == scanplan::lp::objective_sense::maximize);
    CHECK(p.cost == std::vector<double>{0.0, -1.0});

    CHECK_THROWS_WITH_AS(m.add_objective(x, objective_sense::minimize, 0, -1.0), doctest::Contains("model.objective_tol"),
                         scanplan::invalid_argument);
    scanplan::model other;
    auto z = other.add_continuous();
    CHECK_THROWS_WITH_AS(m.add_objective(z, objective_sense::minimize), doctest::Contains("model.foreign_var"),
                         scanplan::invalid_argument);
    CHECK_THROWS_WITH_AS(m.set_objective(z), doctest::Contains("model.foreign_var"), scanplan::invalid_argument);
    CHECK(m.num_objectives() == 4);
}
