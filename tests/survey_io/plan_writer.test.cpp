// Tests of the plan writers (survey_io/plan_writer.hpp, survey_io/plan_svg.hpp) on a tiny
// hand-built scene_geometry: every feature role, property and summary key of
// the spec, infeasible plans, the SVG drawing and the atomic file write.
#include <doctest/doctest.h>

#include "../support/temp_dir.hpp"

#include <scanplan/survey_io/plan_svg.hpp>
#include <scanplan/survey_io/plan_writer.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

namespace {

using scanplan::geometry::point;
namespace io = scanplan::io;
namespace geo = scanplan::geometry;

/// A 10 x 10 room, three candidates, one routing corner, two coverable
/// segments and one uncoverable one.
geo::scene_geometry tiny_geometry() {
    geo::scene_geometry g;
    g.region.outer = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
    const point c[4] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
    for (int k = 0; k < 4; ++k) g.walls.push_back({c[k], c[(k + 1) % 4], 10.0, 0, 0, true});
    g.candidates = {{2, 2}, {8, 2}, {5, 6}};
    g.fixed = {2};
    geo::wall_segment s0;
    s0.wall = 0, s0.t0 = 0, s0.t1 = 10, s0.a = {0, 0}, s0.b = {10, 0}, s0.length = 10, s0.observers = {0, 1};
    geo::wall_segment s1;
    s1.wall = 1, s1.t0 = 0, s1.t1 = 5, s1.a = {10, 0}, s1.b = {10, 5}, s1.length = 5, s1.observers = {2};
    g.segments = {s0, s1};
    geo::wall_segment u;
    u.wall = 2, u.t0 = 0, u.t1 = 3, u.a = {10, 10}, u.b = {7, 10}, u.length = 3;
    g.uncoverable = {u};
    g.wall_length = 40, g.coverable_length = 15, g.uncoverable_length = 3;
    g.overlaps = {{0, 1, 30, 30, 6}, {0, 2, 15, 5, 5}, {1, 2, 10, 25, 5}};
    g.registrability = {{0, 1, 1.0, 30, 30}, {0, 2, 1.0, 25, 25}, {1, 2, 1.0, 25, 25}};
    // Routes: 0 -> 1 bends at the corner (5, 1); the other legs are straight.
    auto& r = g.routes;
    r.candidates = g.candidates;
    r.corners = {{5, 1}};
    r.corner_distance = {0.0};
    r.corner_next = {-1};
    r.corners_seen = {{0}, {0}, {0}};
    r.distance.assign(9, 0.0);
    r.last_corner.assign(9, -1);
    for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) r.distance[a * 3 + b] = geo::distance(g.candidates[a], g.candidates[b]);
    r.last_corner[0 * 3 + 1] = 0;
    r.last_corner[1 * 3 + 0] = 0;
    r.distance[1] = r.distance[3] = geo::distance({2, 2}, {5, 1}) + geo::distance({5, 1}, {8, 2});
    return g;
}

scanplan::scan::plan tiny_plan() {
    scanplan::scan::plan p;
    p.method = scanplan::scan::plan_method::onestep;
    p.status = scanplan::termination::optimal;
    p.standpoints = {0, 1, 2};
    p.registration = {{0, 1, 30, 30}, {1, 2, 25, 25}};
    p.tour_length = 21.5;
    p.closed_tour = true;
    p.optimal = true;
    p.gap = 0;
    p.bound_standpoints = 3;
    p.bound_tour_length = 21.5;
    p.redundancy = 1;
    p.nodes = 7;
    p.time_s = 0.25;
    return p;
}

/// The scene frame of the tests: scene = local + (1000, 2000).
std::array<double, 2> shift(point p) { return {p.x + 1000, p.y + 2000}; }

struct frame_like {
    std::array<double, 2> to_scene(point p) const { return shift(p); }
};
struct scene_like {
    frame_like frame;
};

nlohmann::json params() { return {{"grid_size", 2.0}, {"redundancy", 1}, {"tour", "closed"}}; }

