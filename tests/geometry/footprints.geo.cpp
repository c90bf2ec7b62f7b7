// Tests of the footprint importer (survey_io/footprints.hpp, geometry/footprints.hpp):
// hand-computed merges, repairs and rejections, and the bundled scenes as known answers.
#include <scanplan/geometry/footprints.hpp>
#include <scanplan/survey_io/footprints.hpp>
#include <scanplan/survey_io/scene.hpp>

#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace g = scanplan::geometry;
namespace io = scanplan::io;
using nlohmann::json;

namespace {

std::string data(const std::string& rel) { return std::string(SCANPLAN_TEST_DATA) + "/" + rel; }

/// A metric GeoJSON FeatureCollection (RD New) of the given polygons (coordinates as given).
std::string metric_geojson(const std::vector<json>& polygons) {
    json j = {{"type", "FeatureCollection"},
              {"crs", {{"type", "name"}, {"properties", {{"name", "urn:ogc:def:crs:EPSG::28992"}}}}},
              {"features", json::array()}};
    for (std::size_t k = 0; k < polygons.size(); ++k)
        j["features"].push_back({{"type", "Feature"}, {"id", "p" + std::to_string(k)}, {"properties", json::object()},
                                 {"geometry", {{"type", "Polygon"}, {"coordinates", polygons[k]}}}});
    return j.dump();
}

/// A closed counter-clockwise square ring (GeoJSON positions) at (x0, y0) + offset.
json square(double x0, double y0, double x1, double y1) {
    const double ox = 85000, oy = 447000; // RD New coordinates in Delft
    return json::array({json::array({ox + x0, oy + y0}), json::array({ox + x1, oy + y0}), json::array({ox + x1, oy + y1}),
                        json::array({ox + x0, oy + y1}), json::array({ox + x0, oy + y0})});
}

io::footprint_scene scene_of(const std::string& geojson, double margin = 10) {
    io::footprint_options opt;
    opt.margin = margin;
    return io::build_footprint_scene(io::parse_geojson_footprints(geojson, "test.geojson"), opt);
}

std::vector<const json*> obstacles(const json& scene) {
    std::vector<const json*> out;
    for (const auto& f : scene["features"])
        if (f["properties"]["role"] == "obstacle") out.push_back(&f);
    return out;
}

const json& boundary(const json& scene) {
    for (const auto& f : scene["features"])
        if (f["properties"]["role"] == "boundary") return f;
    FAIL("no boundary");
    return scene;
}

/// Area of a GeoJSON ring (shoelace), in the ring's own units.
double ring_area(const json& r) {
    double a = 0;
    for (std::size_t i = 0; i + 1 < r.size(); ++i)
        a += r[i][0].get<double>() * r[i + 1][1].get<double>() - r[i + 1][0].get<double>() * r[i][1].get<double>();
    return a / 2;
}

/// Area of a metric GeoJSON Polygon's coordinates (outer minus holes), shifted to
/// avoid cancellation with large RD coordinates.
double polygon_area(const json& rings) {
    double a = 0;
    for (std::size_t k = 0; k < rings.size(); ++k) {
        json r = rings[k];
        for (auto& p : r) p = json::array({p[0].get<double>() - 85000, p[1].get<double>() - 447000});
        a += k == 0 ? std::abs(ring_area(r)) : -std::abs(ring_area(r));
    }
    return a;
}

/// The polygons of a scene read back through the scene reader (local metric frame).
struct shape {
    double area;
    g::point centroid;
};

g::point ring_centroid(const g::ring& r) {
    double a = 0, cx = 0, cy = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
        const g::point p = r[i], q = r[(i + 1) % r.size()];
        const double c = g::cross(p, q);
        a += c, cx += (p.x + q.x) * c, cy += (p.y + q.y) * c;
    }
    return {cx / (3 * a), cy / (3 * a)};
}

