// Tests of the geometry layer and the scene reader: hand-computed scenes,
// the shipped scenes, and an independent ray-sampling check of the coverage.
#include <scanplan/geometry.hpp>
#include <scanplan/survey_io/scene.hpp>

#include <doctest/doctest.h>

#include "../support/independent_checks.hpp"
#include "../support/shipped_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace g = scanplan::geometry;

namespace {

g::ring box(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

g::scene_description room(double w, double h, bool observe = true) {
    g::scene_description s;
    s.boundary = {g::polygon{box(0, 0, w, h), {}}, observe, 0};
    return s;
}

void add_obstacle(g::scene_description& s, g::ring r, bool observe = true) {
    s.obstacles.push_back({g::polygon{std::move(r), {}}, observe, static_cast<int>(s.obstacles.size()) + 1});
}

/// Observed length per wall for one standpoint q (computed directly).
struct single_view {
    g::scene_region region;
    g::ring poly;
    std::vector<g::wall_part> parts;
    double total() const {
        double t = 0;
        for (const auto& p : parts) t += p.t1 - p.t0;
        return t;
    }
    /// Observed length on the wall from a to b (exact endpoints).
    double on(g::point a, g::point b) const {
        double t = 0;
        for (const auto& p : parts) {
            const auto& w = region.walls[p.wall];
            if (w.a == a && w.b == b) t += p.t1 - p.t0;
        }
        return t;
    }
};

single_view view(const g::scene_description& s, g::point q) {
    single_view v;
    v.region = g::build_scene_region(s);
    g::visibility_engine e(v.region.walls, 1.0);
    e.compute(q, s.parameters, v.poly, v.parts);
    return v;
}

const double tan70 = std::tan(70 * std::numbers::pi / 180);

} // namespace

TEST_CASE("square room seen from its centre") {
    auto s = room(10, 10);
    const auto v = view(s, {5, 5});
    CHECK(v.total() == doctest::Approx(40));
    CHECK(std::abs(g::signed_area(v.poly)) == doctest::Approx(100));
    s.parameters.max_incidence_deg = 30;
    const auto w = view(s, {5, 5});
    CHECK(w.total() == doctest::Approx(4 * 2 * 5 * std::tan(std::numbers::pi / 6)));
}

TEST_CASE("a column occludes the far wall and incidence cuts the long walls") {
    auto s = room(20, 10);
    add_obstacle(s, box(9, 4, 11, 6));
    const auto v = view(s, {5, 5});
    CHECK(v.on({20, 0}, {20, 10}) == doctest::Approx(2.5));            // shadow y in [1.25, 8.75]
    CHECK(v.on({20, 10}, {0, 10}) == doctest::Approx(5 + 5 * tan70));  // x in [0, 5 + 5 tan 70]
    CHECK(v.on({0, 0}, {20, 0}) == doctest::Approx(5 + 5 * tan70));
    CHECK(v.on({0, 10}, {0, 0}) == doctest::Approx(10));
    CHECK(v.on({9, 4}, {9, 6}) == doctest::Approx(2));                 // the column's face towards q
    CHECK(v.total() == doctest::Approx(2.5 + 2 * (5 + 5 * tan70) + 10 + 2));
}

TEST_CASE("incidence cutoff on a long wall") {
    auto s = room(100, 10);
    const auto v = view(s, {50, 5});
    CHECK(v.on({100, 10}, {0, 10}) == doctest::Approx(2 * 5 * tan70));
}

TEST_CASE("range cutoff: max_range and the min_range hole") {
    auto s = room(100, 10);
    s.parameters.max_range = 20;
    s.parameters.max_incidence_deg = 89;
    const auto v = view(s, {50, 5});
    CHECK(v.on({100, 10}, {0, 10}) == doctest::Approx(2 * std::sqrt(400.0 - 25)));
    s.parameters.min_range = 2;
    s.parameters.max_incidence_deg = 70;
    const auto w = view(s, {50, 1});
    CHECK(w.on({0, 0}, {100, 0}) == doctest::Approx(2 * (tan70 - std::sqrt(3.0))));
}

TEST_CASE("wall and floor overlap of two standpoints") {
    auto s = room(10, 10);
    s.parameters.grid_size = 5; // grid points (5, 5) only: use fixed points instead
    s.parameters.max_incidence_deg = 45;
    s.parameters.clearance = 0.5;
    s.fixed = {{2.5, 5}, {7.5, 5}};
    s.fixed_features = {1, 2};
    const auto geo = g::compute_scene_geometry(s);
    REQUIRE(geo.candidates.size() == 3); // (5, 5) from the grid, then the two fixed points
    const auto it = std::find_if(geo.overlaps.begin(), geo.overlaps.end(), [](const g::pair_overlap& o) { return o.p == 1 && o.q == 2; });
    REQUIRE(it != geo.overlaps.end());
    CHECK(it->wall == doctest::Approx(20));
    CHECK(it->floor == doctest::Approx(100 - 2 * std::numbers::pi).epsilon(1e-3));
    CHECK(it->distance == doctest::Approx(5));
    CHECK(geo.fixed == std::vector<int>{1, 2});
}

TEST_CASE("geodesic distance around a box") {
    auto s = room(20, 10);
    add_obstacle(s, box(8, 3, 12, 7));
    s.fixed = {{4, 5}, {16, 5}};
    s.fixed_features = {2, 3};
    s.parameters.grid_size = 100; // only (0, 0), which is too close to the walls
    const auto geo = g::compute_scene_geometry(s);
    REQUIRE(geo.candidates.size() == 2);
    const double c = 0.5;
    const double expect = 2 * std::hypot(8 - c - 4, 7 + c - 5) + (4 + 2 * c);
    CHECK(geo.routes(0, 1) == doctest::Approx(expect).epsilon(1e-5));
    CHECK(geo.routes(1, 0) == doctest::Approx(expect).epsilon(1e-5));
    const auto path = geo.routes.path(0, 1);
    REQUIRE(path.size() == 4);
    double len = 0;
    for (std::size_t k = 1; k < path.size(); ++k) len += g::distance(path[k - 1], path[k]);
    CHECK(len == doctest::Approx(expect).epsilon(1e-5));
    CHECK(std::abs(path[1].y - 5) == doctest::Approx(2 + c).epsilon(1e-5));
}

TEST_CASE("candidates exactly on critical lines") {
    auto s = room(20, 10);
    add_obstacle(s, box(9, 4, 11, 6));
    const auto v = view(s, {5, 4}); // collinear with the column's lower face
    CHECK(v.on({20, 0}, {20, 10}) == doctest::Approx(4));
    CHECK(v.on({20, 10}, {0, 10}) == doctest::Approx(17));
    CHECK(v.on({0, 0}, {20, 0}) == doctest::Approx(5 + 4 * tan70));
    CHECK(v.on({11, 4}, {9, 4}) == doctest::Approx(0)); // seen edge-on
    CHECK(v.on({9, 4}, {9, 6}) == doctest::Approx(2));
    // Two candidates whose shadow lines meet the right wall: segments [0,4], [4,6], [6,10].
    s.fixed = {{5, 4}, {5, 6}};
    s.fixed_features = {2, 3};
    s.parameters.grid_size = 100;
    s.parameters.clearance = 0;
    const auto geo = g::compute_scene_geometry(s);
    REQUIRE(geo.candidates.size() == 2); // (0, 0) is on the boundary: not strictly inside P
    std::vector<g::wall_segment> right;
    for (const auto& seg : geo.segments)
        if (geo.walls[seg.wall].a == g::point{20, 0}) right.push_back(seg);
    REQUIRE(right.size() == 2);
    CHECK(right[0].t0 == doctest::Approx(0));
    CHECK(right[0].t1 == doctest::Approx(4));
    CHECK(right[0].observers == std::vector<int>{0});
    CHECK(right[1].t0 == doctest::Approx(6));
    CHECK(right[1].observers == std::vector<int>{1});
    bool gap = false;
    for (const auto& u : geo.uncoverable)
        if (geo.walls[u.wall].a == g::point{20, 0} && std::abs(u.t0 - 4) < 1e-9 && std::abs(u.t1 - 6) < 1e-9) gap = true;
    CHECK(gap);
}

TEST_CASE("a candidate on a vertex and on an edge of P") {
    auto s = room(10, 10);
    single_view v;
    v.region = g::build_scene_region(s);
    g::visibility_engine e(v.region.walls, 1.0);
    e.compute({0, 0}, s.parameters, v.poly, v.parts);
    CHECK(std::abs(g::signed_area(v.poly)) == doctest::Approx(100));
    CHECK(v.on({10, 0}, {10, 10}) == doctest::Approx(10)); // far walls; near ones are seen edge-on
    e.compute({5, 0}, s.parameters, v.poly, v.parts);
    CHECK(std::abs(g::signed_area(v.poly)) == doctest::Approx(100));
    CHECK(v.on({10, 10}, {0, 10}) == doctest::Approx(10));
}

TEST_CASE("restricted areas: no standpoint and no travel but sight passes") {
    auto s = room(20, 10);
    s.restricted.push_back({g::polygon{box(8, 3, 12, 7), {}}, false, 1});
    s.parameters.grid_size = 1;
    s.fixed = {{4, 5}, {16, 5}};
    s.fixed_features = {2, 3};
    const auto geo = g::compute_scene_geometry(s);
    for (const auto& c : geo.candidates) {
        const bool inside = c.x > 8 - 0.5 && c.x < 12 + 0.5 && c.y > 3 - 0.5 && c.y < 7 + 0.5;
        CHECK_FALSE(inside);
    }
    const int a = geo.fixed[0], b = geo.fixed[1];
    CHECK(geo.routes(a, b) == doctest::Approx(2 * std::hypot(3.5, 2.5) + 5).epsilon(1e-5));
    // (4, 5) sees the whole far wall x = 20 through the restricted area.
    double far = 0;
    for (const auto& p : geo.observed[a])
        if (geo.walls[p.wall].a == g::point{20, 0}) far += p.t1 - p.t0;
    CHECK(far == doctest::Approx(10));
    CHECK(geo.uncoverable_length == doctest::Approx(0));
}

TEST_CASE("an obstacle across the room cuts P in two: the smaller piece is dropped") {
    auto s = room(20, 10);
    add_obstacle(s, box(8, -1, 9, 11)); // crosses the boundary
    const auto geo = g::compute_scene_geometry(s);
    CHECK(g::area(geo.region) == doctest::Approx(110));
    REQUIRE(geo.dropped.size() == 1);
    CHECK(g::area(geo.dropped[0]) == doctest::Approx(80));
    REQUIRE(geo.warnings.size() == 1);
    CHECK(geo.warnings[0].find("80") != std::string::npos);
    // The dropped pocket's walls (8 + 10 + 8 + 10 m) count as uncoverable.
    CHECK(geo.uncoverable_length == doctest::Approx(36));
    CHECK(geo.wall_length == doctest::Approx(36 + 42));
    for (const auto& c : geo.candidates) CHECK(c.x > 9);
}

TEST_CASE("a scene without candidates") {
    auto s = room(1, 1);
    s.parameters.clearance = 0.6;
    const auto geo = g::compute_scene_geometry(s);
    CHECK(geo.candidates.empty());
    CHECK(geo.segments.empty());
    CHECK(geo.uncoverable_length == doctest::Approx(4));
    CHECK(geo.registrability.empty());
}

TEST_CASE("parameters: nonsense values are rejected") {
    g::scene_parameters p;
    CHECK(g::check(p).empty());
    p.min_range = 70;
    CHECK_FALSE(g::check(p).empty());
    p = {};
    p.max_incidence_deg = 0;
    CHECK_FALSE(g::check(p).empty());
    p = {};
    p.grid_size = -1;
    CHECK_THROWS_AS(g::validate(p), scanplan::invalid_argument);
}

TEST_CASE("a candidate on a reflex vertex of an L-shaped room sees all of it") {
    g::scene_description s;
    s.boundary = {g::polygon{{{0, 0}, {10, 0}, {10, 5}, {5, 5}, {5, 10}, {0, 10}}, {}}, true, 0};
    single_view v;
    v.region = g::build_scene_region(s);
    g::visibility_engine e(v.region.walls, 1.0);
    e.compute({5, 5}, s.parameters, v.poly, v.parts);
    CHECK(std::abs(g::signed_area(v.poly)) == doctest::Approx(75));
    CHECK(v.on({10, 0}, {10, 5}) == doctest::Approx(5));
    CHECK(v.on({5, 10}, {0, 10}) == doctest::Approx(5));
    CHECK(v.on({0, 10}, {0, 0}) == doctest::Approx(10));
    CHECK(v.on({0, 0}, {10, 0}) == doctest::Approx(10));
}

TEST_CASE("registrability metric concept and graph") {
    struct archetype {
        bool registrable(const g::pair_observations& o) const { return o.overlap.distance < 3; }
        double weight(const g::pair_observations& o) const { return o.overlap.distance; }
    };
    struct old_style { // the former signature, on pair_overlap, no longer models the concept
        bool registrable(const g::pair_overlap& o) const { return o.distance < 3; }
        double weight(const g::pair_overlap& o) const { return o.distance; }
    };
    static_assert(g::registrability_metric<archetype>);
    static_assert(!g::registrability_metric<old_style>);
    static_assert(!g::registrability_metric<int>);
    std::vector<g::pair_overlap> pairs{{0, 1, 30, 30, 2}, {0, 2, 30, 5, 4}, {1, 2, 5, 30, 1}};
    const std::vector<g::point> candidates{{0, 0}, {2, 0}, {3, 0}};
    const auto def = g::registrability_graph(pairs, candidates, {}, {}, g::overlap_threshold_metric{20, 20});
    REQUIRE(def.size() == 1);
    CHECK(def[0].p == 0);
    CHECK(def[0].q == 1);
    CHECK(def[0].weight == 30);
    CHECK(g::registrability_graph(pairs, candidates, {}, {}, archetype{}).size() == 2);
}

TEST_CASE("a custom registrability metric through the pipeline") {
    struct distance_metric {
        bool registrable(const g::pair_observations& o) const { return g::distance(o.p_position, o.q_position) <= 3; }
        double weight(const g::pair_observations& o) const { return 1 / (1 + o.overlap.distance); }
    };
    static_assert(g::registrability_metric<distance_metric>);
    auto s = room(10, 10);
    s.parameters.grid_size = 2;
    const auto geo = g::compute_scene_geometry(s, {}, distance_metric{});
    REQUIRE(!geo.registrability.empty());
    for (const auto& e : geo.registrability) CHECK(g::distance(geo.candidates[e.p], geo.candidates[e.q]) <= 3);
}

TEST_CASE("floor faces with observe_floor: hand-computed areas of the exact arrangement") {
    auto s = room(10, 10);
    s.parameters.grid_size = 5;
    s.parameters.observe_floor = true;
    SUBCASE("one candidate at the centre: the room minus the d_min disk") {
        const auto one = g::compute_scene_geometry(s);
        REQUIRE(one.candidates.size() == 1);
        REQUIRE(one.floor_faces.size() == 1);
        CHECK(one.floor_arrangement_faces == 1);
        CHECK(one.floor_faces[0].area == doctest::Approx(100 - std::numbers::pi).epsilon(1e-9));
        CHECK(one.floor_faces[0].observers == std::vector<int>{0});
        const g::point r = one.floor_faces[0].representative;
        CHECK(g::distance(r, {5, 5}) > 1);
        CHECK((r.x > 0 && r.x < 10 && r.y > 0 && r.y < 10));
    }
    SUBCASE("two candidates 2.5 m apart: each d_min disk is seen by the other only") {
        s.fixed = {{2.5, 5}};
        s.fixed_features = {1};
        const auto two = g::compute_scene_geometry(s);
        REQUIRE(two.candidates.size() == 2);
        // Three faces are seen: by both, and the two disks; "both" contains each
        // disk's observer set, so only the disks are needed.
        CHECK(two.floor_arrangement_faces == 3);
        REQUIRE(two.floor_faces.size() == 2);
        for (const auto& f : two.floor_faces) {
            CHECK(f.area == doctest::Approx(std::numbers::pi).epsilon(1e-9));
            REQUIRE(f.observers.size() == 1);
            const g::point other = two.candidates[1 - f.observers[0]];
            CHECK(g::distance(f.representative, other) < 1); // inside the other's d_min disk
        }
    }
    SUBCASE("a column's shadow: 100 - 4 (column) - 20 (shadow trapezoid) - pi (d_min disk)") {
        add_obstacle(s, box(4, 4, 6, 6));
        s.fixed = {{5, 1}};
        s.fixed_features = {2};
        const auto geo = g::compute_scene_geometry(s);
        REQUIRE(geo.candidates.size() == 1); // (5, 5) lies in the column
        REQUIRE(geo.floor_faces.size() == 1);
        // Rays from (5, 1) past (4, 4) and (6, 4) reach y = 10 at x = 2 and 8:
        // the trapezoid (2 + 6) / 2 * 6 = 24 minus the column's 4.
        CHECK(geo.floor_faces[0].area == doctest::Approx(76 - std::numbers::pi).epsilon(1e-9));
        const g::point r = geo.floor_faces[0].representative;
        CHECK(scanplan::test_support::floor_sees(geo, {5, 1}, r));
        // Cut into a strip per curve: lines through the candidate, the column's
        // corners and the circle's centre; the pieces add up to the same area.
        g::floor_face_stats stats;
        const auto cut = g::compute_floor_faces(geo.walls, geo.candidates, geo.parameters, {}, {1, nullptr, 1}, &stats);
        CHECK(stats.strips >= 4);
        REQUIRE(cut.size() == 1);
        CHECK(cut[0].area == doctest::Approx(76 - std::numbers::pi).epsilon(1e-9));
        CHECK(cut[0].observers == std::vector<int>{0});
    }
    SUBCASE("the range cutoff: d_max = 10 inside a 100 m room") {
        auto big = room(100, 100);
        big.parameters.grid_size = 50;
        big.parameters.max_range = 10;
        big.parameters.observe_floor = true;
        const auto geo = g::compute_scene_geometry(big);
        REQUIRE(geo.candidates.size() == 1);
        REQUIRE(geo.floor_faces.size() == 1);
        CHECK(geo.floor_faces[0].area == doctest::Approx(99 * std::numbers::pi).epsilon(1e-9));
        CHECK(g::distance(geo.floor_faces[0].representative, {50, 50}) < 10);
    }
}

// --- the scene reader ------------------------------------------------------

namespace {

std::string feature(const std::string& role, const std::string& geometry, const std::string& extra = "") {
    return R"({"type":"Feature","properties":{"role":")" + role + "\"" + extra + R"(},"geometry":)" + geometry + "}";
}
std::string poly(const std::string& rings) { return R"({"type":"Polygon","coordinates":)" + rings + "}"; }
std::string collection(const std::vector<std::string>& fs, const std::string& extra = "") {
    std::string out = R"({"type":"FeatureCollection")" + extra + R"(,"features":[)";
    for (std::size_t k = 0; k < fs.size(); ++k) out += (k ? "," : "") + fs[k];
    return out + "]}";
}
const std::string square = "[[[0,0],[100,0],[100,100],[0,100],[0,0]]]";

std::string error_id(const std::string& text) {
    try {
        scanplan::io::parse_scene(text, "t.geojson");
    } catch (const scanplan::error& e) {
        return e.id();
    }
    return "";
}

} // namespace

