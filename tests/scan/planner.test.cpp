// Tests of scan/planner.hpp (TwoStep) on hand-built scene geometry, checked
// against brute force: fewest standpoints, connectivity, redundancy, tour.
#include <doctest/doctest.h>

#include <scanplan/scan/planner.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

using namespace scanplan;

namespace {

/// Candidates on a 4 x 3 grid (1 m apart); registrability between grid
/// neighbours (and diagonals when `diagonals`); walls as coverage rows.
geometry::scene_geometry grid_scene(const std::vector<std::vector<int>>& rows, bool diagonals) {
    geometry::scene_geometry g;
    const int w = 4, h = 3;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) g.candidates.push_back({double(x), double(y)});
    const int n = w * h;
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) {
            const double dx = std::abs(g.candidates[a].x - g.candidates[b].x),
                         dy = std::abs(g.candidates[a].y - g.candidates[b].y);
            if (dx + dy == 1 || (diagonals && dx == 1 && dy == 1)) g.registrability.push_back({a, b, 1.0, 25.0, 30.0});
        }
    for (const auto& r : rows) {
        geometry::wall_segment s;
        s.observers = r;
        s.length = 1.0;
        g.segments.push_back(s);
    }
    g.routes.candidates = g.candidates;
    g.routes.distance.assign(static_cast<std::size_t>(n * n), 0.0);
    g.routes.last_corner.assign(static_cast<std::size_t>(n * n), -1);
    for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b)
            g.routes.distance[a * n + b] = std::hypot(g.candidates[a].x - g.candidates[b].x,
                                                      g.candidates[a].y - g.candidates[b].y);
    return g;
}

bool connected(const geometry::scene_geometry& g, const std::vector<int>& chosen) {
    if (chosen.size() <= 1) return true;
    std::vector<char> on(g.candidates.size(), 0), seen(g.candidates.size(), 0);
    for (int v : chosen) on[v] = 1;
    std::vector<int> stack{chosen[0]};
    seen[chosen[0]] = 1;
    std::size_t count = 1;
    while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        for (const auto& e : g.registrability) {
            const int w = e.p == v ? e.q : e.q == v ? e.p : -1;
            if (w >= 0 && on[w] && !seen[w]) {
                seen[w] = 1;
                ++count;
                stack.push_back(w);
            }
        }
    }
    return count == chosen.size();
}

bool covers(const geometry::scene_geometry& g, const std::vector<int>& chosen) {
    for (const auto& s : g.segments)
        if (std::none_of(s.observers.begin(), s.observers.end(),
                         [&](int v) { return std::find(chosen.begin(), chosen.end(), v) != chosen.end(); }))
            return false;
    return true;
}

/// Brute force: fewest connected covering sets, and among them the shortest closed tour.
std::pair<int, double> brute_force(const geometry::scene_geometry& g) {
    const int n = static_cast<int>(g.candidates.size());
    int best_k = n + 1;
    double best_tour = 1e18;
    for (int mask = 1; mask < (1 << n); ++mask) {
        std::vector<int> chosen;
        for (int v = 0; v < n; ++v)
            if (mask >> v & 1) chosen.push_back(v);
        const int k = static_cast<int>(chosen.size());
        if (k > best_k || !covers(g, chosen) || !connected(g, chosen)) continue;
        double tour = 1e18;
        std::vector<int> perm(chosen.begin() + 1, chosen.end());
        std::sort(perm.begin(), perm.end());
        do {
            double len = 0;
            int prev = chosen[0];
            for (int v : perm) {
                len += g.routes(prev, v);
                prev = v;
            }
            len += g.routes(prev, chosen[0]);
            tour = std::min(tour, len);
        } while (std::next_permutation(perm.begin(), perm.end()));
        if (k < best_k || tour < best_tour) {
            if (k < best_k) best_tour = 1e18;
            best_k = k;
            best_tour = std::min(best_tour, tour);
        }
    }
    return {best_k, best_tour};
}

} // namespace