/// Every obstacle of a scene (as the scene reader sees it), relative to the
/// lower-left corner of the obstacles' bounding box, so scenes made in
/// different frames can be compared.
std::vector<shape> obstacle_shapes(const io::scene& s) {
    double minx = 1e300, miny = 1e300;
    for (const auto& o : s.description.obstacles)
        for (const auto& p : o.shape.outer) minx = std::min(minx, p.x), miny = std::min(miny, p.y);
    std::vector<shape> out;
    for (const auto& o : s.description.obstacles) {
        const g::point c = ring_centroid(o.shape.outer);
        out.push_back({g::area(o.shape), {c.x - minx, c.y - miny}});
    }
    return out;
}

/// Does every obstacle of `mine` have a counterpart in `known` (centroid within
/// `d` metres, area within `rel`), one to one? Returns the known ones left over.
std::vector<shape> check_same_obstacles(const std::vector<shape>& mine, const std::vector<shape>& known, double d, double rel) {
    REQUIRE(mine.size() <= known.size());
    std::vector<bool> used(known.size(), false);
    for (const auto& m : mine) {
        std::size_t best = known.size();
        double best_d = d;
        for (std::size_t k = 0; k < known.size(); ++k) {
            const double dist = g::distance(m.centroid, known[k].centroid);
            if (!used[k] && dist <= best_d) best = k, best_d = dist;
        }
        CAPTURE(m.area);
        CAPTURE(m.centroid.x);
        CAPTURE(m.centroid.y);
        REQUIRE(best < known.size());
        used[best] = true;
        CHECK(m.area == doctest::Approx(known[best].area).epsilon(rel));
    }
    std::vector<shape> left;
    for (std::size_t k = 0; k < known.size(); ++k)
        if (!used[k]) left.push_back(known[k]);
    return left;
}

} // namespace

TEST_CASE("footprints: two squares sharing a wall become one obstacle") {
    const auto s = scene_of(metric_geojson({json::array({square(0, 0, 1, 1)}), json::array({square(1, 0, 2, 1)})}), 3);
    CHECK(s.report.read == 2);
    CHECK(s.report.obstacles == 1);
    CHECK(s.report.rejected == 0);
    CHECK_FALSE(s.report.geographic);
    const auto obs = obstacles(s.json);
    REQUIRE(obs.size() == 1);
    CHECK(polygon_area((*obs[0])["geometry"]["coordinates"]) == doctest::Approx(2.0));
    CHECK((*obs[0])["properties"]["source_ids"] == json::array({"p0", "p1"}));
    // Boundary: the 2 x 1 box grown by 3 m: 8 x 7, from (-3, -3).
    const auto& b = boundary(s.json)["geometry"]["coordinates"];
    CHECK(polygon_area(b) == doctest::Approx(56.0));
    CHECK(s.report.width == doctest::Approx(8.0));
    CHECK(s.report.height == doctest::Approx(7.0));
    double minx = 1e300, miny = 1e300;
    for (const auto& p : b[0]) minx = std::min(minx, p[0].get<double>()), miny = std::min(miny, p[1].get<double>());
    CHECK(minx == doctest::Approx(85000 - 3.0));
    CHECK(miny == doctest::Approx(447000 - 3.0));
    CHECK(boundary(s.json)["properties"]["observe"] == false);
    CHECK(s.json["crs"]["properties"]["name"] == "urn:ogc:def:crs:EPSG::28992");
}