TEST_CASE("scene reader: roles and observe flags and parameters") {
    const auto s = scanplan::io::parse_scene(collection(
        {feature("boundary", poly(square), R"(,"observe":true)"), feature("obstacle", poly("[[[10,10],[20,10],[20,20],[10,20],[10,10]]]")),
         feature("restricted", poly("[[[50,50],[60,50],[60,60],[50,60],[50,50]]]")), feature("fixed", R"({"type":"Point","coordinates":[30,30]})")},
        R"(,"parameters":{"grid_size":4,"max_range":30,"tour":"open"})"));
    CHECK(s.description.boundary.observe);
    REQUIRE(s.description.obstacles.size() == 1);
    CHECK(s.description.obstacles[0].observe);
    CHECK(s.description.restricted.size() == 1);
    CHECK(s.description.fixed.size() == 1);
    CHECK(s.description.parameters.grid_size == 4);
    CHECK(s.description.parameters.max_range == 30);
    CHECK_FALSE(s.planning.closed_tour); // the planning parameters go to scan's options
    CHECK(!s.frame.geographic);
}

TEST_CASE("scene reader: errors name the feature and the reason") {
    CHECK(error_id("{ not json") == "scanplan.parse_error.scene.json");
    CHECK(error_id(collection({feature("obstacle", poly(square))})) == "scanplan.parse_error.scene.missing_boundary");
    CHECK(error_id(collection({feature("boundary", poly("[[[0,0],[10,10],[10,0],[0,10],[0,0]]]"))})) ==
          "scanplan.parse_error.scene.invalid_ring");
    CHECK(error_id(collection({feature("boundary", poly(square)), feature("obstacle", poly("[[[200,200],[210,200],[210,210],[200,200]]]"))})) ==
          "scanplan.parse_error.scene.obstacle_outside");
    CHECK(error_id(collection({feature("boundary", poly(square)), feature("restricted", poly("[[[200,200],[210,200],[210,210],[200,200]]]"))})) ==
          "scanplan.parse_error.scene.restricted_outside");
    CHECK(error_id(collection({feature("boundary", poly(square))}, R"(,"parameters":{"min_range":5,"max_range":4})")) ==
          "scanplan.parse_error.scene.bad_parameter");
    CHECK(error_id(collection({feature("boundary", poly(square))}, R"(,"parameters":{"grid_size":0})")) ==
          "scanplan.parse_error.scene.bad_parameter");
    CHECK(error_id(collection({feature("boundary", poly(square))}, R"(,"parameters":{"max_incidence_deg":90})")) ==
          "scanplan.parse_error.scene.bad_parameter");
    CHECK(error_id(collection({feature("boundary", poly(square))}, R"(,"parameters":{"min_range":-1})")) ==
          "scanplan.parse_error.scene.bad_parameter");
    CHECK(error_id(collection({feature("boundary", poly("[[[0,0],[1e999,0],[0,1]]]"))})) == "scanplan.parse_error.scene.non_finite");
    CHECK(error_id(collection({feature("wall", poly(square))})) == "scanplan.parse_error.scene.unknown_role");
    try {
        scanplan::io::parse_scene(collection({feature("boundary", poly(square)), feature("obstacle", poly("[[[200,200],[210,200],[210,210],[200,200]]]"))}), "t.geojson");
    } catch (const scanplan::error& e) {
        CHECK(std::string(e.what()).find("feature 1") != std::string::npos);
        CHECK(std::string(e.what()).find("t.geojson") != std::string::npos);
    }
}

