// OneStep's tour bounds (scan/detail/tour_bounds.hpp) against hand-computed
// shortest routes through groups of points in the plane.
#include <doctest/doctest.h>

#include <scanplan/scan/detail/tour_bounds.hpp>

#include <cmath>
#include <vector>

using scanplan::scan::detail::tour_bounds;

namespace {

// 0 (0,0), 1 (10,0), 2 (10,10), 3 (0,10), 4 (5,5), 5 (30,0); Euclidean distances.
const std::vector<std::pair<double, double>> points = {{0, 0}, {10, 0}, {10, 10}, {0, 10}, {5, 5}, {30, 0}};

double dist(int a, int b) {
    return std::hypot(points[a].first - points[b].first, points[a].second - points[b].second);
}

} // namespace

TEST_CASE("tour bounds: every route, through a node and through a step, closed and open") {
    const double diag = std::sqrt(200.0);
    const std::vector<std::vector<int>> groups = {{0}, {2}};
    const tour_bounds closed(6, dist, groups, true), open(6, dist, groups, false);
    // Any route visits corners 0 and 2: a closed one twice the diagonal, an open one once.
    CHECK(closed.any_route() == doctest::Approx(2 * diag));
    CHECK(open.any_route() == doctest::Approx(diag));
    // Through 5 = (30, 0): out to 0 (30 m) and back, or a path reaching 0 (30 m).
    CHECK(closed.through_node(5) == doctest::Approx(60.0));
    CHECK(open.through_node(5) == doctest::Approx(30.0));
    CHECK(closed.through_node(4) == doctest::Approx(diag)); // the centre: half a diagonal to each corner
    // The step 0-1: closed, the best tour 0-1-2-0 is 10 + 10 + diag; open, the path 0-1-2 is 20.
    CHECK(closed.through_step(0, 1) == doctest::Approx(20.0 + diag));
    CHECK(closed.through_step(1, 0) == doctest::Approx(20.0 + diag));
    CHECK(open.through_step(0, 1) == doctest::Approx(20.0));
    // The step 1-3 (the other diagonal): the tour 1-3-2... must still reach 0 and 2: 1-3, 3-0 or 3-2, back to 1.
    CHECK(closed.through_step(1, 3) == doctest::Approx(diag + 10.0 + 10.0));
    // Bounds are bounds: the shortest closed tour through 0, 2 and the step 0-5 is 30 + dist(5,2) + diag.
    CHECK(closed.through_step(0, 5) <= 30.0 + dist(5, 2) + diag + 1e-9);
    CHECK(closed.through_step(0, 5) == doctest::Approx(30.0 + dist(5, 2) + diag));
}

TEST_CASE("tour bounds: groups of several nodes take the nearest one") {
    const tour_bounds b(6, dist, {{1, 5}, {3}}, true);
    CHECK(b.any_route() == doctest::Approx(2 * std::sqrt(200.0))); // 1 is the member of {1, 5} nearest 3
    CHECK(b.through_node(0) == doctest::Approx(20.0));                // 10 to 1, 10 to 3, there and back
}
