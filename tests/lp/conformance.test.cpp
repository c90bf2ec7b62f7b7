// LP numerical conformance set: small LPs with hand-derived optima (degenerate
// vertices, cycling examples, bad scaling, near infeasibility, free/fixed/empty).
#include <doctest/doctest.h>

#include <scanplan/lp/simplex.hpp>

#include <cmath>
#include <initializer_list>
#include <string>
#include <vector>

using namespace scanplan;
using lp::inf;

namespace {

/// A dense description of an LP, turned into an lp_problem column by column.
struct dense_lp {
    lp::objective_sense sense = lp::objective_sense::minimize;
    std::vector<double> cost, col_lower, col_upper;
    std::vector<std::vector<double>> rows; ///< rows[i][j]; rows may be shorter (zeros)
    std::vector<double> row_lower, row_upper;

    lp::lp_problem build() const {
        lp::lp_problem p;
        p.sense = sense;
        p.row_lower = row_lower;
        p.row_upper = row_upper;
        for (std::size_t j = 0; j < cost.size(); ++j) {
            std::vector<int> idx;
            std::vector<double> val;
            for (std::size_t i = 0; i < rows.size(); ++i)
                if (j < rows[i].size() && rows[i][j] != 0.0) idx.push_back(static_cast<int>(i)), val.push_back(rows[i][j]);
            p.add_column(cost[j], col_lower[j], col_upper[j], idx, val);
        }
        return p;
    }
};

/// Solves `p` with both algorithms, with and without scaling, and checks the
/// status, the objective and (when `x` is given: the optimum is unique) the point,
/// to relative accuracy `tol`. Every optimal point must satisfy the original rows and
/// bounds to the primal feasibility tolerance `feas` (the solver's default when 0).
void check_lp(const lp::lp_problem& p, termination want, double objective = 0.0, const std::vector<double>& x = {},
              double tol = 1e-9, double feas = 0.0) {
    for (auto alg : {lp::simplex_algorithm::automatic, lp::simplex_algorithm::primal})
        for (bool scale : {true, false}) {
            CAPTURE(std::string(alg == lp::simplex_algorithm::automatic ? "automatic" : "primal"));
            CAPTURE(scale);
            lp::simplex_options opt;
            opt.algorithm = alg;
            opt.scale = scale;
            if (feas > 0) opt.tol.primal_feasibility = feas;
            const double ftol = opt.tol.primal_feasibility;
            lp::simplex_solver s(p, opt);
            const termination got = s.solve();
            CHECK(to_string(got) == to_string(want));
            if (got != termination::optimal || want != termination::optimal) continue;
            CHECK(s.objective() == doctest::Approx(objective).epsilon(tol));
            const auto primal = s.primal();
            REQUIRE(primal.size() == static_cast<std::size_t>(p.num_cols()));
            for (std::size_t j = 0; j < x.size(); ++j) {
                CAPTURE(j);
                CHECK(primal[j] == doctest::Approx(x[j]).epsilon(tol).scale(std::max(1.0, std::abs(x[j]))));
            }
            std::vector<double> ax(static_cast<std::size_t>(p.num_rows()), 0.0);
            for (int j = 0; j < p.num_cols(); ++j) {
                CAPTURE(j);
                CHECK(primal[j] >= p.col_lower[j] - ftol * (1 + std::abs(p.col_lower[j])));
                CHECK(primal[j] <= p.col_upper[j] + ftol * (1 + std::abs(p.col_upper[j])));
                for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k)
                    ax[p.matrix.index[k]] += p.matrix.value[k] * primal[j];
            }
            for (int i = 0; i < p.num_rows(); ++i) {
                CAPTURE(i);
                CHECK(ax[i] >= p.row_lower[i] - ftol * (1 + std::abs(p.row_lower[i])));
                CHECK(ax[i] <= p.row_upper[i] + ftol * (1 + std::abs(p.row_upper[i])));
            }
        }
}

} // namespace