TEST_CASE("TwoStep picks the fewest connected standpoints and their shortest tour") {
    // Walls seen only from the corners 0, 3, 8, 11 and one from 5 or 6.
    const auto g = grid_scene({{0}, {3}, {8}, {11}, {5, 6}}, false);
    scan::plan_options opt;
    const scan::plan p = scan::solve_plan(g, opt);
    REQUIRE(p.status == termination::optimal);
    CHECK(p.optimal);
    std::vector<int> chosen = p.standpoints;
    std::sort(chosen.begin(), chosen.end());
    CHECK(covers(g, chosen));
    CHECK(connected(g, chosen));
    // TwoStep's tour is the best for its own standpoints; brute force gives the count.
    const auto [k, tour] = brute_force(g);
    CHECK(static_cast<int>(chosen.size()) == k);
    CHECK(p.tour_length >= tour - 1e-9);
    // The reported length is the geodesic length of the returned order.
    double len = 0;
    for (std::size_t s = 0; s < p.standpoints.size(); ++s)
        len += g.routes(p.standpoints[s], p.standpoints[(s + 1) % p.standpoints.size()]);
    CHECK(p.tour_length == doctest::Approx(len));
    // The registration network is the induced subgraph on the standpoints.
    for (const auto& link : p.registration) {
        CHECK(std::binary_search(chosen.begin(), chosen.end(), link.a));
        CHECK(std::binary_search(chosen.begin(), chosen.end(), link.b));
    }
}

TEST_CASE("TwoStep with redundancy 2 leaves no bridge between non-pendant parts") {
    const auto g = grid_scene({{0}, {3}, {8}, {11}}, true);
    scan::plan_options opt;
    opt.redundancy = 2;
    const scan::plan p = scan::solve_plan(g, opt);
    REQUIRE(p.status == termination::optimal);
    // Prune degree-1 nodes once, then no bridge may remain (Definition 1).
    const int n = static_cast<int>(g.candidates.size());
    std::vector<int> degree(n, 0);
    for (const auto& l : p.registration) ++degree[l.a], ++degree[l.b];
    std::vector<std::pair<int, int>> kept;
    for (const auto& l : p.registration)
        if (degree[l.a] >= 2 && degree[l.b] >= 2) kept.emplace_back(l.a, l.b);
    const auto bridges = graph::bridges(n, kept);
    CHECK(bridges.empty());
    // Redundancy costs standpoints: more than the connected optimum here.
    scan::plan_options one;
    const scan::plan p1 = scan::solve_plan(g, one);
    CHECK(p.standpoints.size() >= p1.standpoints.size());
}

TEST_CASE("an open tour is a path, and an impossible scene is infeasible with a reason") {
    const auto g = grid_scene({{0}, {11}}, false);
    scan::plan_options opt;
    opt.closed_tour = false;
    const scan::plan p = scan::solve_plan(g, opt);
    REQUIRE(p.status == termination::optimal);
    double len = 0;
    for (std::size_t s = 0; s + 1 < p.standpoints.size(); ++s) len += g.routes(p.standpoints[s], p.standpoints[s + 1]);
    CHECK(p.tour_length == doctest::Approx(len));
    CHECK(p.standpoints.size() == 6); // a shortest grid path from corner 0 to corner 11
    CHECK(p.tour_length == doctest::Approx(5.0));

    auto split = grid_scene({{0}, {11}}, false);
    split.registrability.clear(); // nothing can be registered to anything
    const scan::plan q = scan::solve_plan(split, scan::plan_options{});
    CHECK(q.status == termination::infeasible);
    CHECK_FALSE(q.reason.empty());
    CHECK(q.standpoints.empty());
    CHECK_THROWS_AS(scan::solve_plan(g, scan::plan_options{"anneal"}), scanplan::invalid_argument);
}

TEST_CASE("OneStep gives the brute-force optimum: fewest standpoints, then the shortest tour") {
    for (const auto& rows : std::vector<std::vector<std::vector<int>>>{{{0}, {3}, {8}, {11}, {5, 6}},
                                                                        {{0, 4}, {3, 7}, {9, 10}, {1, 2, 6}},
                                                                        {{0}, {11}}}) {
        const auto g = grid_scene(rows, true);
        scan::plan_options one;
        one.method = "onestep";
        const scan::plan p = scan::solve_plan(g, one);
        REQUIRE(p.status == termination::optimal);
        const auto [k, tour] = brute_force(g);
        CHECK(static_cast<int>(p.standpoints.size()) == k);
        CHECK(p.tour_length == doctest::Approx(tour));
        std::vector<int> chosen = p.standpoints;
        std::sort(chosen.begin(), chosen.end());
        CHECK(std::adjacent_find(chosen.begin(), chosen.end()) == chosen.end()); // each visited once
        CHECK(covers(g, chosen));
        CHECK(connected(g, chosen));
        // Never worse than TwoStep.
        const scan::plan two = scan::solve_plan(g, scan::plan_options{});
        CHECK(p.standpoints.size() <= two.standpoints.size());
        CHECK(p.tour_length <= two.tour_length + 1e-9);
    }
}
