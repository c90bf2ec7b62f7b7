// Tests of model/linear_expr.hpp: normal forms of the arithmetic, sum(), dot(),
// and the rejection of expressions mixing two models.
#include <scanplan/model/linear_expr.hpp>
#include <scanplan/model/model.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <forward_list>
#include <numeric>
#include <random>
#include <ranges>
#include <string>
#include <type_traits>
#include <vector>

using scanplan::linear_expr;
using scanplan::linear_term;
using scanplan::var;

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

std::vector<linear_term> terms_of(const linear_expr& e) { return {e.terms().begin(), e.terms().end()}; }

bool is_normal(const linear_expr& e) {
    auto t = e.terms();
    for (std::size_t k = 0; k < t.size(); ++k) {
        if (t[k].coef == 0.0) return false;
        if (k > 0 && !(t[k - 1].v.index() < t[k].v.index())) return false;
    }
    return true;
}

} // namespace

// Every combination of var / linear_expr / number yields a linear_expr.
static_assert(std::is_same_v<decltype(std::declval<var>() + std::declval<var>()), linear_expr>);
static_assert(std::is_same_v<decltype(std::declval<var>() - std::declval<linear_expr>()), linear_expr>);
static_assert(std::is_same_v<decltype(std::declval<linear_expr>() + std::declval<var>()), linear_expr>);
static_assert(std::is_same_v<decltype(std::declval<linear_expr>() * 2), linear_expr>);
static_assert(std::is_same_v<decltype(2.5 * std::declval<linear_expr>()), linear_expr>);
static_assert(std::is_same_v<decltype(std::declval<linear_expr>() / 2), linear_expr>);
static_assert(std::is_same_v<decltype(std::declval<var>() / 2), linear_expr>);
static_assert(std::is_same_v<decltype(1 - std::declval<linear_expr>()), linear_expr>);
static_assert(std::is_same_v<decltype(1 - std::declval<var>()), linear_expr>);
static_assert(std::is_same_v<decltype(std::declval<linear_expr&>() += std::declval<var>()), linear_expr&>);
static_assert(std::is_nothrow_move_constructible_v<linear_expr>);

TEST_CASE("linear_expr: terms are sorted by index and merged") {
    scanplan::model m;
    var x = m.add_continuous(), y = m.add_continuous(), z = m.add_continuous();

    linear_expr e = 3 * z + y + 2 * x - z + 4;
    CHECK(terms_of(e) == std::vector<linear_term>{{x, 2.0}, {y, 1.0}, {z, 2.0}});
    CHECK(e.constant() == 4.0);
    CHECK(e.size() == 3);
    CHECK(e.model_id() == m.id());
    CHECK(e.coefficient(z) == 2.0);
    CHECK(e.coefficient(m.add_continuous()) == 0.0);

    linear_expr f = y + x;
    CHECK(terms_of(f) == std::vector<linear_term>{{x, 1.0}, {y, 1.0}});
    f += x;
    f += 2 * y;
    CHECK(terms_of(f) == std::vector<linear_term>{{x, 2.0}, {y, 3.0}});
}

TEST_CASE("linear_expr: terms cancelling to zero are dropped") {
    scanplan::model m;
    var x = m.add_continuous(), y = m.add_continuous();

    linear_expr e = x - x;
    CHECK(e.empty());
    CHECK(e.constant() == 0.0);
    CHECK(e.model_id() == 0); // no terms: no model

    linear_expr f = 2 * x + y - 2 * x;
    CHECK(terms_of(f) == std::vector<linear_term>{{y, 1.0}});
    f -= y;
    CHECK(f.empty());

    linear_expr g = x + 3 * y + 1;
    const linear_expr& same = g;
    g -= same;
    CHECK(g.empty());
    CHECK(g.constant() == 0.0);

    linear_expr h = x + 3 * y + 1;
    const linear_expr& same_h = h;
    h += same_h;
    CHECK(terms_of(h) == std::vector<linear_term>{{x, 2.0}, {y, 6.0}});
    CHECK(h.constant() == 2.0);

    CHECK((0 * x).empty());
    CHECK((x * 0.0 + 5).identical(linear_expr(5.0)));
    linear_expr k = 2 * x + y + 7;
    k *= 0;
    CHECK(k.empty());
    CHECK(k.constant() == 0.0);
}