TEST_CASE("conformance: a degenerate optimum with five constraints through it") {
    // max x + y  s.t.  x + 2y <= 3, 2x + y <= 3, x + y <= 2, x <= 1, y <= 1 (rows), x, y >= 0.
    // All five rows are tight at (1, 1). x + y <= 2 bounds the objective by 2, and on
    // x + y = 2 the rows x <= 1, y <= 1 leave only (1, 1): optimum 2, unique.
    dense_lp d;
    d.sense = lp::objective_sense::maximize;
    d.cost = {1, 1};
    d.col_lower = {0, 0};
    d.col_upper = {inf, inf};
    d.rows = {{1, 2}, {2, 1}, {1, 1}, {1, 0}, {0, 1}};
    d.row_lower = {-inf, -inf, -inf, -inf, -inf};
    d.row_upper = {3, 3, 2, 1, 1};
    check_lp(d.build(), termination::optimal, 2.0, {1, 1});
}

TEST_CASE("conformance: Kuhn's cycling example (degenerate at the origin)") {
    // min -2x1 - 3x2 + x3 + 12x4  s.t.
    //   -2x1 - 9x2 + x3 + 9x4 <= 0,  x1/3 + x2 - x3/3 - 2x4 <= 0,  2x1 + 3x2 - x3 - 12x4 <= 2,  x >= 0.
    // The third row is minus the objective, so the objective is >= -2; x = (2, 0, 2, 0) is
    // feasible (rows: -2, 0, 2) with objective -2. Optimum -2, not unique: every
    // (a, 0, 2a - 2, 0) with a >= 2 is optimal, so only the value is checked.
    dense_lp d;
    d.cost = {-2, -3, 1, 12};
    d.col_lower = {0, 0, 0, 0};
    d.col_upper = {inf, inf, inf, inf};
    d.rows = {{-2, -9, 1, 9}, {1.0 / 3, 1, -1.0 / 3, -2}, {2, 3, -1, -12}};
    d.row_lower = {-inf, -inf, -inf};
    d.row_upper = {0, 0, 2};
    check_lp(d.build(), termination::optimal, -2.0);
}

TEST_CASE("conformance: Chvatal's cycling example (degenerate at the origin)") {
    // max 10x1 - 57x2 - 9x3 - 24x4  s.t.
    //   x1/2 - 11x2/2 - 5x3/2 + 9x4 <= 0,  x1/2 - 3x2/2 - x3/2 + x4 <= 0,  x1 <= 1,  x >= 0
    // (Chvatal, Linear Programming, 1983, ch. 3: cycles under the textbook rule).
    // x = (1, 0, 1, 0): rows -2, 0, 1, objective 1. Dual y = (0, 18, 1) >= 0 is feasible:
    // A'y = (10, -27, -9, 18) >= c = (10, -57, -9, -24), b'y = 1, so 1 is optimal. By
    // complementary slackness with y, every optimum has x2 = x4 = 0 (slack dual rows),
    // x1 = 1 (y3 > 0) and row 2 tight (y2 > 0): x3 = 1. Unique.
    dense_lp d;
    d.sense = lp::objective_sense::maximize;
    d.cost = {10, -57, -9, -24};
    d.col_lower = {0, 0, 0, 0};
    d.col_upper = {inf, inf, inf, inf};
    d.rows = {{0.5, -5.5, -2.5, 9}, {0.5, -1.5, -0.5, 1}, {1, 0, 0, 0}};
    d.row_lower = {-inf, -inf, -inf};
    d.row_upper = {0, 0, 1};
    check_lp(d.build(), termination::optimal, 1.0, {1, 0, 1, 0});
}

TEST_CASE("conformance: Hall and McKinnon's cycling example is unbounded from a degenerate start") {
    // min -2.3x1 - 2.15x2 + 13.55x3 + 0.4x4  s.t.
    //   0.4x1 + 0.2x2 - 1.4x3 - 0.2x4 <= 0,  -7.8x1 - 1.4x2 + 7.8x3 + 0.4x4 <= 0,  x >= 0
    // (Hall & McKinnon 2004). Every row has rhs 0, so the slack basis is degenerate.
    // The ray d = (1, 0, 0, 2): rows 0.4 - 0.4 = 0 and -7.8 + 0.8 < 0, cost -2.3 + 0.8 = -1.5 < 0.
    dense_lp d;
    d.cost = {-2.3, -2.15, 13.55, 0.4};
    d.col_lower = {0, 0, 0, 0};
    d.col_upper = {inf, inf, inf, inf};
    d.rows = {{0.4, 0.2, -1.4, -0.2}, {-7.8, -1.4, 7.8, 0.4}};
    d.row_lower = {-inf, -inf};
    d.row_upper = {0, 0};
    check_lp(d.build(), termination::unbounded);
}

