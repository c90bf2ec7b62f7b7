// Tests of the field outputs of `scanplan plan` (run as a child process): --coverage-tolerance,
// --crs, --report, --gpx, geometry progress lines, and scene-from-footprints --crs.
#include <doctest/doctest.h>

#ifdef SCANPLAN_CLI // built only with the scanplan program

#include <nlohmann/json.hpp>

#include "../support/known_answers.hpp"
#include "../support/run_process.hpp"
#include "../support/temp_dir.hpp"

#include <cmath>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace {

/// Runs the program with `arguments`; `environment` (e.g. "NAME=value ") goes before it on the shell line.
scanplan::test::process_result cli(const std::string& arguments, const std::string& environment = "") {
    return scanplan::test::run_process(environment + std::string(SCANPLAN_CLI) + " " + arguments);
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    REQUIRE_MESSAGE(in.good(), "cannot open " << path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
    return n;
}

const std::string bundled = std::string("--method twostep --quiet ");

} // namespace

TEST_CASE("plan --coverage-tolerance: in the summary's parameters, never more standpoints, stretches below it") {
    const auto exact = cli("plan " + bundled + "--json");
    REQUIRE(exact.exit_code == 0);
    const auto e = nlohmann::json::parse(exact.out);
    CHECK(e["parameters"]["coverage_tolerance"].get<double>() == 0.0);
    CHECK(e["longest_unobserved"].get<double>() == 0.0);
    CHECK(e["unobserved_length"].get<double>() == 0.0);
    for (double t : {0.05, 0.5, 2.0}) {
        CAPTURE(t);
        const auto r = cli("plan " + bundled + "--json --coverage-tolerance " + std::to_string(t));
        REQUIRE(r.exit_code == 0);
        const auto s = nlohmann::json::parse(r.out);
        CHECK(s["parameters"]["coverage_tolerance"].get<double>() == doctest::Approx(t));
        CHECK(s["standpoints"].get<int>() <= e["standpoints"].get<int>());
        CHECK(s["longest_unobserved"].get<double>() < t);
        CHECK(s["unobserved_length"].get<double>() >= s["longest_unobserved"].get<double>());
    }
    for (const char* bad : {"-0.01", "nan", "inf"}) {
        const auto r = cli("plan " + bundled + "--coverage-tolerance " + bad);
        CHECK(r.exit_code == 2);
        CHECK(r.err.find("coverage") != std::string::npos);
    }
}

TEST_CASE("plan --crs EPSG:N: the plan carries the URN, a geographic or unknown code is refused, a local frame says metres") {
    const scanplan::test::temp_dir dir;
    const auto r = cli("plan " + bundled + "--crs EPSG:28992 -o " + dir.file("rd.geojson"));
    REQUIRE(r.exit_code == 0);
    const auto plan = nlohmann::json::parse(slurp(dir.file("rd.geojson")));
    CHECK(plan["crs"] == nlohmann::json{{"type", "name"}, {"properties", {{"name", "urn:ogc:def:crs:EPSG::28992"}}}});
    CHECK_FALSE(plan.contains("crs_units"));
    const auto local = cli("plan " + bundled + "-o " + dir.file("local.geojson"));
    REQUIRE(local.exit_code == 0);
    const auto lp = nlohmann::json::parse(slurp(dir.file("local.geojson")));
    CHECK(lp["crs_units"] == "metres");
    CHECK_FALSE(lp.contains("crs"));
    const auto geographic = cli("plan " + bundled + "--crs EPSG:4326");
    CHECK(geographic.exit_code == 2);
    CHECK(geographic.err.find("--crs: 'EPSG:4326' (WGS 84) is not a projected CRS") != std::string::npos);
    const auto unknown = cli("plan " + bundled + "--crs EPSG:999999");
    CHECK(unknown.exit_code == 2);
    CHECK(unknown.err.find("PROJ knows no CRS 'EPSG:999999'") != std::string::npos);
    const auto garbled = cli("plan " + bundled + "--crs 28992");
    CHECK(garbled.exit_code == 2);
    CHECK(garbled.err.find("flag --crs expects EPSG:N, got '28992'") != std::string::npos);
}