TEST_CASE("footprints: overlap, T-junction, separate buildings and a courtyard") {
    // Overlapping 2 x 2 squares: 4 + 4 - 1 = 7.
    auto s = scene_of(metric_geojson({json::array({square(0, 0, 2, 2)}), json::array({square(1, 1, 3, 3)})}));
    REQUIRE(s.report.obstacles == 1);
    CHECK(polygon_area((*obstacles(s.json)[0])["geometry"]["coordinates"]) == doctest::Approx(7.0));
    // A small part against the middle of a wall (its corners on the wall, not on vertices): 4 + 1 = 5.
    s = scene_of(metric_geojson({json::array({square(0, 0, 2, 2)}), json::array({square(2, 0.5, 3, 1.5)})}));
    REQUIRE(s.report.obstacles == 1);
    CHECK(polygon_area((*obstacles(s.json)[0])["geometry"]["coordinates"]) == doctest::Approx(5.0));
    // 10 cm apart: two obstacles.
    s = scene_of(metric_geojson({json::array({square(0, 0, 2, 2)}), json::array({square(2.1, 0, 3, 2)})}));
    CHECK(s.report.obstacles == 2);
    // A 4 x 4 building round a 2 x 2 courtyard with a 1 x 1 shed in it: by default the
    // courtyard is filled in (16) and the shed joins the building; kept: 16 - 4 = 12 and 1.
    json court = square(1, 1, 3, 3);
    std::reverse(court.begin(), court.end()); // holes clockwise (RFC 7946)
    const std::string yard = metric_geojson({json::array({square(0, 0, 4, 4), court}), json::array({square(1.5, 1.5, 2.5, 2.5)})});
    s = scene_of(yard);
    REQUIRE(s.report.obstacles == 1);
    CHECK(s.report.courtyards == 1);
    CHECK((*obstacles(s.json)[0])["geometry"]["coordinates"].size() == 1);
    CHECK(polygon_area((*obstacles(s.json)[0])["geometry"]["coordinates"]) == doctest::Approx(16.0));
    CHECK((*obstacles(s.json)[0])["properties"]["source_ids"] == json::array({"p0", "p1"}));
    CHECK(s.report.reoriented == 0);
    CHECK(s.report.repaired == 0);
    io::footprint_options keep;
    keep.keep_courtyards = true;
    s = io::build_footprint_scene(io::parse_geojson_footprints(yard, "yard.geojson"), keep);
    REQUIRE(s.report.obstacles == 2);
    const auto& rings = (*obstacles(s.json)[0])["geometry"]["coordinates"];
    CHECK(rings.size() == 2);
    CHECK(polygon_area(rings) == doctest::Approx(12.0));
    CHECK(polygon_area((*obstacles(s.json)[1])["geometry"]["coordinates"]) == doctest::Approx(1.0));
    // Vertices on a straight shared wall are dropped: two 1 x 1 cells give a 4-vertex rectangle.
    s = scene_of(metric_geojson({json::array({square(0, 0, 1, 1)}), json::array({square(1, 0, 2, 1)})}));
    CHECK((*obstacles(s.json)[0])["geometry"]["coordinates"][0].size() == 5);
    // Three parts in a row, the middle one overlapping both: one obstacle of 3 x 1.
    s = scene_of(metric_geojson({json::array({square(0, 0, 1, 1)}), json::array({square(2, 0, 3, 1)}),
                                 json::array({square(0.5, 0, 2.5, 1)})}));
    REQUIRE(s.report.obstacles == 1);
    CHECK(polygon_area((*obstacles(s.json)[0])["geometry"]["coordinates"]) == doctest::Approx(3.0));
    CHECK((*obstacles(s.json)[0])["properties"]["parts"] == 3);
}

TEST_CASE("footprints: unambiguous repairs are made and counted") {
    // Not closed, a repeated vertex, clockwise: all repaired or reversed; area 1 each.
    json open = square(0, 0, 1, 1);
    open.erase(open.end() - 1);
    json repeated = square(3, 0, 4, 1);
    repeated.insert(repeated.begin() + 1, repeated[1]);
    json clockwise = square(6, 0, 7, 1);
    std::reverse(clockwise.begin(), clockwise.end());
    const auto s = scene_of(metric_geojson({json::array({open}), json::array({repeated}), json::array({clockwise})}));
    CHECK(s.report.read == 3);
    CHECK(s.report.obstacles == 3);
    CHECK(s.report.repaired == 2);
    CHECK(s.report.reoriented == 1);
    CHECK(s.report.rejected == 0);
    for (const json* o : obstacles(s.json)) {
        const auto& outer = (*o)["geometry"]["coordinates"][0];
        CHECK(polygon_area((*o)["geometry"]["coordinates"]) == doctest::Approx(1.0));
        CHECK(outer.front() == outer.back());                       // closed
        CHECK(ring_area(json::array({outer[0], outer[1], outer[2], outer[0]})) != 0); // no repeated vertex
    }
    bool warned = false;
    for (const auto& w : s.report.warnings) warned = warned || w.find("p0: repaired: ring 0 (outer): not closed") != std::string::npos;
    CHECK(warned);
}

