// Tests of the coverage tolerance (geometry/coverage_tolerance.hpp through TwoStep): hand-computed
// walls with gaps and runs of tiny pieces, and brute force over every standpoint set of grid scenes.
#include <doctest/doctest.h>

#include "../support/grid_scene.hpp"

#include <scanplan/geometry/coverage_tolerance.hpp>
#include <scanplan/scan/detail/coverage_rows.hpp>
#include <scanplan/scan/planner.hpp>

#include <random>
#include <vector>

using namespace scanplan;

namespace {

struct piece {
    int wall;
    double t0, t1;
    std::vector<int> observers;
};

/// The 4 x 3 grid scene with the given wall pieces; every pair registrable when `complete`.
geometry::scene_geometry wall_scene(const std::vector<piece>& pieces, double tolerance, bool complete = true) {
    auto g = test::grid_scene({}, true);
    if (complete) {
        g.registrability.clear();
        const int n = static_cast<int>(g.candidates.size());
        for (int a = 0; a < n; ++a)
            for (int b = a + 1; b < n; ++b) g.registrability.push_back({a, b, 1.0, 25.0, 30.0});
    }
    for (const auto& p : pieces) {
        geometry::wall_segment s;
        s.wall = p.wall, s.t0 = p.t0, s.t1 = p.t1, s.length = p.t1 - p.t0, s.observers = p.observers;
        g.segments.push_back(s);
    }
    g.parameters.coverage_tolerance = tolerance;
    return g;
}

int two_step_count(const geometry::scene_geometry& g) {
    scan::plan_options opt;
    opt.method = scan::plan_method::twostep;
    const scan::plan p = scan::solve_plan(g, opt);
    REQUIRE(p.status == termination::optimal);
    REQUIRE(p.optimal);
    return static_cast<int>(p.standpoints.size());
}

// Wall 0: 3 m seen by 0, a 5 cm gap seen only by 1, 2.95 m seen by 0.
const std::vector<piece> gap_wall = {{0, 0.0, 3.0, {0}}, {0, 3.0, 3.05, {1}}, {0, 3.05, 6.0, {0}}};

// Wall 0: 1 m seen by 0, five pieces of 1 cm seen by 1, 2, 3, 4, 5 alone, 0.95 m seen by 0.
std::vector<piece> tiny_pieces() {
    std::vector<piece> w = {{0, 0.0, 1.0, {0}}};
    for (int k = 0; k < 5; ++k) w.push_back({0, 1.0 + 0.01 * k, 1.0 + 0.01 * (k + 1), {k + 1}});
    w.push_back({0, 1.05, 2.0, {0}});
    return w;
}

} // namespace

TEST_CASE("coverage tolerance: a wall seen in two parts is covered by one standpoint exactly when the gap is shorter") {
    // Gap 0.05 m: feasible with {0} alone iff 0.05 < t.
    CHECK(two_step_count(wall_scene(gap_wall, 0)) == 2);
    CHECK(two_step_count(wall_scene(gap_wall, 0.04)) == 2);
    CHECK(two_step_count(wall_scene(gap_wall, 0.05)) == 2); // a stretch of exactly t is not shorter than t
    CHECK(two_step_count(wall_scene(gap_wall, 0.0501)) == 1);
    CHECK(two_step_count(wall_scene(gap_wall, 0.06)) == 1);
    CHECK(two_step_count(wall_scene(gap_wall, 5.99)) == 1);
    CHECK(two_step_count(wall_scene(gap_wall, 6.01)) == 0); // the wall ends bound the stretch: a 6 m wall may stay unseen
    // The rows themselves (reduced): t = 0.04: {0} and {1}; t = 0.06: {0} only.
    CHECK(scan::detail::reduced_coverage(wall_scene(gap_wall, 0.04)) == std::vector<std::vector<int>>{{0}, {1}});
    CHECK(scan::detail::reduced_coverage(wall_scene(gap_wall, 0.06)) == std::vector<std::vector<int>>{{0}});
}

TEST_CASE("coverage tolerance: tiny pieces in a row that together exceed it are an unobserved stretch") {
    // Five 1 cm pieces, each seen by its own candidate 1..5; candidate 0 sees the rest.
    // t = 0.011: each piece alone is allowed, two in a row (2 cm) are not: 0 plus a hitting set
    //   of {1,2},{2,3},{3,4},{4,5} ({2,4}): 3.
    // t = 0.025: three in a row are not allowed: 0 plus a hitting set of {1,2,3},{2,3,4},{3,4,5} ({3}): 2.
    // t = 0.045: five (5 cm) not allowed, four are: 0 plus one of 1..5: 2.  t = 0.06: 1.  t = 0: 6.
    CHECK(two_step_count(wall_scene(tiny_pieces(), 0)) == 6);
    CHECK(two_step_count(wall_scene(tiny_pieces(), 0.011)) == 3);
    CHECK(two_step_count(wall_scene(tiny_pieces(), 0.02)) == 3);
    CHECK(two_step_count(wall_scene(tiny_pieces(), 0.025)) == 2);
    CHECK(two_step_count(wall_scene(tiny_pieces(), 0.045)) == 2);
    CHECK(two_step_count(wall_scene(tiny_pieces(), 0.06)) == 1);
    // Unobserved stretches of {0, 3}: pieces 1-2 and 4-5, 2 cm each.
    const auto g = wall_scene(tiny_pieces(), 0.025);
    const auto u = geometry::unobserved(g.segments, g.candidates.size(), {0, 3});
    CHECK(u.count == 2);
    CHECK(u.longest == doctest::Approx(0.02));
    CHECK(u.total == doctest::Approx(0.04));
    const auto all = geometry::unobserved(g.segments, g.candidates.size(), {0});
    CHECK(all.count == 1);
    CHECK(all.longest == doctest::Approx(0.05));
}