TEST_CASE("scene reader: repairs and merged obstacles and lon/lat") {
    // A self-touching obstacle (figure eight at a shared vertex) is split, with a warning.
    const auto s = scanplan::io::parse_scene(collection(
        {feature("boundary", poly(square)), feature("obstacle", poly("[[[10,10],[20,10],[20,20],[30,20],[30,30],[20,30],[20,20],[10,20],[10,10]]]")),
         feature("obstacle", poly("[[[15,15],[25,15],[25,25],[15,25],[15,15]]]"))}));
    CHECK(!s.warnings.empty());
    CHECK(s.description.obstacles.size() == 3);
    const auto r = g::build_scene_region(s.description);
    CHECK(r.region.holes.size() == 1); // the three overlapping squares merge into one hole
    // Lon/lat input is projected; back-projection returns the input.
    const auto geo = scanplan::io::parse_scene(collection({feature("boundary", poly("[[[7.0,50.0],[7.001,50.0],[7.001,50.001],[7.0,50.001],[7.0,50.0]]]"))}));
    CHECK(geo.frame.geographic);
    const auto& o = geo.description.boundary.shape.outer;
    CHECK(g::distance(o[0], o[1]) == doctest::Approx(0.001 * std::numbers::pi / 180 * 6371008.8 * std::cos(50 * std::numbers::pi / 180)).epsilon(1e-4));
    const auto back = geo.frame.to_scene(o[2]);
    CHECK(back[0] == doctest::Approx(7.001).epsilon(1e-12));
    CHECK(back[1] == doctest::Approx(50.001).epsilon(1e-12));
}

