// Tests of model/model.hpp: variables and constraints, misuse errors, value
// semantics (non-copyable, clone, move) and lowering to lp_problem.
#include <scanplan/model.hpp> // the umbrella, to check it compiles on its own

#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

using scanplan::constraint;
using scanplan::inf;
using scanplan::linear_expr;
using scanplan::model;
using scanplan::objective_sense;
using scanplan::var;
using scanplan::var_type;
namespace lp = scanplan::lp;

static_assert(!std::is_copy_constructible_v<model>);
static_assert(!std::is_copy_assignable_v<model>);
static_assert(std::is_nothrow_move_constructible_v<model>);
static_assert(std::is_nothrow_move_assignable_v<model>);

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

void check_same(const lp::lp_problem& a, const lp::lp_problem& b) {
    CHECK(a.name == b.name);
    CHECK(a.sense == b.sense);
    CHECK(a.objective_name == b.objective_name);
    CHECK(a.objective_offset == b.objective_offset);
    CHECK(a.cost == b.cost);
    CHECK(a.col_lower == b.col_lower);
    CHECK(a.col_upper == b.col_upper);
    CHECK(a.col_kind == b.col_kind);
    CHECK(a.col_names == b.col_names);
    CHECK(a.row_lower == b.row_lower);
    CHECK(a.row_upper == b.row_upper);
    CHECK(a.row_names == b.row_names);
    CHECK(a.matrix.num_rows == b.matrix.num_rows);
    CHECK(a.matrix.num_cols == b.matrix.num_cols);
    CHECK(a.matrix.start == b.matrix.start);
    CHECK(a.matrix.index == b.matrix.index);
    CHECK(a.matrix.value == b.matrix.value);
}

} // namespace

TEST_CASE("model: variables") {
    model m("m");
    CHECK(m.name() == "m");
    CHECK(m.id() != 0);
    CHECK(model().id() != m.id());

    var x = m.add_var(-1, 2, var_type::integer, "x");
    var b = m.add_binary("b");
    var c = m.add_continuous();
    var i = m.add_integer(0, 10, "i");
    CHECK(m.num_vars() == 4);
    CHECK(x.index() == 0);
    CHECK(i.index() == 3);
    CHECK(m.name(x) == "x");
    CHECK(m.name(c).empty());
    CHECK(m.lower(x) == -1);
    CHECK(m.upper(x) == 2);
    CHECK(m.type(x) == var_type::integer);
    CHECK(m.type(b) == var_type::binary);
    CHECK(m.lower(b) == 0);
    CHECK(m.upper(b) == 1);
    CHECK(m.type(c) == var_type::continuous);
    CHECK(m.lower(c) == 0);
    CHECK(m.upper(c) == inf);
    CHECK(m.var_at(1) == b);
    CHECK(m.vars() == std::vector<var>{x, b, c, i});

    auto ys = m.add_vars(3, 0, 5, var_type::integer, "y");
    REQUIRE(ys.size() == 3);
    CHECK(ys[0].index() == 4);
    CHECK(m.name(ys[2]) == "y_2");
    CHECK(m.type(ys[1]) == var_type::integer);
    CHECK(m.name(m.add_vars(1, 0, 1)[0]).empty());

    m.set_lower(x, -3);
    m.set_upper(x, 4);
    CHECK(m.lower(x) == -3);
    CHECK(m.upper(x) == 4);
    m.set_bounds(c, -inf, inf);
    CHECK(m.lower(c) == -inf);
    m.set_type(c, var_type::integer);
    CHECK(m.type(c) == var_type::integer);
    m.set_name(c, "c");
    CHECK(m.name(c) == "c");
    m.set_bounds(i, 5, 4); // crossed bounds: an infeasible model, not misuse
    CHECK(m.lower(i) == 5);
}

