// Tests of model/var.hpp: handles are small value types, compared and hashed,
// and arithmetic on them builds expressions, never pointer arithmetic.
#include <scanplan/model/linear_expr.hpp>
#include <scanplan/model/model.hpp>
#include <scanplan/model/var.hpp>

#include <doctest/doctest.h>

#include <map>
#include <set>
#include <type_traits>
#include <unordered_set>
#include <utility>

using scanplan::linear_expr;
using scanplan::var;

namespace {
template <class A, class B>
concept addable = requires(A a, B b) { a + b; };
template <class A, class B>
concept multipliable = requires(A a, B b) { a * b; };
template <class A, class B>
concept divisible = requires(A a, B b) { a / b; };
} // namespace

// A handle is two integers, not a pointer, and converts to nothing arithmetic.
static_assert(std::is_trivially_copyable_v<var>);
static_assert(sizeof(var) == 8);
static_assert(!std::is_constructible_v<var, int>);
static_assert(!std::is_convertible_v<var, int>);
static_assert(!std::is_convertible_v<var, bool>);
static_assert(!std::is_convertible_v<var, const void*>);
static_assert(!std::is_constructible_v<const void*, var>);
static_assert(!std::is_convertible_v<std::pair<unsigned, int>, var>);
// var + 5 is a linear_expr (not an offset handle); var * var and 1 / var are not linear.
static_assert(std::is_same_v<decltype(std::declval<var>() + 5), linear_expr>);
static_assert(std::is_same_v<decltype(5 + std::declval<var>()), linear_expr>);
static_assert(std::is_same_v<decltype(std::declval<var>() - 5), linear_expr>);
static_assert(std::is_same_v<decltype(2 * std::declval<var>()), linear_expr>);
static_assert(std::is_same_v<decltype(-std::declval<var>()), linear_expr>);
static_assert(!multipliable<var, var>);
static_assert(!multipliable<linear_expr, linear_expr>);
static_assert(!multipliable<var, linear_expr>);
static_assert(!divisible<double, var>);
static_assert(!divisible<var, var>);
static_assert(!addable<var, const char*>);
static_assert(std::is_same_v<decltype(std::declval<var>() == std::declval<var>()), bool>);

TEST_CASE("var: default handle refers to no model") {
    constexpr var v;
    static_assert(!v.valid());
    CHECK(v.model_id() == 0);
    CHECK(v.index() == -1);
    constexpr var w(3, 4);
    static_assert(w.valid());
    CHECK(w.model_id() == 3);
    CHECK(w.index() == 4);
}

TEST_CASE("var: equality, hashing and ordering") {
    scanplan::model m;
    var x = m.add_continuous();
    var y = m.add_continuous();
    var x2 = m.var_at(0);
    CHECK(x == x2);
    CHECK(x != y);
    CHECK_FALSE(x == y);

    std::unordered_set<var> set{x, y, x2};
    CHECK(set.size() == 2);
    CHECK(set.count(x) == 1);
    CHECK(std::hash<var>{}(x) == std::hash<var>{}(x2));
    CHECK(std::hash<var>{}(x) != std::hash<var>{}(y));

    std::map<var, int> ordered{{y, 2}, {x, 1}};
    CHECK(ordered.begin()->first == x);
    CHECK(std::less<var>{}(x, y));
    CHECK_FALSE(std::less<var>{}(y, x));

    scanplan::model other;
    var z = other.add_continuous();
    CHECK(z != var(m.id(), 0)); // same index, other model
    CHECK(std::set<var>{x, z}.size() == 2);
}

TEST_CASE("var: var_type names") {
    CHECK(scanplan::to_string(scanplan::var_type::continuous) == "continuous");
    CHECK(scanplan::to_string(scanplan::var_type::integer) == "integer");
    CHECK(scanplan::to_string(scanplan::var_type::binary) == "binary");
}