nlohmann::json write(const scanplan::scan::plan& p, const geo::scene_geometry& g) {
    std::ostringstream s;
    io::write_plan_geojson(s, p, g, shift, params());
    return nlohmann::json::parse(s.str());
}

std::vector<nlohmann::json> with_role(const nlohmann::json& fc, const std::string& role) {
    std::vector<nlohmann::json> out;
    for (const auto& f : fc["features"])
        if (f["properties"]["role"] == role) out.push_back(f);
    return out;
}

void check_position(const nlohmann::json& c, double x, double y) {
    REQUIRE(c.is_array());
    REQUIRE(c.size() == 2);
    CHECK(c[0].get<double>() == doctest::Approx(x + 1000));
    CHECK(c[1].get<double>() == doctest::Approx(y + 2000));
}

const char* const summary_keys[] = {"method", "standpoints", "tour_length", "optimal", "gap", "bound_standpoints",
                                    "bound_tour_length", "redundancy", "candidates", "registrability_edges",
                                    "uncoverable_length", "time_s", "nodes", "parameters", "status"};

} // namespace

TEST_CASE("plan GeoJSON: every role, property and summary key of the spec") {
    const auto g = tiny_geometry();
    const auto j = write(tiny_plan(), g);
    CHECK(j["type"] == "FeatureCollection");
    for (const auto& f : j["features"]) {
        CHECK(f["type"] == "Feature");
        CHECK(f["geometry"].contains("type"));
        CHECK(f["geometry"].contains("coordinates"));
    }

    const auto sp = with_role(j, "standpoint");
    REQUIRE(sp.size() == 3);
    for (std::size_t k = 0; k < 3; ++k) {
        CHECK(sp[k]["geometry"]["type"] == "Point");
        CHECK(sp[k]["properties"]["order"] == k);
        const int id = sp[k]["properties"]["id"];
        CHECK(id == tiny_plan().standpoints[k]);
        check_position(sp[k]["geometry"]["coordinates"], g.candidates[id].x, g.candidates[id].y);
    }

    const auto route = with_role(j, "route");
    REQUIRE(route.size() == 1);
    CHECK(route[0]["geometry"]["type"] == "LineString");
    CHECK(route[0]["properties"]["length"].get<double>() == doctest::Approx(21.5));
    const auto& rc = route[0]["geometry"]["coordinates"];
    REQUIRE(rc.size() == 5); // 0, corner, 1, 2, back to 0
    check_position(rc[0], 2, 2);
    check_position(rc[1], 5, 1);
    check_position(rc[2], 8, 2);
    check_position(rc[3], 5, 6);
    check_position(rc[4], 2, 2);

    const auto reg = with_role(j, "registration");
    REQUIRE(reg.size() == 2);
    CHECK(reg[0]["geometry"]["type"] == "LineString");
    CHECK(reg[0]["geometry"]["coordinates"].size() == 2);
    CHECK(reg[1]["properties"]["a"] == 1);
    CHECK(reg[1]["properties"]["b"] == 2);
    CHECK(reg[1]["properties"]["wall_overlap"].get<double>() == doctest::Approx(25));
    CHECK(reg[1]["properties"]["floor_overlap"].get<double>() == doctest::Approx(25));
    check_position(reg[1]["geometry"]["coordinates"][0], 8, 2);
    check_position(reg[1]["geometry"]["coordinates"][1], 5, 6);

    const auto cand = with_role(j, "candidate");
    REQUIRE(cand.size() == 1);
    CHECK(cand[0]["geometry"]["type"] == "MultiPoint");
    REQUIRE(cand[0]["geometry"]["coordinates"].size() == 3);
    for (int c = 0; c < 3; ++c) check_position(cand[0]["geometry"]["coordinates"][c], g.candidates[c].x, g.candidates[c].y);

    const auto unc = with_role(j, "uncoverable");
    REQUIRE(unc.size() == 1);
    CHECK(unc[0]["geometry"]["type"] == "MultiLineString");
    REQUIRE(unc[0]["geometry"]["coordinates"].size() == 1);
    check_position(unc[0]["geometry"]["coordinates"][0][0], 10, 10);
    check_position(unc[0]["geometry"]["coordinates"][0][1], 7, 10);
    CHECK(with_role(j, "conflict").empty());

    std::set<std::string> roles;
    for (const auto& f : j["features"]) roles.insert(f["properties"]["role"].get<std::string>());
    CHECK(roles == std::set<std::string>{"standpoint", "route", "registration", "candidate", "uncoverable"});

    const auto& s = j["summary"];
    for (const char* key : summary_keys) CHECK_MESSAGE(s.contains(key), key);
    CHECK(s["method"] == "onestep");
    CHECK(s["standpoints"] == 3);
    CHECK(s["tour_length"].get<double>() == doctest::Approx(21.5));
    CHECK(s["optimal"] == true);
    CHECK(s["gap"].get<double>() == 0.0);
    CHECK(s["bound_standpoints"].get<double>() == 3);
    CHECK(s["bound_tour_length"].get<double>() == doctest::Approx(21.5));
    CHECK(s["redundancy"] == 1);
    CHECK(s["candidates"] == 3);
    CHECK(s["registrability_edges"] == 3);
    CHECK(s["uncoverable_length"].get<double>() == doctest::Approx(3));
    CHECK(s["time_s"].get<double>() == doctest::Approx(0.25));
    CHECK(s["nodes"] == 7);
    CHECK(s["parameters"] == params());
    CHECK(s["status"] == "optimal");
    CHECK_FALSE(s.contains("feasible_overlaps"));
}

