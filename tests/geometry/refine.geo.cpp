// Off-grid refinement: a corridor whose refined optimum is known by hand, and
// refined plans on real scenes re-checked by a fresh pipeline run and ray tests.
#include <doctest/doctest.h>

#include "../support/independent_checks.hpp"
#include "../support/shipped_scenes.hpp"

#include <scanplan/geometry/compute_scene_geometry.hpp>
#include <scanplan/graph/algorithms.hpp>
#include <scanplan/survey_io/scene.hpp>
#include <scanplan/refine/refine_plan.hpp>
#include <scanplan/scan/planner.hpp>

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <set>
#include <string>
#include <vector>

using namespace scanplan;
namespace g = scanplan::geometry;

namespace {

/// A 30 x 4 m corridor, range 12 m, incidence 80 degrees, grid 2 m.
g::scene_description corridor() {
    g::scene_description d;
    d.boundary.shape.outer = {{0, 0}, {30, 0}, {30, 4}, {0, 4}};
    d.boundary.observe = true;
    d.boundary.feature = 0;
    auto& p = d.parameters;
    p.grid_size = 2, p.min_range = 0.5, p.max_range = 12, p.max_incidence_deg = 80;
    p.min_wall_overlap = 5, p.min_floor_overlap = 5, p.clearance = 0.5;
    return d;
}

/// The refined plan checked from the scene's definition, by a second pipeline
/// run with the refined positions as fixed standpoints and by ray tests.
void check_refined(const g::scene_description& desc, const g::scene_geometry& geo, const scan::plan& p,
                   double grid_tour, double radius) {
    REQUIRE(p.refined);
    const auto& r = *p.refined;
    const std::size_t n = p.standpoints.size();
    REQUIRE(r.positions.size() == n);
    REQUIRE(r.moved.size() == n);
    CHECK(r.tour_length_grid == doctest::Approx(grid_tour).epsilon(1e-9));
    CHECK(p.tour_length <= grid_tour + 1e-9); // never longer
    for (std::size_t k = 0; k < n; ++k) {
        const g::point c = geo.candidates[static_cast<std::size_t>(p.standpoints[k])];
        CHECK(g::distance(r.positions[k], c) <= radius + 1e-9);
        if (!r.moved[k]) CHECK(r.positions[k] == c);
        if (std::find(geo.fixed.begin(), geo.fixed.end(), p.standpoints[k]) != geo.fixed.end()) CHECK(!r.moved[k]);
    }
    // The scene again, with the refined positions as its fixed standpoints
    // (after the grid points, whose ids stay those of geo).
    REQUIRE(desc.fixed.empty());
    g::scene_description again = desc;
    again.fixed = r.positions;
    again.fixed_features.assign(n, -1);
    const g::scene_geometry geo2 = g::compute_scene_geometry(again);
    REQUIRE(geo2.fixed.size() == n);
    std::vector<char> is_standpoint(geo2.candidates.size(), 0);
    for (int f : geo2.fixed) is_standpoint[static_cast<std::size_t>(f)] = 1;
    // Coverage: every wall piece a grid candidate observes is observed by a
    // standpoint (exactly, and by a ray test at its midpoint).
    double missed_exact = 0, missed_ray = 0, coverable = 0;
    for (const auto& s : geo2.segments) {
        const bool grid_coverable = std::any_of(s.observers.begin(), s.observers.end(), [&](int v) {
            return static_cast<std::size_t>(v) < geo.candidates.size() && geo2.candidates[v] == geo.candidates[v];
        });
        if (!grid_coverable) continue;
        coverable += s.length;
        if (std::none_of(s.observers.begin(), s.observers.end(), [&](int v) { return is_standpoint[v] != 0; }))
            missed_exact += s.length;
        const double t = 0.5 * (s.t0 + s.t1);
        if (std::none_of(r.positions.begin(), r.positions.end(), [&](g::point q) { return test_support::ray_sees(geo2, q, s.wall, t); }))
            missed_ray += s.length;
    }
    CHECK(coverable == doctest::Approx(geo.coverable_length).epsilon(1e-6));
    CHECK(missed_exact == 0.0);
    CHECK(missed_ray <= 0.005 * coverable);
    // Registration: the links are exactly the registrable standpoint pairs (the spec's rule), and connected.
    auto at = [&](int candidate) {
        const auto k = static_cast<std::size_t>(std::find(p.standpoints.begin(), p.standpoints.end(), candidate) - p.standpoints.begin());
        REQUIRE(k < n);
        return geo2.fixed[k];
    };
    std::set<std::pair<int, int>> links, registrable;
    for (const auto& l : p.registration) links.insert({std::min(at(l.a), at(l.b)), std::max(at(l.a), at(l.b))});
    for (const auto& o : geo2.overlaps)
        if (is_standpoint[o.p] && is_standpoint[o.q] && o.wall >= desc.parameters.min_wall_overlap &&
            o.floor >= desc.parameters.min_floor_overlap)
            registrable.insert({o.p, o.q});
    CHECK(links == registrable);
    std::vector<graph::weighted_edge> edges;
    for (auto [a, b] : links) edges.push_back({a, b, 1.0});
    int components = 0;
    for (const auto& c : graph::components(static_cast<int>(geo2.candidates.size()), edges, 0.5))
        if (std::any_of(c.begin(), c.end(), [&](int v) { return is_standpoint[v] != 0; })) ++components;
    CHECK(components == 1);
    // Route: the legs join the positions in order, stay in the free space and add up.
    REQUIRE(r.legs.size() == (p.closed_tour && n > 1 ? n : n - 1));
    double length = 0;
    for (std::size_t k = 0; k < r.legs.size(); ++k) {
        const auto& leg = r.legs[k];
        REQUIRE(leg.size() >= 2);
        CHECK(g::distance(leg.front(), r.positions[k]) < 1e-9);
        CHECK(g::distance(leg.back(), r.positions[(k + 1) % n]) < 1e-9);
        CHECK(test_support::in_free_space(geo, leg));
        length += test_support::polyline_length(leg);
    }
    CHECK(p.tour_length == doctest::Approx(length).epsilon(1e-9));
}

} // namespace