TEST_CASE("conformance: unbounded along an equality through the origin") {
    // max x + y  s.t.  x - y = 0,  x - 2y <= 0,  x, y >= 0. Start degenerate (rhs 0);
    // the ray (1, 1) keeps both rows (0 and -1 <= 0) and raises the objective by 2.
    dense_lp d;
    d.sense = lp::objective_sense::maximize;
    d.cost = {1, 1};
    d.col_lower = {0, 0};
    d.col_upper = {inf, inf};
    d.rows = {{1, -1}, {1, -2}};
    d.row_lower = {0, -inf};
    d.row_upper = {0, 0};
    check_lp(d.build(), termination::unbounded);
}

TEST_CASE("conformance: Klee-Minty cube, n = 4") {
    // max sum_j 10^(4-j) x_j  s.t.  2 sum_{j<i} 10^(i-j) x_j + x_i <= 100^(i-1), x >= 0.
    // Row 4 is 2000x1 + 200x2 + 20x3 + x4 <= 10^6, and its left side is >= the objective
    // 1000x1 + 100x2 + 10x3 + x4, with equality only when x1 = x2 = x3 = 0: so the
    // optimum is 10^6 at (0, 0, 0, 10^6) (rows 1-3 then read 0 <= 1, 100, 10^4).
    dense_lp d;
    d.sense = lp::objective_sense::maximize;
    d.cost = {1000, 100, 10, 1};
    d.col_lower = {0, 0, 0, 0};
    d.col_upper = {inf, inf, inf, inf};
    d.rows = {{1}, {20, 1}, {200, 20, 1}, {2000, 200, 20, 1}};
    d.row_lower = {-inf, -inf, -inf, -inf};
    d.row_upper = {1, 100, 1e4, 1e6};
    check_lp(d.build(), termination::optimal, 1e6, {0, 0, 0, 1e6});
}

TEST_CASE("conformance: badly scaled rows (1e-6 and 1e6)") {
    // max 3a + 2b  s.t.  a + b <= 4,  a + 3b <= 6,  0 <= a <= 3, b >= 0: (3, 1) is feasible
    // (both rows tight: degenerate) with value 11; the dual y = (2, 0) with 1 on a's upper
    // bound gives 4*2 + 3*1 = 11 (b: 2 = 2, a: 2 + 1 = 3). y1 > 0 and a's bound dual > 0
    // force a = 3 and a + b = 4: unique. Here row 1 is multiplied by 1e-6 and row 2 by
    // 1e6: same feasible set, same answer.
    dense_lp d;
    d.sense = lp::objective_sense::maximize;
    d.cost = {3, 2};
    d.col_lower = {0, 0};
    d.col_upper = {3, inf};
    d.rows = {{1e-6, 1e-6}, {1e6, 3e6}};
    d.row_lower = {-inf, -inf};
    d.row_upper = {4e-6, 6e6};
    check_lp(d.build(), termination::optimal, 11.0, {3, 1});
}

TEST_CASE("conformance: badly scaled columns (1e-6 and 1e6)") {
    // The LP above with a = 1e6 u and b = 1e-6 w: max 3e6 u + 2e-6 w  s.t.
    // 1e6 u + 1e-6 w <= 4,  1e6 u + 3e-6 w <= 6,  0 <= u <= 3e-6, w >= 0.
    // Optimum 11 at u = 3e-6, w = 1e6.
    dense_lp d;
    d.sense = lp::objective_sense::maximize;
    d.cost = {3e6, 2e-6};
    d.col_lower = {0, 0};
    d.col_upper = {3e-6, inf};
    d.rows = {{1e6, 1e-6}, {1e6, 3e-6}};
    d.row_lower = {-inf, -inf};
    d.row_upper = {4, 6};
    check_lp(d.build(), termination::optimal, 11.0, {3e-6, 1e6}, 1e-8);
}