TEST_CASE("plan GeoJSON: open tours, no uncoverable walls, io::scene-like frames") {
    auto g = tiny_geometry();
    g.uncoverable.clear();
    g.uncoverable_length = 0;
    auto p = tiny_plan();
    p.closed_tour = false;
    std::ostringstream a, b;
    io::write_plan_geojson(a, p, g, scene_like{}, params());
    io::write_plan_geojson(b, p, g, frame_like{}, params());
    CHECK(a.str() == b.str());
    const auto j = nlohmann::json::parse(a.str());
    CHECK(with_role(j, "uncoverable").empty());
    const auto route = with_role(j, "route");
    REQUIRE(route.size() == 1);
    const auto& rc = route[0]["geometry"]["coordinates"];
    REQUIRE(rc.size() == 4); // 0, corner, 1, 2
    check_position(rc[3], 5, 6);

    // Without routes the legs are straight.
    g.routes = {};
    p.closed_tour = true;
    const auto j2 = write(p, g);
    CHECK(with_role(j2, "route")[0]["geometry"]["coordinates"].size() == 4);

    // One standpoint: a valid (two-position) LineString.
    p.standpoints = {2};
    p.registration.clear();
    const auto j3 = write(p, g);
    CHECK(with_role(j3, "route")[0]["geometry"]["coordinates"].size() == 2);
    CHECK(j3["summary"]["standpoints"] == 1);
}