TEST_CASE("coverage tolerance: uncoverable parts and wall ends end a stretch") {
    // 3 cm seen by 1, then 2 cm no candidate sees (uncoverable, not listed), then 3 cm seen by 2.
    // t = 0.05: each 3 cm piece alone is shorter, and they are not one stretch: {0} suffices.
    const std::vector<piece> split = {{0, 0, 1, {0}}, {0, 1, 1.03, {1}}, {0, 1.05, 1.08, {2}}, {0, 1.08, 2, {0}}};
    CHECK(two_step_count(wall_scene(split, 0.05)) == 1);
    // Without the uncoverable part the two pieces are one 6 cm stretch: 0 and 1 or 2.
    const std::vector<piece> joined = {{0, 0, 1, {0}}, {0, 1, 1.03, {1}}, {0, 1.03, 1.06, {2}}, {0, 1.06, 2, {0}}};
    CHECK(two_step_count(wall_scene(joined, 0.05)) == 2);
    // The same pieces at the end of wall 0 and the start of wall 1 are two stretches.
    const std::vector<piece> corner = {{0, 0, 1, {0}}, {0, 1, 1.03, {1}}, {1, 0, 0.03, {2}}, {1, 0.03, 1, {0}}};
    CHECK(two_step_count(wall_scene(corner, 0.05)) == 1);
}

TEST_CASE("coverage tolerance 0 gives exactly the segments' rows") {
    const auto g = wall_scene(tiny_pieces(), 0);
    const auto rows = scan::detail::coverage_rows(g);
    REQUIRE(rows.size() == g.segments.size());
    for (std::size_t k = 0; k < rows.size(); ++k) CHECK(rows[k] == g.segments[k].observers);
}

TEST_CASE("coverage tolerance: TwoStep's proven count matches brute force over every standpoint set") {
    // Random walls of 1-10 cm pieces on the 4 x 3 grid (grid and diagonal registrability),
    // each piece seen by 1-3 random candidates. Brute force checks the stretch rule itself:
    // no run of consecutive unobserved pieces of one wall is t or longer.
    std::mt19937 rng(20);
    for (int trial = 0; trial < 12; ++trial) {
        std::vector<piece> pieces;
        const int walls = 1 + trial % 3;
        for (int w = 0; w < walls; ++w) {
            pieces.push_back({w, 0.0, 0.5, {static_cast<int>(rng() % 12)}}); // every wall has a row at every t
            double t = 0.5;
            const int count = 4 + static_cast<int>(rng() % 6);
            for (int k = 0; k < count; ++k) {
                const double len = 0.01 * static_cast<double>(1 + rng() % 10);
                std::vector<int> obs;
                const int m = 1 + static_cast<int>(rng() % 3);
                for (int i = 0; i < m; ++i) obs.push_back(static_cast<int>(rng() % 12));
                std::sort(obs.begin(), obs.end());
                obs.erase(std::unique(obs.begin(), obs.end()), obs.end());
                pieces.push_back({w, t, t + len, obs});
                t += len;
            }
        }
        for (double tol : {0.0, 0.025, 0.055, 0.125, 0.305}) {
            CAPTURE(trial);
            CAPTURE(tol);
            const auto g = wall_scene(pieces, tol, false);
            const int n = static_cast<int>(g.candidates.size());
            int best = n + 1;
            for (int mask = 1; mask < (1 << n); ++mask) {
                const int size = __builtin_popcount(static_cast<unsigned>(mask));
                if (size >= best) continue;
                bool ok = true;
                double stretch = 0;
                int wall = -1;
                for (const auto& p : pieces) {
                    if (p.wall != wall) stretch = 0, wall = p.wall;
                    const bool seen = std::any_of(p.observers.begin(), p.observers.end(), [&](int c) { return mask >> c & 1; });
                    stretch = seen ? 0 : stretch + (p.t1 - p.t0);
                    if (!seen && stretch >= tol) ok = false;
                }
                if (!ok) continue;
                // Connected registration network among the chosen.
                int reached = mask & -mask, grown = 0;
                while (grown != reached) {
                    grown = reached;
                    for (const auto& e : g.registrability)
                        if ((mask >> e.p & 1) && (mask >> e.q & 1) && ((reached >> e.p & 1) || (reached >> e.q & 1)))
                            reached |= 1 << e.p | 1 << e.q;
                }
                if (reached == mask) best = size;
            }
            REQUIRE(best <= n);
            CHECK(two_step_count(g) == best);
        }
    }
}