TEST_CASE("model: constraints") {
    model m;
    var x = m.add_continuous(0, 10, "x"), y = m.add_continuous(0, 10, "y");
    constraint c = m.add_constraint(1 <= x + 2 * y + 3 <= 8, "c");
    constraint d = m.add_constraint(x - y, 0, inf);
    CHECK(m.num_constraints() == 2);
    CHECK(m.name(c) == "c");
    CHECK(m.name(d).empty());
    CHECK(m.lower(c) == 1);
    CHECK(m.upper(c) == 8);
    CHECK(m.expression(c).identical(x + 2 * y + 3)); // stored as given
    CHECK(m.expression(d).identical(x - y));
    CHECK(m.constraint_at(1) == d);

    m.set_upper(c, 9);
    m.set_lower(d, -1);
    CHECK(m.upper(c) == 9);
    CHECK(m.lower(d) == -1);
    m.set_bounds(d, 2, 2);
    CHECK(m.upper(d) == 2);
    m.set_name(d, "d");
    CHECK(m.name(d) == "d");
}

TEST_CASE("model: misuse is reported with stable ids") {
    model m, other;
    var x = m.add_continuous();
    var z = other.add_continuous();
    constraint cz = other.add_constraint(z <= 1);
    const double nan = std::numeric_limits<double>::quiet_NaN();

    CHECK(error_id([&] { m.add_constraint(z <= 1); }) == "scanplan.invalid_argument.model.foreign_var");
    CHECK(error_id([&] { m.add_constraint(linear_expr(z) + 0.0, 0, 1); }) ==
          "scanplan.invalid_argument.model.foreign_var");
    CHECK(error_id([&] { (void)m.lower(z); }) == "scanplan.invalid_argument.model.foreign_var");
    CHECK(error_id([&] { m.set_bounds(z, 0, 1); }) == "scanplan.invalid_argument.model.foreign_var");
    CHECK(error_id([&] { (void)m.upper(cz); }) == "scanplan.invalid_argument.model.foreign_constraint");
    CHECK(error_id([&] { (void)m.lower(var()); }) == "scanplan.invalid_argument.model.invalid_var");
    CHECK(error_id([&] { (void)m.name(var(m.id(), 5)); }) == "scanplan.invalid_argument.model.invalid_var");
    CHECK(error_id([&] { (void)m.var_at(1); }) == "scanplan.invalid_argument.model.invalid_var");
    CHECK(error_id([&] { (void)m.constraint_at(0); }) == "scanplan.invalid_argument.model.invalid_constraint");
    CHECK(error_id([&] { (void)m.expression(constraint(m.id(), 0)); }) ==
          "scanplan.invalid_argument.model.invalid_constraint");
    CHECK(error_id([&] { (void)m.lower(other.constraint_at(0)); }) ==
          "scanplan.invalid_argument.model.foreign_constraint");

    CHECK(error_id([&] { m.add_var(nan, 1); }) == "scanplan.invalid_argument.model.bounds");
    CHECK(error_id([&] { m.add_var(inf, inf); }) == "scanplan.invalid_argument.model.bounds");
    CHECK(error_id([&] { m.add_continuous(0, -inf); }) == "scanplan.invalid_argument.model.bounds");
    CHECK(error_id([&] { m.set_upper(x, nan); }) == "scanplan.invalid_argument.model.bounds");
    CHECK(error_id([&] { m.add_constraint(x >= inf); }) == "scanplan.invalid_argument.model.bounds");
    CHECK(error_id([&] { m.add_constraint(x <= nan); }) == "scanplan.invalid_argument.model.bounds");
    CHECK(error_id([&] { m.add_constraint(inf * x <= 1); }) == "scanplan.invalid_argument.model.nonfinite");
    CHECK(error_id([&] { m.add_constraint(x + nan <= 1); }) == "scanplan.invalid_argument.model.nonfinite");
    CHECK(error_id([&] { m.set_objective(x + inf); }) == "scanplan.invalid_argument.model.nonfinite");
    CHECK(m.num_vars() == 1); // nothing was added by the failed calls
    CHECK(m.num_constraints() == 0);
    CHECK(m.num_objectives() == 0);
}