TEST_CASE("plan GeoJSON: an infeasible plan has no standpoints, a reason, a conflict and feasible overlaps") {
    auto g = tiny_geometry();
    // Only 0 - 1 registrable: candidate 2 alone sees the second segment.
    g.registrability = {{0, 1, 1.0, 30, 30}};
    g.fixed.clear();
    scanplan::scan::plan p;
    p.method = scanplan::scan::plan_method::twostep;
    p.status = scanplan::termination::infeasible;
    const auto j = write(p, g);
    CHECK(with_role(j, "standpoint").empty());
    CHECK(with_role(j, "route").empty());
    CHECK(with_role(j, "registration").empty());
    CHECK(with_role(j, "candidate").size() == 1);
    CHECK(with_role(j, "uncoverable").size() == 1);
    const auto conflict = with_role(j, "conflict");
    REQUIRE(conflict.size() == 1);
    CHECK(conflict[0]["geometry"]["type"] == "MultiLineString");
    REQUIRE(conflict[0]["geometry"]["coordinates"].size() == 1); // the segment only candidate 2 sees
    check_position(conflict[0]["geometry"]["coordinates"][0][0], 10, 0);
    check_position(conflict[0]["geometry"]["coordinates"][0][1], 10, 5);
    const auto& comps = conflict[0]["properties"]["components"];
    REQUIRE(comps.size() == 2);
    CHECK(comps[0]["candidates"] == nlohmann::json::array({0, 1}));
    CHECK(comps[0]["wall_length"].get<double>() == doctest::Approx(10));
    CHECK(comps[1]["candidates"] == nlohmann::json::array({2}));
    CHECK(comps[1]["wall_length"].get<double>() == doctest::Approx(5));

    const auto& s = j["summary"];
    for (const char* key : summary_keys) CHECK_MESSAGE(s.contains(key), key);
    CHECK(s["status"] == "infeasible");
    CHECK(s["standpoints"] == 0);
    CHECK(s["optimal"] == false);
    REQUIRE(s.contains("reason"));
    CHECK(s["reason"].get<std::string>().find("component") != std::string::npos);
    // t_pq: (0,1) 1.5, (1,2) min(10/20, 25/20) = 0.5, (0,2) 0.25: feasible from t = 0.5.
    REQUIRE(s["feasible_overlaps"].is_object());
    CHECK(s["feasible_overlaps"]["min_wall_overlap"].get<double>() == doctest::Approx(10));
    CHECK(s["feasible_overlaps"]["min_floor_overlap"].get<double>() == doctest::Approx(10));

    // The planner's reason wins; a fixed point alone in its component also explains it.
    p.reason = "no component covers R";
    g.fixed = {2};
    const auto j2 = write(p, g);
    CHECK(j2["summary"]["reason"] == "no component covers R");

    // No overlaps at all: no thresholds would help.
    g.overlaps.clear();
    const auto j3 = write(p, g);
    CHECK(j3["summary"]["feasible_overlaps"].is_null());
}

TEST_CASE("plan diagnosis: floor faces only an isolated candidate sees") {
    auto g = tiny_geometry();
    g.fixed.clear();
    g.segments[1].observers = {0, 1}; // the walls alone: component {0, 1} covers them
    g.registrability = {{0, 1, 1.0, 30, 30}};
    geo::floor_face both, lone;
    both.representative = {5, 2}, both.area = 40, both.observers = {0, 1, 2};
    lone.representative = {5, 8}, lone.area = 2.5, lone.observers = {2};
    g.floor_faces = {both, lone};
    const auto d = scanplan::io::diagnose_infeasible(g);
    CHECK(d.explained);
    CHECK(d.conflict_segments.empty());
    REQUIRE(d.conflict_floor_faces == std::vector<int>{1});
    CHECK(d.conflict_floor_area == doctest::Approx(2.5));
    REQUIRE(d.components.size() == 2);
    CHECK(d.components[0].floor_area == doctest::Approx(40));
    CHECK(d.components[1].floor_area == doctest::Approx(42.5));
    CHECK(d.reason.find("2.50 m^2 of floor in 1 faces") != std::string::npos);
    CHECK(d.reason.find("x 5.00, y 8.00") != std::string::npos);
    // Without the lone face one component covers everything: not an explanation.
    g.floor_faces = {both};
    CHECK_FALSE(scanplan::io::diagnose_infeasible(g).explained);
}

TEST_CASE("plan diagnosis: one component covering R is not an explanation") {
    const auto d = io::diagnose_infeasible(tiny_geometry());
    CHECK_FALSE(d.explained);
    CHECK(d.components.size() == 1);
    CHECK(d.conflict_segments.empty());
    CHECK_FALSE(d.has_feasible_overlaps);
}

