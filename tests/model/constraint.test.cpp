// Tests of model/constraint.hpp: the bounds each comparison produces, the
// parse of double-sided constraints, and the constraint handle.
#include <scanplan/model/constraint.hpp>
#include <scanplan/model/model.hpp>

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <type_traits>
#include <unordered_set>
#include <vector>

using scanplan::bounded_expr;
using scanplan::constraint;
using scanplan::inf;
using scanplan::linear_expr;
using scanplan::linear_term;
using scanplan::var;

namespace {
std::vector<linear_term> terms_of(const bounded_expr& b) { return {b.expr.terms().begin(), b.expr.terms().end()}; }
template <class A, class B>
concept not_equal_comparable = requires(A a, B b) { a != b; };
template <class M, class E>
concept can_add_equality = requires(M& m, E x, E y) { m.add_constraint(x == y); };
} // namespace

static_assert(std::is_same_v<decltype(std::declval<var>() <= std::declval<var>()), bounded_expr>);
static_assert(std::is_same_v<decltype(std::declval<var>() >= 1), bounded_expr>);
static_assert(std::is_same_v<decltype(1 <= std::declval<var>() <= 2), bounded_expr>);
static_assert(std::is_same_v<decltype(std::declval<linear_expr>() == std::declval<var>()), bounded_expr>);
static_assert(std::is_same_v<decltype(std::declval<var>() == std::declval<var>()), bool>);
static_assert(std::is_same_v<decltype(std::declval<constraint>() == std::declval<constraint>()), bool>);
static_assert(!not_equal_comparable<linear_expr, double>); // no "!=" constraints
// x == y compares handles, so it cannot be added as a constraint by mistake
static_assert(!can_add_equality<scanplan::model, var>);
static_assert(can_add_equality<scanplan::model, linear_expr>);
static_assert(sizeof(constraint) == 8 && std::is_trivially_copyable_v<constraint>);

TEST_CASE("constraint: expression against a number") {
    scanplan::model m;
    var x = m.add_continuous(), y = m.add_continuous();
    linear_expr e = x + 2 * y + 1;

    auto check = [&](const bounded_expr& b, double lb, double ub) {
        CHECK(b.expr.identical(e));
        CHECK(b.lb == lb);
        CHECK(b.ub == ub);
    };
    check(e <= 3, -inf, 3);
    check(e >= 3, 3, inf);
    check(e == 3, 3, 3);
    check(3 <= e, 3, inf);
    check(3 >= e, -inf, 3);
    check(3 == e, 3, 3);

    bounded_expr v = x <= 4;
    CHECK(v.expr.identical(linear_expr(x)));
    CHECK(v.ub == 4);
    CHECK((2 >= x).ub == 2);
    CHECK((x == 2).lb == 2);
    CHECK((2 == x).ub == 2);
}

TEST_CASE("constraint: double-sided constraints parse as written") {
    scanplan::model m;
    var x = m.add_continuous(), y = m.add_continuous();

    bounded_expr a = 1 <= 2 * x + y <= 4; // (1 <= (2x + y)) <= 4
    CHECK(terms_of(a) == std::vector<linear_term>{{x, 2.0}, {y, 1.0}});
    CHECK(a.lb == 1);
    CHECK(a.ub == 4);

    bounded_expr b = 4 >= x - y >= -1;
    CHECK(terms_of(b) == std::vector<linear_term>{{x, 1.0}, {y, -1.0}});
    CHECK(b.lb == -1);
    CHECK(b.ub == 4);

    bounded_expr c = -2.5 <= x <= 2.5;
    CHECK(c.lb == -2.5);
    CHECK(c.ub == 2.5);

    bounded_expr d = 1 <= (x <= 3); // explicit parentheses on the right
    CHECK(d.lb == 1);
    CHECK(d.ub == 3);
    CHECK((5 >= (x >= 0)).ub == 5);

    // chaining intersects
    CHECK(((x <= 5) <= 3).ub == 3);
    CHECK(((x <= 3) <= 5).ub == 3);
    CHECK(((x >= 1) >= 0).lb == 1);
    CHECK(std::isnan(((x <= 5) <= std::numeric_limits<double>::quiet_NaN()).ub));
}

TEST_CASE("constraint: expression against expression moves everything left") {
    scanplan::model m;
    var x = m.add_continuous(), y = m.add_continuous();

    bounded_expr a = 2 * x + 1 <= y + 3;
    CHECK(terms_of(a) == std::vector<linear_term>{{x, 2.0}, {y, -1.0}});
    CHECK(a.expr.constant() == -2.0);
    CHECK(a.lb == -inf);
    CHECK(a.ub == 0.0);

    bounded_expr b = x >= y;
    CHECK(terms_of(b) == std::vector<linear_term>{{x, 1.0}, {y, -1.0}});
    CHECK(b.lb == 0.0);
    CHECK(b.ub == inf);

    bounded_expr c = x == 2 * y;
    CHECK(terms_of(c) == std::vector<linear_term>{{x, 1.0}, {y, -2.0}});
    CHECK(c.lb == 0.0);
    CHECK(c.ub == 0.0);

    bounded_expr d = 2 * y == x;
    CHECK(terms_of(d) == std::vector<linear_term>{{x, -1.0}, {y, 2.0}});

    bounded_expr e = x + y <= x;
    CHECK(terms_of(e) == std::vector<linear_term>{{y, 1.0}});

    scanplan::model other;
    var z = other.add_continuous();
    CHECK_THROWS_AS((void)(x <= z), scanplan::invalid_argument);
}

TEST_CASE("constraint: handles") {
    scanplan::model m;
    var x = m.add_continuous();
    constraint c0 = m.add_constraint(x <= 1);
    constraint c1 = m.add_constraint(x >= 0);
    CHECK(c0.model_id() == m.id());
    CHECK(c0.index() == 0);
    CHECK(c1.index() == 1);
    CHECK(c0 != c1);
    CHECK(c0 == m.constraint_at(0));
    CHECK(std::unordered_set<constraint>{c0, c1, m.constraint_at(1)}.size() == 2);
    CHECK(std::less<constraint>{}(c0, c1));
    CHECK_FALSE(constraint().valid());
}
