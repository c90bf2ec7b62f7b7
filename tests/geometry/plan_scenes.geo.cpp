// Plans on the shipped real scenes, checked independently of the planner:
// coverage by ray tests, registrable connected networks, routes in the free space.
#include <doctest/doctest.h>

#include "../support/independent_checks.hpp"
#include "../support/plan_checks.hpp"
#include "../support/shipped_scenes.hpp"

#include <scanplan/geometry/compute_scene_geometry.hpp>
#include <scanplan/survey_io/scene.hpp>
#include <scanplan/scan/detail/coverage_rows.hpp>
#include <scanplan/scan/planner.hpp>

#include <algorithm>
#include <initializer_list>
#include <map>
#include <string>
#include <tuple>
#include <vector>

using namespace scanplan;
namespace g = scanplan::geometry;

namespace {

const g::scene_geometry& scene(const std::string& name) {
    static std::map<std::string, g::scene_geometry> cache;
    auto it = cache.find(name);
    if (it == cache.end()) {
        it = cache.emplace(name, test::shipped_geometry(name)).first;
    }
    return it->second;
}

/// Every property a plan must have, checked from the scene's definition (test_support::plan_violations).
void check_plan(const g::scene_geometry& geo, const scan::plan& p, int redundancy, bool closed) {
    const std::vector<std::string> bad = test_support::plan_violations(geo, p, redundancy, closed);
    for (const auto& b : bad) MESSAGE(b);
    CHECK(bad.empty());
}

/// Every method with each redundancy. LocalSearch and OneStep start from this
/// TwoStep plan, as solve_plan runs them from their own: each is a valid plan
/// and never worse than its start (fewer standpoints, or as many and a tour
/// no longer). Compared with separate solve_plan runs instead, an unproven
/// count could differ, since OneStep's own TwoStep has half the time.
void check_methods(const std::string& name, double time_limit, std::initializer_list<int> redundancies) {
    const auto& geo = scene(name);
    auto no_worse = [](const scan::plan& p, const scan::plan& start) {
        CHECK(p.standpoints.size() <= start.standpoints.size());
        if (p.standpoints.size() == start.standpoints.size()) CHECK(p.tour_length <= start.tour_length + 1e-6);
        if (start.optimal) CHECK(p.standpoints.size() == start.standpoints.size());
        if (p.optimal) CHECK(p.gap <= 1e-4);
    };
    for (int k : redundancies) {
        CAPTURE(name);
        CAPTURE(k);
        scan::plan_options opt;
        opt.redundancy = k;
        const auto with_limit = [&] { // each solve its own time_limit seconds
            scan::plan_options o = opt;
            o.lim.time = budget::after_seconds(time_limit);
            return o;
        };
        const scan::plan two = scan::solve_plan(geo, with_limit());
        REQUIRE(!two.standpoints.empty());
        check_plan(geo, two, k, true);
        const scan::plan ls = scan::solve_local_search(geo, with_limit(), &two);
        const scan::plan one = scan::solve_one_step(geo, with_limit(), &two);
        const scan::plan ls_one = scan::solve_one_step(geo, with_limit(), &ls); // what ls+onestep runs
        for (const auto& [method, p, start] : {std::tuple{"localsearch", &ls, &two}, std::tuple{"onestep", &one, &two},
                                               std::tuple{"ls+onestep", &ls_one, &ls}}) {
            CAPTURE(std::string(method));
            check_plan(geo, *p, k, true);
            no_worse(*p, *start);
        }
    }
}

} // namespace

TEST_CASE("plans on waterloo_a: every method and redundancy 1, 2 and 3 pass the independent checks") {
    check_methods("waterloo_a", 20.0, {1, 2, 3});
}

TEST_CASE("the independent plan checks reject broken plans") {
    // plan_violations must be able to fail: each defect, made on a valid TwoStep plan, is named.
    const auto& geo = scene("waterloo_a");
    scan::plan_options opt;
    opt.lim.time = budget::after_seconds(20.0);
    const scan::plan good = scan::solve_plan(geo, opt);
    REQUIRE(test_support::plan_violations(geo, good, 1, true).empty());
    auto named = [&](const scan::plan& p, const std::string& what) {
        const auto bad = test_support::plan_violations(geo, p, what == "redundancy 5" ? 5 : 1, true);
        CAPTURE(what);
        CHECK(std::any_of(bad.begin(), bad.end(), [&](const std::string& b) { return b.find(what) != std::string::npos; }));
    };
    scan::plan longer = good;
    longer.tour_length += 1.0;
    named(longer, "tour length");
    scan::plan unlinked = good;
    unlinked.registration.pop_back();
    named(unlinked, "registration");
    scan::plan twice = good;
    twice.standpoints.push_back(twice.standpoints.front());
    named(twice, "visited twice");
    scan::plan fewer = good; // a standpoint left out: some wall it alone observed, or its links, go missing
    fewer.standpoints.erase(fewer.standpoints.begin());
    CHECK_FALSE(test_support::plan_violations(geo, fewer, 1, true).empty());
    named(good, "redundancy 5"); // not what a redundancy-1 plan of waterloo_a has
}

TEST_CASE("the default and paper formulations agree on waterloo_c's fewest standpoints") {
    const auto& geo = scene("waterloo_c");
    scan::plan_options def, paper;
    paper.formulation = scan::plan_formulation::paper;
    def.lim.time = budget::after_seconds(60.0);
    const scan::plan a = scan::solve_plan(geo, def);
    paper.lim.time = budget::after_seconds(60.0);
    const scan::plan b = scan::solve_plan(geo, paper);
    REQUIRE(a.optimal);
    check_plan(geo, a, 1, true);
    check_plan(geo, b, 1, true);
    if (b.optimal) {
        CHECK(a.standpoints.size() == b.standpoints.size());
    } else { // the weaker flow formulation may stop at the limit: it must not beat the proven optimum
        CHECK(b.standpoints.size() >= a.standpoints.size());
        CHECK(b.bound_standpoints <= a.standpoints.size() + 1e-6);
    }
}