TEST_CASE("footprints: a self-crossing ring is rejected with file, id and reason, --strict makes it an error") {
    // A bow tie (edges cross at (0.5, 0.5)): no unambiguous repair.
    const double ox = 85000, oy = 447000;
    const json bowtie = json::array({json::array({ox, oy}), json::array({ox + 1, oy + 1}), json::array({ox + 1, oy}),
                                     json::array({ox, oy + 1}), json::array({ox, oy})});
    const std::string text = metric_geojson({json::array({bowtie}), json::array({square(5, 5, 6, 6)})});
    const auto s = scene_of(text);
    CHECK(s.report.read == 2);
    CHECK(s.report.rejected == 1);
    CHECK(s.report.obstacles == 1);
    REQUIRE(s.report.problems.size() == 1);
    const std::string m = s.report.problems[0].message("test.geojson");
    CHECK(m.find("[scanplan.parse_error.footprints.invalid_ring]") == 0);
    CHECK(m.find("test.geojson") != std::string::npos);
    CHECK(m.find("p0") != std::string::npos);
    CHECK(m.find("self-intersecting") != std::string::npos);

    io::footprint_options strict;
    strict.strict = true;
    try {
        io::build_footprint_scene(io::parse_geojson_footprints(text, "test.geojson"), strict);
        FAIL("expected a parse_error");
    } catch (const scanplan::parse_error& e) {
        CHECK(e.id() == "scanplan.parse_error.footprints.invalid_ring");
        CHECK(e.file() == "test.geojson");
    }
    // Only the bow tie: nothing usable.
    CHECK_THROWS_AS(scene_of(metric_geojson({json::array({bowtie})})), scanplan::invalid_argument);
}

TEST_CASE("footprints: nonsense requests are errors") {
    const std::string text = metric_geojson({json::array({square(0, 0, 1, 1)})});
    const auto file = io::parse_geojson_footprints(text, "t.geojson");
    io::footprint_options o;
    o.margin = -1;
    CHECK_THROWS_WITH_AS(io::build_footprint_scene(file, o), doctest::Contains("footprints.bad_margin"), scanplan::invalid_argument);
    o = {};
    o.select = {"nope"};
    CHECK_THROWS_WITH_AS(io::build_footprint_scene(file, o), doctest::Contains("footprints.unknown_id"), scanplan::invalid_argument);
    o = {};
    o.bbox = std::array<double, 4>{0, 0, 1, 1}; // far from the building in RD coordinates
    CHECK_THROWS_WITH_AS(io::build_footprint_scene(file, o), doctest::Contains("footprints.empty_selection"), scanplan::invalid_argument);
    const auto empty = io::parse_geojson_footprints(R"({"type":"FeatureCollection","features":[]})", "e.geojson");
    CHECK_THROWS_WITH_AS(io::build_footprint_scene(empty, {}), doctest::Contains("footprints.no_buildings"), scanplan::invalid_argument);
    CHECK_THROWS_WITH_AS(io::parse_geojson_footprints("{\"type\": ", "bad.geojson"), doctest::Contains("footprints.json"),
                         scanplan::parse_error);
    CHECK_THROWS_WITH_AS(io::parse_geojson_footprints("[1, 2]", "bad.geojson"), doctest::Contains("footprints.not_geojson"),
                         scanplan::parse_error);
}