TEST_CASE("PROJ is loaded only by a command that needs a CRS (solve and --version start without it)") {
    // glibc's loader lists every library it maps under LD_DEBUG=libs; PROJ brings ~40 of them.
    const std::string afiro = std::string(SCANPLAN_TEST_DATA) + "/netlib/afiro.mps.gz";
    const auto solve = cli("solve " + afiro + " --quiet", "LD_DEBUG=libs ");
    REQUIRE(solve.exit_code == 0);
    CHECK(solve.err.find("calling init:") != std::string::npos); // the loader did report
    CHECK(solve.err.find("libproj") == std::string::npos);
    const auto version = cli("--version", "LD_DEBUG=libs ");
    CHECK(version.err.find("libproj") == std::string::npos);
    const scanplan::test::temp_dir dir;
    const auto crs = cli("plan " + bundled + "--quiet --crs EPSG:28992 -o " + dir.file("rd.geojson"), "LD_DEBUG=libs ");
    REQUIRE(crs.exit_code == 0);
    CHECK(crs.err.find("libproj") != std::string::npos);
}

TEST_CASE("plan --report: one row per standpoint, legs adding up to the tour, no network reference") {
    const scanplan::test::temp_dir dir;
    const std::string html = dir.file("plan.html");
    const auto r = cli("plan " + bundled + "--json --report " + html);
    REQUIRE(r.exit_code == 0);
    const auto s = nlohmann::json::parse(r.out);
    const std::string text = slurp(html);
    CHECK(count(text, "<tr class=\"standpoint\">") == s["standpoints"].get<std::size_t>());
    CHECK(text.find("http://") == std::string::npos);
    CHECK(text.find("https://") == std::string::npos);
    CHECK(text.find("<svg") != std::string::npos);
    CHECK(text.find("<div id=\"progress\">") != std::string::npos); // the solver logged, even with --quiet
    // The closing row of the closed tour: its cumulative length is the tour's (the legs are the route's own).
    const std::regex back(R"(back to 1</td><td>([0-9.]+)</td><td>([0-9.]+)</td>)");
    std::smatch m;
    REQUIRE(std::regex_search(text, m, back));
    CHECK(std::stod(m[2].str()) == doctest::Approx(s["tour_length"].get<double>()).epsilon(1e-3));
}

TEST_CASE("plan --gpx: refused without a CRS, with one, a waypoint per standpoint and one track") {
    const scanplan::test::temp_dir dir;
    const auto refused = cli("plan " + bundled + "--gpx " + dir.file("x.gpx"));
    CHECK(refused.exit_code == 2);
    CHECK(refused.err.find("--gpx needs the scene's CRS") != std::string::npos);
    const auto r = cli("plan " + bundled + "--json --crs EPSG:28992 --gpx " + dir.file("route.gpx"));
    REQUIRE(r.exit_code == 0);
    const auto s = nlohmann::json::parse(r.out);
    const std::string gpx = slurp(dir.file("route.gpx"));
    CHECK(count(gpx, "<wpt ") == s["standpoints"].get<std::size_t>());
    CHECK(count(gpx, "<trk>") == 1);
    // The bundled scene lies within 25 m of RD New (0, 0), which GDAL's gdaltransform puts at
    // 3.313558 E, 47.974766 N: 25 m is 0.00023 degrees of latitude and 0.00034 of longitude there.
    const std::regex wpt(R"re(<wpt lat="([-0-9.]+)" lon="([-0-9.]+)")re");
    std::smatch m;
    REQUIRE(std::regex_search(gpx, m, wpt));
    CHECK(std::abs(std::stod(m[1].str()) - 47.974766) < 0.00023);
    CHECK(std::abs(std::stod(m[2].str()) - 3.313558) < 0.00034);
}