TEST_CASE("open routes on waterloo_c: TwoStep and LocalSearch paths") {
    const auto& geo = scene("waterloo_c");
    scan::plan_options opt;
    opt.closed_tour = false;
    opt.lim.time = budget::after_seconds(30.0);
    const scan::plan two = scan::solve_plan(geo, opt);
    check_plan(geo, two, 1, false);
    opt.method = scan::plan_method::localsearch;
    opt.lim.time = budget::after_seconds(30.0);
    const scan::plan ls = scan::solve_plan(geo, opt);
    check_plan(geo, ls, 1, false);
    CHECK(ls.standpoints.size() <= two.standpoints.size());
    CHECK(ls.tour_length <= two.tour_length + 1e-6);
}

TEST_SUITE("long") {
    TEST_CASE("plans on the other real scenes of up to 660 candidates pass the independent checks") {
        for (const char* name : {"waterloo_c", "mlstruct_302", "mlstruct_748", "bavaria_block"})
            check_methods(name, 60.0, {1, 2});
    }
}

TEST_CASE("observe_floor on small_office: the floor faces and the plans, checked by direct sight tests") {
    auto scene_in = io::read_scene(test::data_path("../../examples/scenes/small_office.geojson")).description;
    scene_in.parameters.observe_floor = true;
    const g::scene_geometry geo = g::compute_scene_geometry(scene_in);
    REQUIRE(!geo.floor_faces.empty());
    CHECK(geo.floor_arrangement_faces >= geo.floor_faces.size());
    auto seen_by = [&](g::point x) {
        std::vector<int> s;
        for (int p = 0; p < static_cast<int>(geo.candidates.size()); ++p)
            if (test_support::floor_sees(geo, geo.candidates[p], x)) s.push_back(p);
        return s;
    };
    double x0 = geo.region.outer[0].x, x1 = x0, y0 = geo.region.outer[0].y, y1 = y0;
    for (const auto& v : geo.region.outer) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
    std::vector<std::vector<int>> samples; // the observers of floor points on a skewed grid
    for (double y = y0 + 0.0731; y < y1; y += 0.2137)
        for (double x = x0 + 0.0419; x < x1; x += 0.1973) {
            auto s = seen_by({x, y});
            if (!s.empty()) samples.push_back(std::move(s));
        }
    REQUIRE(samples.size() > 1000);
    auto check_faces = [&](const std::vector<g::floor_face>& faces) {
        // Each face's representative is seen by exactly its observers. Faces thinner
        // than double rounding (exact slivers where a d_min circle nearly passes
        // through a corner) have no representable interior point: checked from 1e-6 m^2.
        int wrong = 0, checked = 0;
        for (const auto& f : faces) {
            CHECK(f.area > -1e-12);
            if (f.area < 1e-6) continue;
            ++checked;
            if (seen_by(f.representative) != f.observers) ++wrong;
        }
        CHECK(checked >= 0.95 * static_cast<double>(faces.size()));
        CHECK(wrong == 0);
        // Every sample's requirement is implied by some face's row.
        int unimplied = 0;
        for (const auto& s : samples)
            if (std::none_of(faces.begin(), faces.end(), [&](const g::floor_face& f) {
                    return std::includes(s.begin(), s.end(), f.observers.begin(), f.observers.end());
                }))
                ++unimplied;
        CHECK(unimplied == 0);
    };
    g::floor_face_stats one_strip, many_strips;
    const auto whole = g::compute_floor_faces(geo.walls, geo.candidates, geo.parameters, {}, {0, nullptr, 1u << 30}, &one_strip);
    CHECK(one_strip.strips == 1);
    check_faces(whole);
    // Cut into vertical strips (faces split at exact lines): the same rows once implied ones are dropped.
    const auto cut = g::compute_floor_faces(geo.walls, geo.candidates, geo.parameters, {}, {0, nullptr, 60}, &many_strips);
    CHECK(many_strips.strips >= 8);
    check_faces(cut);
    auto rows = [](const std::vector<g::floor_face>& faces) {
        std::vector<std::vector<int>> r;
        for (const auto& f : faces) r.push_back(f.observers);
        return scan::detail::reduced_rows(r);
    };
    CHECK(rows(whole) == rows(cut));
    CHECK(rows(whole) == rows(geo.floor_faces));
    // Plans with observe_floor see every sample, and need at least the wall-only plan's standpoints.
    scan::plan_options opt;
    opt.lim.time = budget::after_seconds(60);
    g::scene_geometry walls_only = geo;
    walls_only.floor_faces.clear();
    const scan::plan base = scan::solve_plan(walls_only, opt);
    for (const char* method : {"twostep", "onestep"}) {
        CAPTURE(method);
        opt.method = scan::parse_method(method);
        opt.lim.time = budget::after_seconds(60);
        const scan::plan p = scan::solve_plan(geo, opt);
        check_plan(geo, p, 1, true);
        std::vector<char> on(geo.candidates.size(), 0);
        for (int v : p.standpoints) on[v] = 1;
        int missed = 0;
        for (const auto& s : samples)
            if (std::none_of(s.begin(), s.end(), [&](int v) { return on[v] != 0; })) ++missed;
        CHECK(missed == 0);
        if (p.optimal && base.optimal) CHECK(p.standpoints.size() >= base.standpoints.size());
    }
}