namespace {

/// OSM XML near (10 E, 0 N): node i at (10 + x * 1e-4, y * 1e-4) degrees.
std::string osm(const std::vector<std::array<double, 3>>& nodes, const std::string& rest) {
    std::string s = "<?xml version='1.0' encoding='UTF-8'?>\n<osm version=\"0.6\">\n";
    for (const auto& n : nodes)
        s.append("  <node id=\"").append(std::to_string(static_cast<long long>(n[0]))).append("\" lat=\"")
            .append(std::to_string(n[2] * 1e-4)).append("\" lon=\"").append(std::to_string(10 + n[1] * 1e-4)).append("\"/>\n");
    s.append(rest).append("</osm>\n");
    return s;
}

std::string way(long long id, const std::vector<int>& refs, const std::string& tags = "<tag k=\"building\" v=\"yes\"/>") {
    std::string s = "  <way id=\"" + std::to_string(id) + "\">\n";
    for (int r : refs) s.append("    <nd ref=\"").append(std::to_string(r)).append("\"/>\n");
    s.append("    ").append(tags).append("\n  </way>\n");
    return s;
}

/// 1e-4 degrees on the mean sphere of the projection [m].
const double unit = 6371008.8 * std::numbers::pi / 180 * 1e-4;

const std::vector<std::array<double, 3>> grid_nodes = {
    {1, 0, 0}, {2, 1, 0}, {3, 2, 0}, {4, 0, 1}, {5, 1, 1}, {6, 2, 1}, {7, 0, 2}, {8, 1, 2}, {9, 2, 2}, {10, 3, 3}, {11, 4, 3}, {12, 4, 4}, {13, 3, 4}};

double local_area(const io::scene& s) {
    double a = 0;
    for (const auto& o : s.description.obstacles) a += g::area(o.shape);
    return a;
}

} // namespace

TEST_CASE("footprints: OSM ways sharing nodes merge, open, empty and cut-off ways are rejected") {
    const std::string text = osm(grid_nodes, way(100, {1, 2, 5, 4, 1}) + way(101, {2, 3, 6, 5, 2}) + // two cells sharing a wall
                                                 way(102, {10, 11, 12}) +                          // not closed
                                                 way(103, {10, 11, 12, 99, 10}) +                  // node 99 is missing
                                                 way(104, {7, 8}, "<tag k=\"highway\" v=\"path\"/>") + // not a building
                                                 way(105, {10, 11, 12, 13, 10}, "<tag k=\"building\" v=\"no\"/>"));
    const auto file = io::parse_osm_footprints(text, "t.osm");
    CHECK(file.geographic);
    CHECK(file.found() == 4);
    REQUIRE(file.rejected.size() == 2);
    CHECK(file.rejected[0].id == "footprints.open_way");
    CHECK(file.rejected[0].reason.find("way/102") == 0);
    CHECK(file.rejected[0].line > 0);
    CHECK(file.rejected[1].id == "footprints.missing_node");
    CHECK(file.rejected[1].reason.find("node 99") != std::string::npos);
    const auto s = io::build_footprint_scene(file, {});
    CHECK(s.report.obstacles == 1);
    CHECK(s.report.rejected == 2);
    CHECK(s.json["crs_units"] == "degrees");
    CHECK(s.json["attribution"].get<std::string>().find("OpenStreetMap contributors") != std::string::npos);
    // Read back by the scene reader: lon/lat, one obstacle of two cells of (1e-4 deg)^2.
    const io::scene back = io::parse_scene(s.json.dump(), "back.geojson");
    CHECK(back.frame.geographic);
    REQUIRE(back.description.obstacles.size() == 1);
    CHECK(local_area(back) == doctest::Approx(2 * unit * unit).epsilon(1e-4));
    // The boundary read back is the obstacle's 2 x 1 cell box grown by 10 m on each side.
    const auto& b = back.description.boundary.shape.outer;
    double minx = 1e300, maxx = -1e300, miny = 1e300, maxy = -1e300;
    for (const auto& p : b) minx = std::min(minx, p.x), maxx = std::max(maxx, p.x), miny = std::min(miny, p.y), maxy = std::max(maxy, p.y);
    CHECK(maxx - minx == doctest::Approx(2 * unit + 20).epsilon(1e-4));
    CHECK(maxy - miny == doctest::Approx(unit + 20).epsilon(1e-4));
    CHECK(g::area(back.description.boundary.shape) == doctest::Approx((2 * unit + 20) * (unit + 20)).epsilon(1e-6));
}

