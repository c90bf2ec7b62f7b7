// Tests of model/solution.hpp: value and dual lookup through handles, with the
// model id checked.
#include <scanplan/model/model.hpp>
#include <scanplan/model/solution.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

using scanplan::solution;
using scanplan::termination;

namespace {
template <class F>
std::string error_id(F&& f) {
    try {
        f();
    } catch (const scanplan::error& e) {
        return e.id();
    }
    return "no error";
}
} // namespace

TEST_CASE("solution: default is not solved") {
    solution s;
    CHECK(s.status() == termination::not_solved);
    CHECK(std::isnan(s.objective_value()));
    CHECK_FALSE(s.has_values());
    CHECK_FALSE(s.has_duals());
}

TEST_CASE("solution: values and duals") {
    scanplan::model m;
    auto x = m.add_continuous(), y = m.add_continuous();
    auto c0 = m.add_constraint(x + y <= 4);
    auto c1 = m.add_constraint(x - y >= 0);

    solution s(m.id(), termination::optimal, 7.5, {3.0, 1.0}, {-1.5, 0.25});
    CHECK(s.model_id() == m.id());
    CHECK(s.status() == termination::optimal);
    CHECK(s.objective_value() == 7.5);
    CHECK(s.value(x) == 3.0);
    CHECK(s.value(y) == 1.0);
    CHECK(s.value(2 * x - y + 0.5) == 5.5);
    CHECK(s.value(scanplan::linear_expr(2.0)) == 2.0);
    CHECK(s.value(m.expression(c0)) == 4.0);
    CHECK(s.dual(c0) == -1.5);
    CHECK(s.dual(c1) == 0.25);
    CHECK(s.values().size() == 2);

    scanplan::model other;
    auto z = other.add_continuous();
    auto cz = other.add_constraint(z <= 1);
    CHECK(error_id([&] { (void)s.value(z); }) == "scanplan.invalid_argument.model.foreign_var");
    CHECK(error_id([&] { (void)s.value(z + 1); }) == "scanplan.invalid_argument.model.foreign_var");
    CHECK(error_id([&] { (void)s.dual(cz); }) == "scanplan.invalid_argument.model.foreign_constraint");

    // a variable added after solving has no value
    auto w = m.add_continuous();
    CHECK(error_id([&] { (void)s.value(w); }) == "scanplan.invalid_argument.model.no_value");
}

TEST_CASE("solution: without values or duals") {
    scanplan::model m;
    auto x = m.add_integer(0, 3);
    auto c = m.add_constraint(x >= 5);

    solution infeasible(m.id(), termination::infeasible, std::numeric_limits<double>::quiet_NaN(), {});
    CHECK_FALSE(infeasible.has_values());
    CHECK_THROWS_WITH_AS((void)infeasible.value(x), doctest::Contains("infeasible"), scanplan::invalid_argument);
    CHECK(error_id([&] { (void)infeasible.value(x + 1); }) == "scanplan.invalid_argument.model.no_value");
    CHECK(infeasible.value(scanplan::linear_expr(1.0)) == 1.0);

    solution mip(m.id(), termination::optimal, 3.0, {3.0});
    CHECK(mip.value(x) == 3.0);
    CHECK_FALSE(mip.has_duals());
    CHECK(error_id([&] { (void)mip.dual(c); }) == "scanplan.invalid_argument.model.no_duals");
}