namespace {

/// The 10 x 10 room with segments chosen for the normals rule (inward normals:
/// wall 0 (0, 1), wall 1 (-1, 0), wall 3 (1, 0)):
///   seg 0: wall 0 [0, 10], seen by 0, 1, 2     seg 1: wall 1 [0, 4], by 1, 2
///   seg 2: wall 1 [4, 5], by 0, 1              seg 3: wall 3 [0, 3], by 0 only
/// Pairs (shared pieces -> scatter S, lambda_min):
///   (0, 1): seg 0 + seg 2 -> L 11, S = diag(1, 10), lambda_min 1
///   (0, 2): seg 0         -> L 10, S = diag(0, 10), lambda_min 0
///   (1, 2): seg 0 + seg 1 -> L 14, S = diag(4, 10), lambda_min 4
/// every floor overlap 30 m^2. At L_min 10, A_min 20 the overlap rule allows
/// all three pairs (feasible); normals at lambda_min >= 2 keeps (1, 2) only,
/// and candidate 0 (alone seeing seg 3) is cut off.
geo::scene_geometry normals_geometry() {
    geo::scene_geometry g;
    g.parameters.min_wall_overlap = 10, g.parameters.min_floor_overlap = 20;
    g.region.outer = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
    const point c[4] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
    for (int k = 0; k < 4; ++k) g.walls.push_back({c[k], c[(k + 1) % 4], 10.0, 0, 0, true});
    g.candidates = {{2, 5}, {5, 3}, {7, 5}};
    auto segment = [&](int wall, double t0, double t1, std::vector<int> observers) {
        geo::wall_segment s;
        const auto& w = g.walls[wall];
        const point d{(w.b.x - w.a.x) / w.length, (w.b.y - w.a.y) / w.length};
        s.wall = wall, s.t0 = t0, s.t1 = t1, s.length = t1 - t0, s.observers = std::move(observers);
        s.a = {w.a.x + t0 * d.x, w.a.y + t0 * d.y}, s.b = {w.a.x + t1 * d.x, w.a.y + t1 * d.y};
        s.representative = {(s.a.x + s.b.x) / 2, (s.a.y + s.b.y) / 2};
        return s;
    };
    g.segments = {segment(0, 0, 10, {0, 1, 2}), segment(1, 0, 4, {1, 2}), segment(1, 4, 5, {0, 1}), segment(3, 0, 3, {0})};
    g.wall_length = 40, g.coverable_length = 18;
    g.overlaps = {{0, 1, 11, 30, 3.6}, {0, 2, 10, 30, 5}, {1, 2, 14, 30, 2.8}};
    g.registrability = {{1, 2, 4.0, 14, 30}}; // the normals rule at lambda_min 2, by hand above
    return g;
}

/// The custom metric of examples/custom_registrability.cpp: it declares no parameters.
struct overlap_within_reach {
    geo::overlap_threshold_metric overlap;
    double max_distance = 8.0;
    bool registrable(const geo::pair_observations& o) const {
        return overlap.registrable(o) && geo::distance(o.p_position, o.q_position) <= max_distance;
    }
    double weight(const geo::pair_observations& o) const { return o.overlap.wall; }
};

} // namespace