TEST_CASE("footprints: a self-touching OSM ring is split, with a warning") {
    // Two cells touching at node 5 as one ring: 1 2 5 6 9 8 5 4 1.
    const std::string text = osm(grid_nodes, way(200, {1, 2, 5, 6, 9, 8, 5, 4, 1}));
    const auto s = io::build_footprint_scene(io::parse_osm_footprints(text, "t.osm"), {});
    CHECK(s.report.repaired == 1);
    CHECK(s.report.rejected == 0);
    bool warned = false;
    for (const auto& w : s.report.warnings) warned = warned || (w.find("way/200") != std::string::npos && w.find("self-touching") != std::string::npos);
    CHECK(warned);
    const io::scene back = io::parse_scene(s.json.dump(), "back.geojson");
    CHECK(local_area(back) == doctest::Approx(2 * unit * unit).epsilon(1e-4));
}

TEST_CASE("footprints: OSM multipolygon relations: rings joined from ways, courtyards, missing members") {
    // Outer 4 x 4 cells from two open ways (one reversed), inner 1 x 1 hole.
    std::vector<std::array<double, 3>> nodes = {{1, 0, 0}, {2, 4, 0}, {3, 4, 4}, {4, 0, 4}, {5, 1, 1}, {6, 2, 1}, {7, 2, 2}, {8, 1, 2}};
    const std::string ways = way(300, {1, 2, 3}, "<tag k=\"source\" v=\"survey\"/>") + way(301, {1, 4, 3}, "<tag k=\"source\" v=\"survey\"/>") +
                             way(302, {5, 6, 7, 8, 5}, "<tag k=\"source\" v=\"survey\"/>");
    const std::string relations =
        "  <relation id=\"400\">\n    <member type=\"way\" ref=\"300\" role=\"outer\"/>\n"
        "    <member type=\"way\" ref=\"301\" role=\"outer\"/>\n    <member type=\"way\" ref=\"302\" role=\"inner\"/>\n"
        "    <tag k=\"type\" v=\"multipolygon\"/>\n    <tag k=\"building\" v=\"yes\"/>\n  </relation>\n"
        "  <relation id=\"401\">\n    <member type=\"way\" ref=\"999\" role=\"outer\"/>\n"
        "    <tag k=\"type\" v=\"multipolygon\"/>\n    <tag k=\"building\" v=\"yes\"/>\n  </relation>\n";
    const auto file = io::parse_osm_footprints(osm(nodes, ways + relations), "r.osm");
    CHECK(file.found() == 2);
    REQUIRE(file.rejected.size() == 1);
    CHECK(file.rejected[0].id == "footprints.missing_member");
    CHECK(file.rejected[0].reason.find("relation/401") == 0);
    io::footprint_options keep;
    keep.keep_courtyards = true;
    const auto s = io::build_footprint_scene(file, keep);
    REQUIRE(s.report.obstacles == 1);
    CHECK((*obstacles(s.json)[0])["geometry"]["coordinates"].size() == 2); // outer and the courtyard
    CHECK((*obstacles(s.json)[0])["properties"]["source_ids"] == json::array({"relation/400"}));
    const io::scene back = io::parse_scene(s.json.dump(), "back.geojson");
    CHECK(local_area(back) == doctest::Approx(15 * unit * unit).epsilon(1e-4));
    const auto filled = io::build_footprint_scene(file, {});
    CHECK(filled.report.courtyards == 1);
    CHECK(local_area(io::parse_scene(filled.json.dump(), "filled.geojson")) == doctest::Approx(16 * unit * unit).epsilon(1e-4));
}

TEST_CASE("footprints: malformed OSM XML names the file and line") {
    auto id_of = [](const std::string& text) {
        try {
            io::parse_osm_footprints(text, "m.osm");
        } catch (const scanplan::parse_error& e) {
            return e.id() + " @" + std::to_string(e.line());
        }
        return std::string("no error");
    };
    CHECK(id_of("<osm>\n<node id=\"1\" lat=\"1\" lon=\"2\"/>\n<way id=\"3\">\n") == "scanplan.parse_error.footprints.xml @4");
    CHECK(id_of("<osm>\n<way id=\"3\">\n</node>\n</osm>") == "scanplan.parse_error.footprints.xml @3");
    CHECK(id_of("<osm>\n<node id=\"1\" lat=\"91\" lon=\"2\"/>\n</osm>") == "scanplan.parse_error.footprints.osm_bad_node @2");
    CHECK(id_of("<osm>\n<node id=\"x\" lat=\"1\" lon=\"2\"/>\n</osm>") == "scanplan.parse_error.footprints.osm_bad_id @2");
    CHECK(id_of("<html></html>") == "scanplan.parse_error.footprints.not_osm @1");
    CHECK(id_of("<osm><node id=\"1\" lat=\"1\" lon=\"2\" k=\"a &bogus; b\"/></osm>") == "scanplan.parse_error.footprints.xml @1");
    CHECK(id_of("<osm><!-- a comment <way> --><node id='1' lat='1' lon='2'/></osm>") == "no error");
    CHECK(id_of("") == "scanplan.parse_error.footprints.xml @1");
}