TEST_CASE("linear_expr: constants, negation, scaling and division") {
    scanplan::model m;
    var x = m.add_continuous(), y = m.add_continuous();

    linear_expr e = 5 + x - 2;
    CHECK(e.constant() == 3.0);
    CHECK(terms_of(e) == std::vector<linear_term>{{x, 1.0}});

    linear_expr n = -(2 * x - y + 1);
    CHECK(terms_of(n) == std::vector<linear_term>{{x, -2.0}, {y, 1.0}});
    CHECK(n.constant() == -1.0);
    CHECK(terms_of(-x) == std::vector<linear_term>{{x, -1.0}});

    CHECK((1 - x).identical(-x + 1));
    CHECK((x - y).identical(-(y - x)));
    CHECK((3 - (x + y)).identical(3 - x - y));
    CHECK((x - (2 * y + 1)).identical(x - 2 * y - 1));

    linear_expr s = (x + 2 * y + 3) * 2;
    CHECK(terms_of(s) == std::vector<linear_term>{{x, 2.0}, {y, 4.0}});
    CHECK(s.constant() == 6.0);
    CHECK((s / 2).identical(x + 2 * y + 3));
    CHECK((x / 4).coefficient(x) == 0.25);
    s /= 4;
    CHECK(s.coefficient(y) == 1.0);

    CHECK(error_id([&] { (void)(x / 0.0); }) == "scanplan.invalid_argument.model.division_by_zero");
    CHECK(error_id([&] { s /= 0; }) == "scanplan.invalid_argument.model.division_by_zero");

    linear_expr c = 4;
    c += 1;
    c -= 0.5;
    CHECK(c.empty());
    CHECK(c.constant() == 4.5);
    CHECK(c.model_id() == 0);
}

TEST_CASE("linear_expr: out-of-order += keeps the normal form") {
    scanplan::model m;
    auto xs = m.add_vars(200, 0, 1);
    linear_expr e;
    for (int i = 199; i >= 0; --i) e += static_cast<double>(i + 1) * xs[static_cast<std::size_t>(i)];
    for (int i = 0; i < 200; i += 2) e -= static_cast<double>(i + 1) * xs[static_cast<std::size_t>(i)];
    CHECK(is_normal(e));
    CHECK(e.size() == 100);
    CHECK(e.coefficient(xs[1]) == 2.0);
    CHECK(e.coefficient(xs[0]) == 0.0);

    linear_expr a = xs[0] + xs[4] + xs[8];
    linear_expr b = xs[2] + xs[4] - xs[8] + xs[10];
    a += b;
    CHECK(terms_of(a) == std::vector<linear_term>{{xs[0], 1.0}, {xs[2], 1.0}, {xs[4], 2.0}, {xs[10], 1.0}});
}

TEST_CASE("linear_expr: from_terms, evaluate, clear") {
    scanplan::model m;
    var x = m.add_continuous(), y = m.add_continuous();
    linear_expr e = linear_expr::from_terms({{y, 1.0}, {x, 2.0}, {y, -1.0}, {x, 0.5}}, 3.0);
    CHECK(terms_of(e) == std::vector<linear_term>{{x, 2.5}});
    CHECK(e.constant() == 3.0);

    std::vector<double> values{2.0, 10.0};
    CHECK((x + 2 * y + 1).evaluate(values) == 23.0);
    CHECK(error_id([&] { (void)(x + 2 * y).evaluate(std::span<const double>(values).first(1)); }) ==
          "scanplan.invalid_argument.model.no_value");

    e.clear();
    CHECK(e.empty());
    CHECK(e.constant() == 0.0);
}

TEST_CASE("linear_expr: sum over ranges") {
    scanplan::model m;
    auto xs = m.add_vars(5, 0, 1, scanplan::var_type::binary, "x");

    linear_expr s = scanplan::sum(xs);
    CHECK(s.size() == 5);
    CHECK(is_normal(s));
    for (var x : xs) CHECK(s.coefficient(x) == 1.0);

    // with a projection
    std::vector<int> idx{0, 1, 2, 3, 4};
    linear_expr w = scanplan::sum(idx, [&](int i) { return (i + 1) * xs[static_cast<std::size_t>(4 - i)]; });
    CHECK(terms_of(w) == std::vector<linear_term>{{xs[0], 5.0}, {xs[1], 4.0}, {xs[2], 3.0}, {xs[3], 2.0}, {xs[4], 1.0}});

    std::vector<linear_expr> parts{xs[0] + 1, 2 * xs[1] - xs[0], linear_expr(3.0)};
    linear_expr p = scanplan::sum(parts);
    CHECK(terms_of(p) == std::vector<linear_term>{{xs[1], 2.0}});
    CHECK(p.constant() == 4.0);

    CHECK(scanplan::sum({xs[2], xs[0], xs[2]}).identical(xs[0] + 2 * xs[2]));
    CHECK(scanplan::sum({xs[2] + 1, 2 * xs[0]}).identical(2 * xs[0] + xs[2] + 1));
    CHECK(scanplan::sum(std::vector<var>{}).identical(linear_expr()));
    CHECK(scanplan::sum(xs, [](var x) { return x - x; }).empty());

    // ADL finds sum for ranges of scanplan types
    CHECK(sum(xs).identical(s));
}