TEST_CASE("plan diagnosis under the normals rule: the hint is its own parameters, lower than those in force") {
    const auto g = normals_geometry();
    const geo::normal_distribution_metric normals{10, 20, 2};
    // The input is what the hand computation says the rule gives.
    const auto graph = geo::registrability_graph(g, normals);
    REQUIRE(graph.size() == 1);
    CHECK(graph[0].p == 1);
    CHECK(graph[0].q == 2);
    CHECK(graph[0].weight == doctest::Approx(4));

    const auto d = io::diagnose_infeasible(g, normals);
    REQUIRE(d.explained);
    CHECK(d.conflict_length == doctest::Approx(3)); // seg 3, seen by candidate 0 alone
    CHECK(d.pairs_within_minima == 3);
    CHECK(d.rejected_by_metric == 2);
    CHECK(d.minima_alone_cover);
    CHECK(d.reason.find("allow 3 of the 3 pairs") != std::string::npos);
    CHECK(d.reason.find("normals rule's further test rejects 2 of them") != std::string::npos);
    // The overlap rule is not in force: no feasible_overlaps (at L_min 10, A_min 20 it is feasible already).
    CHECK_FALSE(d.has_feasible_overlaps);

    // Feasible iff (0, 1) is registrable: t L_min <= 11, t A_min <= 30, t 2 <= 1, so t <= 0.5.
    const auto& f = d.parameters;
    CHECK(f.metric == "normals");
    REQUIRE(f.in_force.size() == 3);
    CHECK(f.in_force[2].name == "min_normal_eigenvalue");
    CHECK(f.in_force[2].value == 2);
    REQUIRE(f.found);
    CHECK(f.scale == doctest::Approx(0.5).epsilon(1e-8));
    CHECK(f.scale <= 0.5);
    REQUIRE(f.suggested.size() == 3);
    CHECK(f.suggested[0] == doctest::Approx(5).epsilon(1e-8));
    CHECK(f.suggested[1] == doctest::Approx(10).epsilon(1e-8));
    CHECK(f.suggested[2] == doctest::Approx(1).epsilon(1e-8));
    // Never the parameters in force.
    CHECK(f.suggested != std::vector<double>{10, 20, 2});
    for (std::size_t i = 0; i < 3; ++i) CHECK(f.suggested[i] < f.in_force[i].value);
    // Lowered alone: lambda_min down to 1 helps; L_min or A_min alone never do ((0, 1) keeps lambda 1 < 2).
    REQUIRE(f.alone.size() == 3);
    CHECK_FALSE(f.alone[0].has_value());
    CHECK_FALSE(f.alone[1].has_value());
    REQUIRE(f.alone[2].has_value());
    CHECK(*f.alone[2] == doctest::Approx(1).epsilon(1e-8));
    CHECK(*f.alone[2] <= 1);
    // Applied, the hints give a graph with (0, 1), i.e. the component {0, 1, 2} that covers R.
    for (const auto& m : {geo::normal_distribution_metric{f.suggested[0], f.suggested[1], f.suggested[2]},
                          geo::normal_distribution_metric{10, 20, *f.alone[2]}}) {
        const auto e = geo::registrability_graph(g, m);
        CHECK(std::any_of(e.begin(), e.end(), [](const auto& x) { return x.p == 0 && x.q == 1; }));
    }

    // In the summary: feasible_overlaps null, feasible_parameters with the hint.
    scanplan::scan::plan p;
    p.method = scanplan::scan::plan_method::twostep;
    p.status = scanplan::termination::infeasible;
    const auto s = io::plan_summary(p, g, params(), &d);
    CHECK(s["feasible_overlaps"].is_null());
    const auto& fp = s["feasible_parameters"];
    CHECK(fp["registrability"] == "normals");
    CHECK(fp["in_force"]["min_normal_eigenvalue"].get<double>() == 2);
    CHECK(fp["suggested"]["min_wall_overlap"].get<double>() == doctest::Approx(5).epsilon(1e-8));
    CHECK(fp["suggested"]["min_floor_overlap"].get<double>() == doctest::Approx(10).epsilon(1e-8));
    CHECK(fp["suggested"]["min_normal_eigenvalue"].get<double>() == doctest::Approx(1).epsilon(1e-8));
    CHECK(fp["scale"].get<double>() == doctest::Approx(0.5).epsilon(1e-8));
    CHECK(fp["alone"]["min_wall_overlap"].is_null());
    CHECK(fp["alone"]["min_normal_eigenvalue"].get<double>() == doctest::Approx(1).epsilon(1e-8));
    // The plan file carries the same diagnosis when given it.
    std::ostringstream os;
    io::write_plan_geojson(os, p, g, shift, params(), &d);
    CHECK(nlohmann::json::parse(os.str())["summary"]["feasible_parameters"] == fp);
}