TEST_CASE("refinement in a corridor reaches the optimum computed by hand and never passes it") {
    // A standpoint at (a, 2) sees both long walls for |x - a| <= 2 tan 80 deg
    // (incidence) within 12 m (range). The west one must see x = 0, the east
    // one x = 30: a <= 2 tan 80 = 11.343, b >= 30 - 11.343. On the 2 m grid the
    // best are a = 10, b = 20 (closed tour 20 m, OneStep's optimum); off the
    // grid 2 (b - a) = 14.630 m.
    const auto desc = corridor();
    const auto geo = g::compute_scene_geometry(desc);
    scan::plan_options one;
    one.method = scan::plan_method::onestep;
    const scan::plan grid = scan::solve_plan(geo, one);
    REQUIRE(grid.optimal);
    REQUIRE(grid.standpoints.size() == 2);
    CHECK(grid.tour_length == doctest::Approx(20.0));
    std::set<double> xs;
    for (int c : grid.standpoints) xs.insert(geo.candidates[c].x);
    CHECK(xs == std::set<double>{10.0, 20.0});
    scan::plan p = grid;
    refine::refine_options opt;
    opt.evaluations = 200;
    opt.passes = 4;
    const auto report = refine::refine_plan(p, geo, g::overlap_threshold_metric::from(desc.parameters), opt);
    const double reach = 2 * std::tan(80 * std::numbers::pi / 180), best = 2 * (30 - 2 * reach);
    CHECK(report.tour_before == doctest::Approx(20.0));
    CHECK(report.moved == 2);
    CHECK(p.tour_length >= best - 1e-6); // the constraints hold: nothing beats the true optimum
    CHECK(p.tour_length <= best + 0.05);
    check_refined(desc, geo, p, 20.0, desc.parameters.grid_size);
}

TEST_CASE("refinement with a radius too small to matter, and with fixed standpoints, moves nothing it may not") {
    const auto desc = corridor();
    const auto geo = g::compute_scene_geometry(desc);
    scan::plan_options one;
    one.method = scan::plan_method::onestep;
    scan::plan p = scan::solve_plan(geo, one);
    REQUIRE(p.standpoints.size() == 2);
    const auto links = p.registration.size();
    refine::refine_options tiny;
    tiny.radius = 1e-9;
    refine::refine_plan(p, geo, g::overlap_threshold_metric::from(desc.parameters), tiny);
    REQUIRE(p.refined);
    CHECK(std::count(p.refined->moved.begin(), p.refined->moved.end(), 1) == 0);
    CHECK(p.tour_length == doctest::Approx(20.0));
    CHECK(p.registration.size() == links);
    // Both standpoints fixed at the grid optimum: refinement must leave them.
    auto fixed = desc;
    fixed.fixed = {{10, 2}, {20, 2}};
    fixed.fixed_features = {1, 2};
    const auto geo_fixed = g::compute_scene_geometry(fixed);
    scan::plan q = scan::solve_plan(geo_fixed, one);
    REQUIRE(q.standpoints.size() == 2);
    refine::refine_plan(q, geo_fixed, g::overlap_threshold_metric::from(fixed.parameters), {});
    REQUIRE(q.refined);
    CHECK(std::count(q.refined->moved.begin(), q.refined->moved.end(), 1) == 0);
    CHECK(q.tour_length == doctest::Approx(20.0));
}

namespace {

void check_refined_scenes(std::initializer_list<const char*> names, double time_limit) {
    for (const char* name : names) {
        const std::string scene_name = name;
        CAPTURE(scene_name);
        const auto desc = test::shipped_scene(name);
        const auto geo = g::compute_scene_geometry(desc);
        scan::plan_options o;
        o.lim.time = budget::after_seconds(time_limit);
        scan::plan p = scan::solve_plan(geo, o);
        REQUIRE(!p.standpoints.empty());
        const double grid = p.tour_length;
        const auto report = refine::refine_plan(p, geo, g::overlap_threshold_metric::from(desc.parameters), {});
        MESSAGE(std::string(name) << ": " << grid << " m -> " << p.tour_length << " m, " << report.moved << " moved, "
                     << report.evaluations << " evaluations, " << report.seconds << " s");
        CHECK(p.tour_length < grid); // these grids leave room: each moved standpoint shortened its legs
        check_refined(desc, geo, p, grid, desc.parameters.grid_size);
    }
}

} // namespace

TEST_CASE("refined TwoStep plans on waterloo_a and waterloo_c pass the independent checks and are shorter") {
    check_refined_scenes({"waterloo_a", "waterloo_c"}, 30.0);
}

TEST_SUITE("long") {
    TEST_CASE("refined TwoStep plans on the other real scenes of up to 660 candidates pass the independent checks") {
        check_refined_scenes({"mlstruct_302", "mlstruct_748", "bavaria_block"}, 60.0);
    }
}