TEST_CASE("linear_expr: dot") {
    scanplan::model m;
    auto xs = m.add_vars(3, 0, 1);
    std::array<double, 3> c{1.5, 0.0, -2.0};
    linear_expr d = scanplan::dot(xs, c);
    CHECK(terms_of(d) == std::vector<linear_term>{{xs[0], 1.5}, {xs[2], -2.0}});
    CHECK(scanplan::dot({xs[1], xs[0]}, {2.0, 3.0}).identical(3 * xs[0] + 2 * xs[1]));
    CHECK(error_id([&] { (void)scanplan::dot(xs, std::vector<double>{1.0}); }) ==
          "scanplan.invalid_argument.model.size_mismatch");
    // unsized ranges are checked while walking
    std::forward_list<double> two{1.0, 2.0}, three{1.0, 2.0, 3.0};
    static_assert(!std::ranges::sized_range<std::forward_list<double>>);
    CHECK(error_id([&] { (void)scanplan::dot(xs, two); }) == "scanplan.invalid_argument.model.size_mismatch");
    CHECK(scanplan::dot(xs, three).identical(xs[0] + 2 * xs[1] + 3 * xs[2]));
}

TEST_CASE("linear_expr: a sum of 100k shuffled terms") {
    scanplan::model m;
    const std::size_t n = 100000;
    auto xs = m.add_vars(n, 0, 1);
    std::vector<var> shuffled = xs;
    shuffled.insert(shuffled.end(), xs.begin(), xs.end()); // every variable twice
    std::mt19937 rng(42);
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    linear_expr s = scanplan::sum(shuffled);
    CHECK(s.size() == n);
    CHECK(is_normal(s));
    CHECK(std::all_of(s.terms().begin(), s.terms().end(), [](const linear_term& t) { return t.coef == 2.0; }));

    // building in creation order with += is linear too
    linear_expr e;
    for (var x : xs) e += 3 * x;
    CHECK(e.size() == n);
    CHECK(is_normal(e));
}

TEST_CASE("linear_expr: variables of two models do not mix") {
    scanplan::model m1, m2;
    var x = m1.add_continuous(), y = m2.add_continuous();
    const std::string foreign = "scanplan.invalid_argument.model.foreign_var";

    CHECK(error_id([&] { (void)(x + y); }) == foreign);
    CHECK(error_id([&] { (void)(2 * x - y); }) == foreign);
    CHECK(error_id([&] { linear_expr e = x; e += y; }) == foreign);
    CHECK(error_id([&] { linear_expr e = x + 1; e += 2 * y + 1; }) == foreign);
    CHECK(error_id([&] { linear_expr e = x; e.add_term(y, 0.0); }) == foreign); // checked before dropping
    CHECK(error_id([&] { (void)scanplan::sum(std::vector<var>{x, y}); }) == foreign);
    CHECK(error_id([&] { (void)scanplan::sum({x + 1, y + 1}); }) == foreign);
    CHECK(error_id([&] { (void)linear_expr::from_terms({{x, 1.0}, {y, 1.0}}); }) == foreign);

    // an expression without terms (0 * y, or terms cancelled) belongs to no model
    CHECK_NOTHROW(x + 0 * y);
    linear_expr e = x - x;
    CHECK_NOTHROW(e += y);
    CHECK(e.model_id() == m2.id());

    CHECK(error_id([] { (void)(var() + 1); }) == "scanplan.invalid_argument.model.invalid_var");
    CHECK(error_id([] { (void)scanplan::sum(std::vector<var>(2)); }) == "scanplan.invalid_argument.model.invalid_var");
}