TEST_CASE("plan diagnosis under the overlap rule: feasible_overlaps and feasible_parameters agree") {
    auto g = normals_geometry();
    g.parameters.min_wall_overlap = 12; // (0, 1) and (0, 2) fall below L_min: 0 is cut off
    g.registrability = {{1, 2, 14, 14, 30}};
    const auto d = io::diagnose_infeasible(g, geo::overlap_threshold_metric::from(g.parameters));
    REQUIRE(d.explained);
    CHECK(d.rejected_by_metric == 0);
    CHECK(d.reason.find("allow 1 of the 3 pairs, and they split the network") != std::string::npos);
    // Feasible once (0, 1) is in: t <= min(11 / 12, 30 / 20).
    REQUIRE(d.has_feasible_overlaps);
    CHECK(d.feasible_min_wall_overlap == doctest::Approx(11).epsilon(1e-8));
    CHECK(d.feasible_min_wall_overlap <= 11);
    CHECK(d.feasible_min_floor_overlap == doctest::Approx(20 * 11.0 / 12).epsilon(1e-8));
    REQUIRE(d.parameters.found);
    CHECK(d.parameters.metric == "overlap");
    CHECK(d.parameters.suggested == std::vector<double>{d.feasible_min_wall_overlap, d.feasible_min_floor_overlap});
    // diagnose_infeasible(g) is the overlap rule at the scene's minima.
    const auto d0 = io::diagnose_infeasible(g);
    CHECK(d0.feasible_min_wall_overlap == d.feasible_min_wall_overlap);
    // L_min alone: down to 11; A_min alone cannot help.
    REQUIRE(d.parameters.alone.size() == 2);
    REQUIRE(d.parameters.alone[0].has_value());
    CHECK(*d.parameters.alone[0] == doctest::Approx(11).epsilon(1e-8));
    CHECK_FALSE(d.parameters.alone[1].has_value());
}

TEST_CASE("plan diagnosis with a metric that declares no parameters: no suggestion, said so") {
    auto g = normals_geometry();
    const overlap_within_reach reach{geo::overlap_threshold_metric::from(g.parameters), 3.0};
    static_assert(geo::registrability_metric<overlap_within_reach>);
    static_assert(!geo::parameterized_registrability_metric<overlap_within_reach>);
    g.registrability = geo::registrability_graph(g, reach); // |01| = 3.6, |02| = 5, |12| = 2.8: (1, 2) only
    REQUIRE(g.registrability.size() == 1);
    const auto d = io::diagnose_infeasible(g, reach);
    REQUIRE(d.explained);
    CHECK(d.rejected_by_metric == 2);
    CHECK(d.reason.find("custom rule's further test rejects 2") != std::string::npos);
    CHECK_FALSE(d.parameters.found);
    CHECK(d.parameters.in_force.empty());
    CHECK(d.parameters.suggested.empty());
    CHECK(d.parameters.note.find("declares no parameters: no value can be suggested") != std::string::npos);
    CHECK_FALSE(d.has_feasible_overlaps);
    scanplan::scan::plan p;
    p.status = scanplan::termination::infeasible;
    const auto s = io::plan_summary(p, g, params(), &d);
    CHECK(s["feasible_overlaps"].is_null());
    CHECK(s["feasible_parameters"]["suggested"].is_null());
    CHECK(s["feasible_parameters"]["in_force"].empty());
    CHECK(s["feasible_parameters"]["note"] == d.parameters.note);
}