TEST_CASE("conformance: nearly infeasible, feasible by a 1e-7 margin") {
    // min x + y  s.t.  x + 2y >= 3 - 1e-7,  2x + y >= 3 - 1e-7,  0 <= x, y <= 1.
    // The rows reach at most 3 (at x = y = 1), so the feasible set is a sliver of width
    // ~1e-7 at (1, 1). Adding the rows: 3(x + y) >= 6 - 2e-7, so x + y >= 2 - 2e-7/3, reached
    // where both rows are tight: x = y = 1 - 1e-7/3 (inside the bounds). Unique.
    // With the default tolerance (1e-7, as wide as the sliver) a vertex that violates a
    // row by up to 1e-7 counts as feasible (the dual simplex stops at x = 1 - 1e-7, y = 1,
    // objective 2 - 1e-7), so there the answer is checked to 1e-7; with the tolerance
    // tightened to 1e-9 it must be the exact vertex.
    dense_lp d;
    d.cost = {1, 1};
    d.col_lower = {0, 0};
    d.col_upper = {1, 1};
    d.rows = {{1, 2}, {2, 1}};
    d.row_lower = {3 - 1e-7, 3 - 1e-7};
    d.row_upper = {inf, inf};
    const double t = 1 - 1e-7 / 3;
    check_lp(d.build(), termination::optimal, 2 * t, {t, t}, 5e-8);
    check_lp(d.build(), termination::optimal, 2 * t, {t, t}, 1e-12, 1e-9);
}

TEST_CASE("conformance: nearly feasible, infeasible by 1e-4") {
    // As above with rows >= 3 + 1e-4: the rows are at most 3 on the box, so no point fits.
    dense_lp d;
    d.cost = {1, 1};
    d.col_lower = {0, 0};
    d.col_upper = {1, 1};
    d.rows = {{1, 2}, {2, 1}};
    d.row_lower = {3 + 1e-4, 3 + 1e-4};
    d.row_upper = {inf, inf};
    check_lp(d.build(), termination::infeasible);
}

TEST_CASE("conformance: free variables at a negative optimum") {
    // min x + 2y, x and y free,  s.t.  x + y >= -2,  x - y <= 0.
    // Dual y1 = 3/2 (>= row), y2 = -1/2 (<= row): A'y = (1, 2) = c; b'y = -3.
    // Primal (-1, -1): rows -2 and 0, objective -3. Both rows tight with nonzero duals
    // and two free columns: the point is unique.
    dense_lp d;
    d.cost = {1, 2};
    d.col_lower = {-inf, -inf};
    d.col_upper = {inf, inf};
    d.rows = {{1, 1}, {1, -1}};
    d.row_lower = {-2, -inf};
    d.row_upper = {inf, 0};
    check_lp(d.build(), termination::optimal, -3.0, {-1, -1});
}

TEST_CASE("conformance: a free variable inside an absolute value") {
    // min t  s.t.  t - x >= -3,  t + x >= 3,  t and x free: t >= |x - 3|, so the
    // optimum is 0 at x = 3, t = 0 (unique).
    dense_lp d;
    d.cost = {1, 0};
    d.col_lower = {-inf, -inf};
    d.col_upper = {inf, inf};
    d.rows = {{1, -1}, {1, 1}};
    d.row_lower = {-3, 3};
    d.row_upper = {inf, inf};
    check_lp(d.build(), termination::optimal, 0.0, {0, 3});
}