// --- the shipped scenes ------------------------------------------------------

namespace {

/// Independent check: walls sampled every h metres, each sample ray-tested
/// from each candidate in doubles (the definition, not the algorithm).
struct sampling_check {
    double sampled_coverable = 0, exact_coverable = 0;
    long rows = 0, row_entries = 0, row_mismatches = 0;
};

using scanplan::test_support::ray_sees;

sampling_check check_by_sampling(const g::scene_geometry& geo, double h, int row_stride) {
    sampling_check c;
    c.exact_coverable = geo.coverable_length;
    long k = 0;
    for (std::size_t w = 0; w < geo.walls.size(); ++w) {
        const auto& wl = geo.walls[w];
        if (!wl.observe) continue;
        const int n = std::max(1, static_cast<int>(std::ceil(wl.length / h)));
        const double step = wl.length / n;
        for (int i = 0; i < n; ++i) {
            const double t = (i + 0.5) * step;
            const bool want_row = (k++ % row_stride) == 0;
            std::vector<int> obs;
            for (std::size_t p = 0; p < geo.candidates.size(); ++p)
                if (ray_sees(geo, geo.candidates[p], static_cast<int>(w), t)) {
                    obs.push_back(static_cast<int>(p));
                    if (!want_row) break;
                }
            if (!obs.empty()) c.sampled_coverable += step;
            if (!want_row) continue;
            const g::wall_segment* seg = nullptr;
            for (const auto& s : geo.segments)
                if (s.wall == static_cast<int>(w) && s.t0 <= t && t <= s.t1) seg = &s;
            std::vector<int> exact = seg ? seg->observers : std::vector<int>{};
            std::vector<int> diff;
            std::set_symmetric_difference(obs.begin(), obs.end(), exact.begin(), exact.end(), std::back_inserter(diff));
            ++c.rows;
            c.row_entries += static_cast<long>(std::max(obs.size(), exact.size()));
            c.row_mismatches += static_cast<long>(diff.size());
        }
    }
    return c;
}

void check_scene(const std::string& name, int expected_candidates) {
    const auto geo = scanplan::test::shipped_geometry(name);
    CHECK(std::abs(static_cast<int>(geo.candidates.size()) - expected_candidates) <= expected_candidates / 100);
    CHECK(geo.wall_length > 0);
    CHECK(geo.coverable_length + geo.uncoverable_length == doctest::Approx(geo.wall_length));
    CHECK(!geo.segments.empty());
    CHECK(!geo.registrability.empty());
    for (const auto& seg : geo.segments) CHECK_FALSE(seg.observers.empty());
    CHECK(geo.routes.distance.size() == geo.candidates.size() * geo.candidates.size());
}

} // namespace