TEST_CASE("model: clone is independent") {
    model m("orig");
    var x = m.add_binary("x"), y = m.add_continuous(0, 4, "y");
    constraint c = m.add_constraint(x + y <= 3, "c");
    m.set_objective(2 * x + y + 1, objective_sense::maximize, "obj");
    const lp::lp_problem before = m.lower();

    model k = m.clone();
    CHECK(k.id() != m.id());
    CHECK(k.name() == "orig");
    check_same(k.lower(), before);

    // the clone's own handles name the same columns and rows; the original's are foreign
    var kx = k.var_at(0);
    constraint kc = k.constraint_at(0);
    CHECK(kx != x);
    CHECK(k.name(kx) == "x");
    CHECK(k.expression(kc).model_id() == k.id());
    CHECK(k.objectives()[0].expr.model_id() == k.id());
    CHECK(error_id([&] { (void)k.lower(x); }) == "scanplan.invalid_argument.model.foreign_var");
    CHECK(error_id([&] { (void)k.upper(c); }) == "scanplan.invalid_argument.model.foreign_constraint");
    CHECK_NOTHROW(k.add_constraint(k.expression(kc) >= 1));

    k.set_upper(k.var_at(1), 1);
    k.set_upper(kc, 2);
    k.add_continuous();
    k.set_objective(kx);
    check_same(m.lower(), before);
    CHECK(k.num_vars() == 3);
    CHECK(m.num_vars() == 2);
    CHECK(m.upper(y) == 4);
    CHECK(m.upper(c) == 3);
}

TEST_CASE("model: move keeps the id, the moved-from model is empty with a new id") {
    model a("a");
    var x = a.add_continuous(0, 1, "x");
    constraint c = a.add_constraint(x <= 1);
    const auto id = a.id();

    model b = std::move(a);
    CHECK(b.id() == id);
    CHECK(b.name(x) == "x");
    CHECK(b.upper(c) == 1);
    CHECK(a.id() != id); // NOLINT(bugprone-use-after-move): the moved-from state is specified
    CHECK(a.num_vars() == 0);
    CHECK(a.num_constraints() == 0);
    CHECK(a.name().empty());
    CHECK(error_id([&] { (void)a.lower(x); }) == "scanplan.invalid_argument.model.foreign_var");

    model d;
    d = std::move(b);
    CHECK(d.id() == id);
    CHECK(d.num_vars() == 1);
    CHECK(b.num_vars() == 0); // NOLINT(bugprone-use-after-move)
    CHECK(b.id() != id);
}