TEST_CASE("footprints: Delft BGT parts merge into the 34 buildings of the bundled delft_oldtown scene") {
    const auto file = io::read_footprints(data("footprints/delft_bgt_pand_3dfier.geojson"));
    CHECK_FALSE(file.geographic); // EPSG:28992
    io::footprint_options opt;
    opt.margin = 15; // the bundled scene's boundary is the buildings' box grown by 15 m
    const auto s = io::build_footprint_scene(file, opt);
    CHECK(s.report.read == 160);
    CHECK(s.report.rejected == 0);
    CHECK(s.report.merged_parts == 160);
    const io::scene known = io::read_scene(data("scenes/delft_oldtown.geojson"));
    CHECK(s.report.obstacles == known.description.obstacles.size());
    const io::scene mine = io::parse_scene(s.json.dump(), "delft.geojson");
    double kminx = 1e300, kmaxx = -1e300, kminy = 1e300, kmaxy = -1e300;
    for (const auto& p : known.description.boundary.shape.outer)
        kminx = std::min(kminx, p.x), kmaxx = std::max(kmaxx, p.x), kminy = std::min(kminy, p.y), kmaxy = std::max(kmaxy, p.y);
    CHECK(s.report.width == doctest::Approx(kmaxx - kminx).epsilon(1e-4));
    CHECK(s.report.height == doctest::Approx(kmaxy - kminy).epsilon(1e-4));
    check_same_obstacles(obstacle_shapes(mine), obstacle_shapes(known), 0.05, 0.01);
    // The reader's P is built without complaint.
    CHECK_NOTHROW(g::build_scene_region(mine.description));
}

TEST_CASE("footprints: the Bavarian OSM extract gives the obstacles of the bundled bavaria_block scene") {
    // The bundled scene has 18 obstacles; one of them is way/275490781, whose ring
    // crosses itself (its last edge cuts through a wall): no unambiguous repair, so it
    // is rejected here and the other 17 must match.
    const io::scene known = io::read_scene(data("scenes/bavaria_block.geojson"));
    REQUIRE(known.description.obstacles.size() == 18);
    io::footprint_options opt;
    opt.margin = 12; // the bundled scene's margin
    for (const char* name : {"footprints/bavaria_village.osm", "footprints/bavaria_village_buildings.geojson"}) {
        CAPTURE(name);
        const auto file = io::read_footprints(data(name));
        CHECK(file.geographic);
        const auto s = io::build_footprint_scene(file, opt);
        bool crossing_rejected = false;
        for (const auto& p : s.report.problems)
            crossing_rejected = crossing_rejected || (p.footprint == "way/275490781" && p.id == "footprints.invalid_ring");
        CHECK(crossing_rejected);
        const io::scene mine = io::parse_scene(s.json.dump(), "bavaria.geojson");
        CHECK(mine.frame.geographic);
        CHECK(s.report.obstacles == known.description.obstacles.size() - 1);
        // The outlines agree to within the difference of the two projections (~0.5 m over 150 m).
        const auto left = check_same_obstacles(obstacle_shapes(mine), obstacle_shapes(known), 1.0, 0.02);
        REQUIRE(left.size() == 1);
        CHECK(left[0].area == doctest::Approx(17.5).epsilon(0.02)); // the small building way/275490781
        CHECK_NOTHROW(g::build_scene_region(mine.description));
    }
}
