// OneStep's tour bounds (scan/detail/tour_bounds.hpp) against hand-computed
// shortest routes through groups of points in the plane.
#include <doctest/doctest.h>

#include <scanplan/scan/detail/tour_bounds.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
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

TEST_CASE("tour bounds: the group tour is the TSP over the groups' set distances") {
    // Four corners of the square as groups of one: the shortest closed route is the
    // perimeter, 40 (twice the diagonal, 28.28, is all a pair of groups gives); the
    // shortest open route is three sides, 30.
    const std::vector<std::vector<int>> corners = {{0}, {1}, {2}, {3}};
    const tour_bounds closed(6, dist, corners, true), open(6, dist, corners, false);
    CHECK(closed.any_route() == doctest::Approx(2 * std::sqrt(200.0)));
    CHECK(closed.group_tour(40) == doctest::Approx(40.0));
    CHECK(open.group_tour(40) == doctest::Approx(30.0));
    // With {0}, {2} and {5}: the tour 0-5-2-0 is 30 + dist(5, 2) + diag.
    const tour_bounds three(6, dist, {{0}, {2}, {5}}, true);
    CHECK(three.group_tour(40) == doctest::Approx(30.0 + dist(5, 2) + std::sqrt(200.0)));
    // Fewer groups than three: the pair bound.
    CHECK(tour_bounds(6, dist, {{0}, {2}}, true).group_tour(40) == doctest::Approx(2 * std::sqrt(200.0)));
}

TEST_CASE("tour bounds: every bound is at most the shortest route, by enumeration") {
    // Random points and groups; the shortest route through some node of every group
    // is found by trying every set of visited nodes and every order of it.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> coord(0.0, 50.0);
    for (int trial = 0; trial < 60; ++trial) {
        const int n = 7;
        std::vector<std::pair<double, double>> pts(n);
        for (auto& p : pts) p = {coord(rng), coord(rng)};
        auto d = [&](int a, int b) { return std::hypot(pts[a].first - pts[b].first, pts[a].second - pts[b].second); };
        std::vector<std::vector<int>> groups;
        const int g = 3 + trial % 4;
        for (int k = 0; k < g; ++k) {
            std::vector<int> R;
            for (int v = 0; v < n; ++v)
                if (rng() % 3 == 0) R.push_back(v);
            if (R.empty()) R.push_back(static_cast<int>(rng() % n));
            groups.push_back(R);
        }
        for (bool closed : {true, false}) {
            double best = std::numeric_limits<double>::infinity();
            for (unsigned mask = 1; mask < (1u << n); ++mask) {
                bool covers = true;
                for (const auto& R : groups)
                    covers = covers && std::any_of(R.begin(), R.end(), [&](int v) { return (mask >> v) & 1u; });
                if (!covers) continue;
                std::vector<int> order;
                for (int v = 0; v < n; ++v)
                    if ((mask >> v) & 1u) order.push_back(v);
                do {
                    double len = 0.0;
                    for (std::size_t i = 0; i + 1 < order.size(); ++i) len += d(order[i], order[i + 1]);
                    if (closed && order.size() > 1) len += d(order.back(), order.front());
                    best = std::min(best, len);
                } while (std::next_permutation(order.begin(), order.end()));
            }
            const tour_bounds b(n, d, groups, closed);
            CAPTURE(trial);
            CAPTURE(closed);
            CHECK(b.any_route() <= best + 1e-9);
            CHECK(b.group_tour(40) <= best + 1e-9);
            CHECK(b.group_tour(40) >= b.any_route() - 1e-9);
        }
    }
}