TEST_CASE("plan SVG: numbered standpoints, route, dashed registration and a legend") {
    const auto g = tiny_geometry();
    std::ostringstream s;
    io::write_plan_svg(s, tiny_plan(), g, {1000, "tiny & room", true});
    const std::string svg = s.str();
    CHECK(svg.rfind("<svg ", 0) == 0);
    CHECK(svg.find("</svg>") != std::string::npos);
    for (const char* label : {">1</text>", ">2</text>", ">3</text>"}) CHECK_MESSAGE(svg.find(label) != std::string::npos, label);
    CHECK(svg.find(">4</text>") == std::string::npos);
    CHECK(svg.find("id=\"legend\"") != std::string::npos);
    CHECK(svg.find("method: onestep") != std::string::npos);
    CHECK(svg.find("standpoints: 3") != std::string::npos);
    CHECK(svg.find("tour length: 21.5 m") != std::string::npos);
    CHECK(svg.find("optimal: yes") != std::string::npos);
    CHECK(svg.find("redundancy: 1") != std::string::npos);
    CHECK(svg.find("tiny &amp; room") != std::string::npos);
    CHECK(svg.find("<polyline") != std::string::npos);
    CHECK(svg.find("stroke-dasharray") != std::string::npos);
    CHECK(svg.find("id=\"uncoverable\"") != std::string::npos);
    // North up: the standpoint at y = 6 is drawn above (smaller SVG y) the one at y = 2.
    const auto y_of = [&](int label) {
        std::string tag = ">";
        tag += std::to_string(label);
        tag += "</text>";
        const auto at = svg.find(tag);
        const auto y = svg.rfind(" y=\"", at);
        return std::stod(svg.substr(y + 4));
    };
    CHECK(y_of(3) < y_of(1));
    CHECK(svg.find("plan from stage") == std::string::npos); // not an auto plan

    scanplan::scan::plan from_auto = tiny_plan(); // auto's legend names the stage that produced the plan
    from_auto.method = scanplan::scan::plan_method::automatic;
    from_auto.stage = "localsearch";
    std::ostringstream a;
    io::write_plan_svg(a, from_auto, g);
    CHECK(a.str().find("method: auto") != std::string::npos);
    CHECK(a.str().find("plan from stage: localsearch") != std::string::npos);

    scanplan::scan::plan inf;
    inf.method = scanplan::scan::plan_method::onestep;
    inf.status = scanplan::termination::infeasible;
    std::ostringstream t;
    io::write_plan_svg(t, inf, g);
    CHECK(t.str().find("infeasible") != std::string::npos);
    CHECK(t.str().find("class=\"standpoint\"") == std::string::npos);
    CHECK(t.str().find("id=\"conflict\"") != std::string::npos);
}

TEST_CASE("plan files are written atomically: no .tmp left, the file parses") {
    const scanplan::test::temp_dir temp;
    const std::filesystem::path& dir = temp.path();
    const std::string path = (dir / "plan.geojson").string();
    {
        std::ofstream old(path);
        old << "old";
    }
    const auto g = tiny_geometry();
    io::write_plan_file(path, tiny_plan(), g, shift, params());
    CHECK_FALSE(std::filesystem::exists(path + ".tmp"));
    std::ifstream in(path);
    const auto j = nlohmann::json::parse(in);
    CHECK(j["summary"]["standpoints"] == 3);

    const std::string svg = (dir / "plan.svg").string();
    io::write_plan_svg_file(svg, tiny_plan(), g);
    CHECK_FALSE(std::filesystem::exists(svg + ".tmp"));
    CHECK(std::filesystem::file_size(svg) > 100);

    // A directory that does not exist: io_error, nothing left behind.
    const std::string bad = (dir / "missing" / "plan.geojson").string();
    CHECK_THROWS_AS(io::write_plan_file(bad, tiny_plan(), g, shift, params()), scanplan::io_error);
    CHECK_FALSE(std::filesystem::exists(bad + ".tmp"));
    // The target is a directory: the rename fails, the .tmp is removed.
    std::filesystem::create_directories(dir / "adir" / "x");
    const std::string target = (dir / "adir").string();
    CHECK_THROWS_AS(io::write_plan_file(target, tiny_plan(), g, shift, params()), scanplan::io_error);
    CHECK_FALSE(std::filesystem::exists(target + ".tmp"));
}