TEST_CASE("shipped scenes load and compute: the smaller ones") {
    check_scene("mlstruct_302", 543);
    check_scene("mlstruct_748", 654);
    check_scene("waterloo_a", 468);
    check_scene("waterloo_c", 652);
    check_scene("bavaria_block", 639);
}

TEST_CASE("independent sampling check of coverage on waterloo_c and mlstruct_302") {
    for (std::string name : {"waterloo_c", "mlstruct_302"}) {
        CAPTURE(name);
        const auto geo = scanplan::test::shipped_geometry(name);
        const auto c = check_by_sampling(geo, 0.05, 23);
        CHECK(c.sampled_coverable == doctest::Approx(c.exact_coverable).epsilon(0.005));
        CHECK(c.rows > 100);
        CHECK(static_cast<double>(c.row_mismatches) <= 0.005 * static_cast<double>(c.row_entries));
        MESSAGE(name << ": coverable exact " << c.exact_coverable << " m, sampled " << c.sampled_coverable << " m; rows " << c.rows
                     << ", entries " << c.row_entries << ", mismatches " << c.row_mismatches);
    }
}

TEST_SUITE("long") {
    TEST_CASE("shipped scenes load and compute: the large ones") {
        check_scene("mlstruct_848", 1314);
        check_scene("delft_oldtown", 2554);
    }
    TEST_CASE("brute-force check of the uncoverable parts and of segment rows (delft_oldtown)") {
        const auto geo = scanplan::test::shipped_geometry("delft_oldtown");
        long seen = 0;
        for (const auto& u : geo.uncoverable)
            for (std::size_t p = 0; p < geo.candidates.size(); ++p) seen += ray_sees(geo, geo.candidates[p], u.wall, 0.5 * (u.t0 + u.t1));
        CHECK(seen == 0);
        long entries = 0, mismatches = 0;
        for (std::size_t k = 0; k < geo.segments.size(); k += 97) {
            const auto& s = geo.segments[k];
            std::vector<int> obs;
            for (std::size_t p = 0; p < geo.candidates.size(); ++p)
                if (ray_sees(geo, geo.candidates[p], s.wall, 0.5 * (s.t0 + s.t1))) obs.push_back(static_cast<int>(p));
            std::vector<int> diff;
            std::set_symmetric_difference(obs.begin(), obs.end(), s.observers.begin(), s.observers.end(), std::back_inserter(diff));
            entries += static_cast<long>(s.observers.size());
            mismatches += static_cast<long>(diff.size());
        }
        CHECK(static_cast<double>(mismatches) <= 0.005 * static_cast<double>(entries));
        MESSAGE("delft_oldtown: " << geo.uncoverable.size() << " uncoverable parts confirmed; rows: " << entries << " entries, " << mismatches << " mismatches");
    }
    TEST_CASE("independent sampling check of coverage on bavaria_block and mlstruct_748") {
        for (std::string name : {"bavaria_block", "mlstruct_748"}) {
            CAPTURE(name);
            const auto geo = scanplan::test::shipped_geometry(name);
            const auto c = check_by_sampling(geo, 0.05, 23);
            CHECK(c.sampled_coverable == doctest::Approx(c.exact_coverable).epsilon(0.005));
            CHECK(static_cast<double>(c.row_mismatches) <= 0.005 * static_cast<double>(c.row_entries));
        }
    }
}
