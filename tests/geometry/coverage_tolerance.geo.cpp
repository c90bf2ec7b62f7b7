// Coverage tolerance on a real (small) scene: TwoStep's proven count against brute force over
// every standpoint set, the stretch rule checked on the observed wall parts themselves.
#include <doctest/doctest.h>

#include <scanplan/geometry/compute_scene_geometry.hpp>
#include <scanplan/geometry/coverage_tolerance.hpp>
#include <scanplan/survey_io/scene.hpp>
#include <scanplan/scan/planner.hpp>

#include <algorithm>
#include <utility>
#include <vector>

using namespace scanplan;

namespace {

using interval = std::pair<double, double>;

std::vector<interval> merged(std::vector<interval> v) {
    std::sort(v.begin(), v.end());
    std::vector<interval> out;
    for (const auto& i : v) {
        if (!out.empty() && i.first <= out.back().second + 1e-7) out.back().second = std::max(out.back().second, i.second);
        else out.push_back(i);
    }
    return out;
}

/// Longest piece of `all` (merged) that `chosen` (merged) leaves uncovered.
double longest_gap(const std::vector<interval>& all, const std::vector<interval>& chosen) {
    double longest = 0;
    for (const auto& [a, b] : all) {
        double at = a;
        for (const auto& [c, d] : chosen) {
            if (d <= at || c >= b) continue;
            if (c > at) longest = std::max(longest, c - at);
            at = std::max(at, d);
        }
        if (b > at) longest = std::max(longest, b - at);
    }
    return longest;
}

} // namespace

TEST_CASE("coverage tolerance on a room with columns: TwoStep's count equals brute force at every tolerance") {
    // 12 x 8 m room, two columns, short range: walls far from a standpoint stay unobserved.
    const std::string text = R"({"type": "FeatureCollection", "parameters": {"grid_size": 2.0, "min_range": 1.0,
      "max_range": 6.0, "max_incidence_deg": 60, "min_wall_overlap": 2.0, "min_floor_overlap": 2.0, "clearance": 0.5},
      "features": [
      {"type": "Feature", "properties": {"role": "boundary", "observe": true},
       "geometry": {"type": "Polygon", "coordinates": [[[0,0],[12,0],[12,8],[0,8],[0,0]]]}},
      {"type": "Feature", "properties": {"role": "obstacle"},
       "geometry": {"type": "Polygon", "coordinates": [[[3.3,2.6],[4.6,2.6],[4.6,3.3],[3.3,3.3],[3.3,2.6]]]}},
      {"type": "Feature", "properties": {"role": "obstacle"},
       "geometry": {"type": "Polygon", "coordinates": [[[7.4,4.7],[8.3,4.7],[8.3,5.5],[7.4,5.5],[7.4,4.7]]]}}]})";
    const io::scene s = io::parse_scene(text, "room");
    geometry::scene_geometry geo = geometry::compute_scene_geometry(s.description);
    const int n = static_cast<int>(geo.candidates.size());
    REQUIRE(n >= 8);
    REQUIRE(n <= 16);
    // Per wall: what any candidate observes, and per candidate its parts.
    const std::size_t walls = geo.walls.size();
    std::vector<std::vector<interval>> any(walls);
    std::vector<std::vector<std::vector<interval>>> by(walls, std::vector<std::vector<interval>>(n));
    for (int c = 0; c < n; ++c)
        for (const auto& p : geo.observed[c])
            if (geo.walls[p.wall].observe && p.t1 > p.t0) any[p.wall].push_back({p.t0, p.t1}), by[p.wall][c].push_back({p.t0, p.t1});
    for (auto& a : any) a = merged(a);
    // Longest unobserved stretch of every standpoint set (bit c: candidate c), and its connectivity.
    std::vector<double> longest(std::size_t(1) << n, 0.0);
    std::vector<char> connected(std::size_t(1) << n, 0);
    for (int mask = 1; mask < (1 << n); ++mask) {
        double worst = 0;
        for (std::size_t w = 0; w < walls; ++w) {
            if (any[w].empty()) continue;
            std::vector<interval> chosen;
            for (int c = 0; c < n; ++c)
                if (mask >> c & 1) chosen.insert(chosen.end(), by[w][c].begin(), by[w][c].end());
            worst = std::max(worst, longest_gap(any[w], merged(chosen)));
        }
        longest[mask] = worst;
        int reached = mask & -mask, grown = 0;
        while (grown != reached) {
            grown = reached;
            for (const auto& e : geo.registrability)
                if ((mask >> e.p & 1) && (mask >> e.q & 1) && ((reached >> e.p & 1) || (reached >> e.q & 1)))
                    reached |= 1 << e.p | 1 << e.q;
        }
        connected[mask] = reached == mask;
    }
    int previous = n + 1, exact = 0;
    for (double t : {0.0, 0.3, 1.0, 2.5, 5.0}) {
        CAPTURE(t);
        int best = n + 1;
        for (int mask = 1; mask < (1 << n); ++mask) {
            const int size = __builtin_popcount(static_cast<unsigned>(mask));
            // t = 0: every observable point observed (gaps below the geometry's 1e-7 are rounding).
            const bool covers = t == 0 ? longest[mask] < 1e-6 : longest[mask] < t;
            if (size < best && covers && connected[mask]) best = size;
        }
        REQUIRE(best <= n);
        geo.parameters.coverage_tolerance = t;
        scan::plan_options opt;
        opt.method = scan::plan_method::twostep;
        const scan::plan p = scan::solve_plan(geo, opt);
        REQUIRE(p.status == termination::optimal);
        CHECK(static_cast<int>(p.standpoints.size()) == best);
        // The plan keeps to the rule on the geometry itself.
        int mask = 0;
        for (int v : p.standpoints) mask |= 1 << v;
        CHECK(connected[mask]);
        if (t > 0) CHECK(longest[mask] < t);
        const auto u = geometry::unobserved(geo.segments, geo.candidates.size(), p.standpoints);
        CHECK(u.longest == doctest::Approx(longest[mask]).epsilon(1e-6).scale(1));
        CHECK(best <= previous); // a larger tolerance never needs more standpoints
        previous = best;
        if (t == 0) exact = best;
    }
    CHECK(previous < exact); // brute force: the tolerance matters on this room (5 standpoints at t = 0, 3 at 1 m)
}