TEST_CASE("plan of a lon/lat scene: no crs member in the plan, and the GPX waypoints are the plan's own lon/lat") {
    // A 24 x 12 m room near 10.07 E, 48.135 N (0.00032 degrees of longitude, 0.000108 of latitude).
    const scanplan::test::temp_dir dir;
    {
        std::ofstream f(dir.file("lonlat.geojson"));
        f << R"({"type": "FeatureCollection", "name": "lonlat_room", "parameters": {"grid_size": 2.0, "max_range": 30.0,
          "min_wall_overlap": 4.0, "min_floor_overlap": 4.0}, "features": [{"type": "Feature",
          "properties": {"role": "boundary", "observe": true}, "geometry": {"type": "Polygon", "coordinates":
          [[[10.07, 48.135], [10.07032, 48.135], [10.07032, 48.135108], [10.07, 48.135108], [10.07, 48.135]]]}}]})";
    }
    const auto r = cli("plan " + dir.file("lonlat.geojson") + " --method twostep --quiet -o " + dir.file("plan.geojson") +
                       " --gpx " + dir.file("route.gpx"));
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const auto plan = nlohmann::json::parse(slurp(dir.file("plan.geojson")));
    CHECK_FALSE(plan.contains("crs"));
    CHECK_FALSE(plan.contains("crs_units"));
    std::vector<std::pair<double, double>> standpoints;
    for (const auto& f : plan["features"])
        if (f["properties"]["role"] == "standpoint")
            standpoints.emplace_back(f["geometry"]["coordinates"][0].get<double>(), f["geometry"]["coordinates"][1].get<double>());
    REQUIRE_FALSE(standpoints.empty());
    const std::string gpx = slurp(dir.file("route.gpx"));
    const std::regex wpt(R"re(<wpt lat="([-0-9.]+)" lon="([-0-9.]+)")re");
    std::size_t k = 0;
    for (auto it = std::sregex_iterator(gpx.begin(), gpx.end(), wpt); it != std::sregex_iterator(); ++it, ++k) {
        REQUIRE(k < standpoints.size());
        CHECK(std::stod((*it)[2].str()) == doctest::Approx(standpoints[k].first).epsilon(1e-9));
        CHECK(std::stod((*it)[1].str()) == doctest::Approx(standpoints[k].second).epsilon(1e-9));
    }
    CHECK(k == standpoints.size());
    // --crs cannot name a projected CRS for it.
    const auto refused = cli("plan " + dir.file("lonlat.geojson") + " --quiet --crs EPSG:28992");
    CHECK(refused.exit_code == 2);
    CHECK(refused.err.find("longitude/latitude") != std::string::npos);
}

TEST_CASE("plan: a progress line per geometry stage with its share done") {
    const auto r = cli("plan --method twostep");
    REQUIRE(r.exit_code == 0);
    for (const char* stage : {"[1/7] polygon", "[2/7] candidates", "[3/7] visibility", "[4/7] segments", "[5/7] overlaps",
                              "[6/7] registrability", "[7/7] routing"})
        CHECK_MESSAGE(r.err.find(std::string("scanplan: geometry: ") + stage) != std::string::npos, stage);
    CHECK(r.err.find("100% (93 of 93 candidates") != std::string::npos); // the bundled scene's 93 candidates
    const auto quiet = cli("plan --method twostep --quiet");
    CHECK(quiet.err.find("geometry: [") == std::string::npos);
}

TEST_CASE("scene-from-footprints: the CRS of projected input is kept, --crs sets it, lon/lat input refuses it") {
    const scanplan::test::temp_dir dir;
    const std::string delft = scanplan::test::data_path("footprints/delft_bgt_pand_3dfier.geojson");
    const auto r = cli("scene-from-footprints '" + delft + "' -o " + dir.file("d.geojson"));
    REQUIRE(r.exit_code == 0);
    CHECK(nlohmann::json::parse(slurp(dir.file("d.geojson")))["crs"]["properties"]["name"] == "urn:ogc:def:crs:EPSG::28992");
    const auto set = cli("scene-from-footprints '" + delft + "' --crs EPSG:7415 -o " + dir.file("e.geojson"));
    // EPSG:7415 is a compound CRS (RD New + NAP height), not a projected one: refused.
    CHECK(set.exit_code == 2);
    const auto rd = cli("scene-from-footprints '" + delft + "' --crs EPSG:32631 -o " + dir.file("f.geojson"));
    REQUIRE(rd.exit_code == 0);
    CHECK(nlohmann::json::parse(slurp(dir.file("f.geojson")))["crs"]["properties"]["name"] == "urn:ogc:def:crs:EPSG::32631");
    const auto lonlat = cli("scene-from-footprints '" + scanplan::test::data_path("footprints/bavaria_village_buildings.geojson") +
                            "' --crs EPSG:28992 -o " + dir.file("g.geojson"));
    CHECK(lonlat.exit_code == 2);
    CHECK(lonlat.err.find("longitude/latitude") != std::string::npos);
}

#endif