TEST_CASE("conformance: fixed variables") {
    // min x + y + z  s.t.  x + y + z >= 5,  x - z <= 0,  x = 2, y = -1 (fixed by bounds), 0 <= z <= 10.
    // Then z >= 4 (row 1) and z >= 2 (row 2): z = 4, objective 5, unique.
    dense_lp d;
    d.cost = {1, 1, 1};
    d.col_lower = {2, -1, 0};
    d.col_upper = {2, -1, 10};
    d.rows = {{1, 1, 1}, {1, 0, -1}};
    d.row_lower = {5, -inf};
    d.row_upper = {inf, 0};
    check_lp(d.build(), termination::optimal, 5.0, {2, -1, 4});
    // A fixed variable that breaks a row: with z fixed at 3 too, x + y + z = 4 < 5.
    d.col_lower[2] = d.col_upper[2] = 3;
    check_lp(d.build(), termination::infeasible);
}

TEST_CASE("conformance: empty rows and empty columns") {
    // min x + 2y - w + 2v  s.t.  x + y >= 1, an empty row in [-1, 1], an empty free row;
    // x, y >= 0; w in [0, 3] and v in [2, 5] appear in no row.
    // x + 2y >= x + y >= 1 with equality only at (1, 0); w = 3 and v = 2 by their costs.
    // Optimum 1 - 3 + 4 = 2 at (1, 0, 3, 2).
    dense_lp d;
    d.cost = {1, 2, -1, 2};
    d.col_lower = {0, 0, 0, 2};
    d.col_upper = {inf, inf, 3, 5};
    d.rows = {{1, 1}, {}, {}};
    d.row_lower = {1, -1, -inf};
    d.row_upper = {inf, 1, inf};
    check_lp(d.build(), termination::optimal, 2.0, {1, 0, 3, 2});
    // An empty row whose range excludes 0 makes the LP infeasible.
    d.row_lower[1] = 1;
    d.row_upper[1] = 2;
    check_lp(d.build(), termination::infeasible);
}

TEST_CASE("conformance: redundant equality rows") {
    // min x + 2y + 3z  s.t.  x + y + z = 3,  2x + 2y + 2z = 6 (twice row 1),  x - y = 0,
    // 2x + z = 3 (row 1 + row 3), x, y, z >= 0: rank 2 with four equality rows.
    // With y = x and z = 3 - 2x the objective is 9 - 3x, largest x with z >= 0 is 3/2:
    // optimum 4.5 at (1.5, 1.5, 0), unique.
    dense_lp d;
    d.cost = {1, 2, 3};
    d.col_lower = {0, 0, 0};
    d.col_upper = {inf, inf, inf};
    d.rows = {{1, 1, 1}, {2, 2, 2}, {1, -1, 0}, {2, 0, 1}};
    d.row_lower = {3, 6, 0, 3};
    d.row_upper = {3, 6, 0, 3};
    check_lp(d.build(), termination::optimal, 4.5, {1.5, 1.5, 0});
    // Inconsistent copies: 2x + 2y + 2z = 7 contradicts x + y + z = 3.
    d.row_lower[1] = d.row_upper[1] = 7;
    check_lp(d.build(), termination::infeasible);
}

TEST_CASE("conformance: a boxed knapsack solved by bound flips") {
    // min -3x - 2y - z  s.t.  x + y + z <= 2.5, 0 <= x, y, z <= 1. The LP relaxation of a
    // knapsack with equal weights takes the items by cost: x = y = 1, z = 1/2; the dual
    // y = -1 on the row gives reduced costs (-2, -1, 0) with x, y at upper bounds.
    // Optimum -5.5, unique.
    dense_lp d;
    d.cost = {-3, -2, -1};
    d.col_lower = {0, 0, 0};
    d.col_upper = {1, 1, 1};
    d.rows = {{1, 1, 1}};
    d.row_lower = {-inf};
    d.row_upper = {2.5};
    check_lp(d.build(), termination::optimal, -5.5, {1, 1, 0.5});
}

TEST_CASE("conformance: a free variable squeezed to infeasibility") {
    // x free with x >= 1 and x <= 0 as rows: infeasible.
    dense_lp d;
    d.cost = {1};
    d.col_lower = {-inf};
    d.col_upper = {inf};
    d.rows = {{1}, {1}};
    d.row_lower = {1, -inf};
    d.row_upper = {inf, 0};
    check_lp(d.build(), termination::infeasible);
}