TEST_CASE("model: lowering a small model to the exact lp_problem") {
    model m("toy");
    var x = m.add_binary("x");
    var y = m.add_integer(-2, 5, "y");
    var z = m.add_continuous(0, inf, "z");
    var b = m.add_var(-1, 3, var_type::binary, "b"); // binary: bounds intersected with [0, 1]
    m.add_constraint(1 <= x + 2 * y + 3 <= 10, "c0"); // constant 3 moves into the bounds
    m.add_constraint(z - y == 4 + x, "c1");            // -x - y + z == 4
    m.add_constraint(3 * b >= 2 - z, "c2");           // z + 3b >= 2
    m.add_constraint(x - x + 1 <= 0, "c3");           // no terms, violated: kept as an empty row
    m.set_objective(2 * x - y + 0.5 * z + 7, objective_sense::maximize, "profit");

    const lp::lp_problem p = m.lower();
    CHECK_NOTHROW(p.validate());
    CHECK(p.name == "toy");
    CHECK(p.sense == lp::objective_sense::maximize);
    CHECK(p.objective_name == "profit");
    CHECK(p.objective_offset == 7.0);
    CHECK(p.cost == std::vector<double>{2.0, -1.0, 0.5, 0.0});
    CHECK(p.col_lower == std::vector<double>{0.0, -2.0, 0.0, 0.0});
    CHECK(p.col_upper == std::vector<double>{1.0, 5.0, inf, 1.0});
    CHECK(p.col_kind == std::vector<lp::var_kind>{lp::var_kind::integer, lp::var_kind::integer,
                                                 lp::var_kind::continuous, lp::var_kind::integer});
    CHECK(p.col_names == std::vector<std::string>{"x", "y", "z", "b"});
    CHECK(p.row_lower == std::vector<double>{-2.0, 4.0, 2.0, -inf});
    CHECK(p.row_upper == std::vector<double>{7.0, 4.0, inf, -1.0});
    CHECK(p.row_names == std::vector<std::string>{"c0", "c1", "c2", "c3"});
    CHECK(p.num_rows() == 4);
    CHECK(p.num_cols() == 4);
    CHECK(p.is_mip());
    CHECK(p.matrix.num_rows == 4);
    CHECK(p.matrix.num_cols == 4);
    CHECK(p.matrix.start == std::vector<int>{0, 2, 4, 6, 7});
    CHECK(p.matrix.index == std::vector<int>{0, 1, 0, 1, 1, 2, 2});
    CHECK(p.matrix.value == std::vector<double>{1.0, -1.0, 2.0, -1.0, 1.0, 1.0, 3.0});

    // the same matrix as built from coordinates
    auto t = lp::csc_matrix::from_triplets(
        4, 4, {{0, 0, 1.0}, {0, 1, 2.0}, {1, 0, -1.0}, {1, 1, -1.0}, {1, 2, 1.0}, {2, 2, 1.0}, {2, 3, 3.0}});
    CHECK(p.matrix.start == t.start);
    CHECK(p.matrix.index == t.index);
    CHECK(p.matrix.value == t.value);

    // the model itself is unchanged by lowering
    CHECK(m.lower(b) == -1);
    CHECK(m.upper(b) == 3);
    CHECK(m.expression(m.constraint_at(0)).constant() == 3.0);
}

TEST_CASE("model: lowering with no, one or a chosen objective") {
    model m;
    var x = m.add_continuous(0, 1), y = m.add_continuous(0, 1);
    m.add_constraint(x + y >= 1);

    lp::lp_problem none = m.lower();
    CHECK(none.sense == lp::objective_sense::minimize);
    CHECK(none.cost == std::vector<double>{0.0, 0.0});
    CHECK(none.objective_offset == 0.0);
    CHECK(none.col_kind == std::vector<lp::var_kind>{lp::var_kind::continuous, lp::var_kind::continuous});
    CHECK_FALSE(none.is_mip());

    m.add_objective(x - 2, objective_sense::minimize, 1, 0, 0, "low");
    m.add_objective(3 * y, objective_sense::maximize, 2, 0, 0, "high");
    CHECK(m.lower().objective_name == "high");
    CHECK(m.lower().cost == std::vector<double>{0.0, 3.0});

    lp::lp_problem low = m.lower(m.objectives()[0]);
    CHECK(low.objective_name == "low");
    CHECK(low.cost == std::vector<double>{1.0, 0.0});
    CHECK(low.objective_offset == -2.0);
    CHECK(low.sense == lp::objective_sense::minimize);

    model other;
    auto z = other.add_continuous();
    scanplan::objective foreign;
    foreign.expr = z;
    CHECK(error_id([&] { (void)m.lower(foreign); }) ==
          "scanplan.invalid_argument.model.foreign_var");
}

TEST_CASE("model: lowering many rows is linear in the nonzeros") {
    model m;
    const int n = 2000;
    auto xs = m.add_vars(static_cast<std::size_t>(n), 0, 1, var_type::binary);
    for (int i = 0; i < n; ++i)
        m.add_constraint(xs[static_cast<std::size_t>(i)] + xs[static_cast<std::size_t>((i + 1) % n)] >= 1);
    m.set_objective(scanplan::sum(xs));
    lp::lp_problem p = m.lower();
    CHECK_NOTHROW(p.validate());
    CHECK(p.matrix.nonzeros() == static_cast<std::size_t>(2 * n));
    CHECK(p.row_lower == std::vector<double>(static_cast<std::size_t>(n), 1.0));
    CHECK(p.matrix.index[0] == 0);
    CHECK(p.matrix.index[1] == n - 1); // column 0 appears in rows 0 and n-1, in that order
}
