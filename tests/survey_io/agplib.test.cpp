// Tests of survey_io/agplib.hpp: the AGPLIB polygons in tests/data/agp (vertex
// counts, coordinates, orientation, area by hand), holes, and error ids with lines.
#include <doctest/doctest.h>

#include <scanplan/survey_io/agplib.hpp>

#include "../support/known_answers.hpp"

#include <string>

using namespace scanplan;
using io::parse_agplib;

namespace {

void check_parse_error(const std::string& text, const std::string& id, std::size_t line) {
    CAPTURE(text);
    try {
        (void)parse_agplib(text, "t.pol");
        FAIL("no parse_error; expected " << id);
    } catch (const parse_error& e) {
        CAPTURE(e.what());
        CHECK(e.id() == "scanplan.parse_error." + id);
        CHECK(e.line() == line);
        CHECK(e.file() == "t.pol");
    }
}

} // namespace

TEST_CASE("agplib: the three AGPLIB polygons load") {
    const auto a = io::read_agplib(test::data_path("agp/agplib_rand-20-1.pol"));
    REQUIRE(a.polygon.outer.size() == 20);
    CHECK(a.polygon.holes.empty());
    CHECK(a.inexact_coordinates == 0);
    CHECK(a.reversed_rings == 0); // the files are counter-clockwise
    CHECK(a.polygon.outer.front() == geometry::point{4, 10});
    CHECK(a.polygon.outer[1] == geometry::point{4, 8});
    CHECK(a.polygon.outer.back() == geometry::point{9, 10});
    // Orthogonal polygon on the integer grid: area 47 (shoelace formula over
    // the file's 20 vertices, computed separately in Python).
    CHECK(geometry::area(a.polygon) == 47.0);
    for (auto [file, n] : {std::pair{"agp/agplib_rand-100-8.pol", 100}, std::pair{"agp/agplib_rand-200-66.pol", 200}}) {
        const auto b = io::read_agplib(test::data_path(file));
        CHECK(b.polygon.outer.size() == static_cast<std::size_t>(n));
        CHECK(b.reversed_rings == 0);
        CHECK(b.inexact_coordinates == 0);
        CHECK(geometry::signed_area(b.polygon.outer) > 0);
    }
}

TEST_CASE("agplib: rationals, holes and orientation") {
    // Clockwise outer triangle with coordinates 1/2, 3/1 and -4/8; a plain integer is p/1.
    const auto a = parse_agplib("3  1/2 0/1   -4/8 0\n 0/1 3/1\n");
    REQUIRE(a.polygon.outer.size() == 3);
    CHECK(a.reversed_rings == 1);
    CHECK(geometry::signed_area(a.polygon.outer) == doctest::Approx(1.5));
    CHECK(a.inexact_coordinates == 0);
    // 1/3 is not a double: counted, rounded to nearest.
    const auto b = parse_agplib("3 0 0 1 0 1/3 1");
    CHECK(b.inexact_coordinates == 1);
    CHECK(b.polygon.outer[2].x == 1.0 / 3.0);
    // Two holes (given clockwise already: nothing is reversed).
    const auto c = parse_agplib("4 0 0 10 0 10 10 0 10\n2\n4 1 1 1 2 2 2 2 1\n3 5 5 5 6 6 5\n");
    REQUIRE(c.polygon.holes.size() == 2);
    CHECK(c.reversed_rings == 0);
    CHECK(geometry::area(c.polygon) == doctest::Approx(100 - 1 - 0.5));
    // Zero holes written explicitly.
    CHECK(parse_agplib("3 0 0 1 0 0 1 0").polygon.holes.empty());
}

TEST_CASE("agplib: errors name the file, line and id") {
    check_parse_error("", "agplib.empty", 0);
    check_parse_error("  \n\n", "agplib.empty", 0);
    check_parse_error("x 0 0", "agplib.bad_count", 1);
    check_parse_error("2 0 0 1 1", "agplib.bad_count", 1);
    check_parse_error("3 0 0\n1 0\n", "agplib.truncated", 2);
    check_parse_error("3 0 0\n1 0\n0 1.5\n", "agplib.bad_rational", 3);
    check_parse_error("3 0 0\n1 0\n0 1/-2\n", "agplib.bad_rational", 3);
    check_parse_error("3 0 0\n1 0\n0 1/0\n", "agplib.zero_denominator", 3);
    check_parse_error("3 0 0\n0 0\n0 1\n", "agplib.repeated_vertex", 2);
    check_parse_error("3 0 0 1 1 2 2\n", "agplib.degenerate", 1);
    check_parse_error("3 0 0 1 0 0 1\n1\n3 0 0 1 0\n", "agplib.truncated", 3);
    check_parse_error("3 0 0 1 0 0 1\n0\n7\n", "agplib.trailing", 3);
    check_parse_error("3 0 0 1 0 0 1\n-1\n", "agplib.bad_count", 2);
    CHECK_THROWS_AS(io::read_agplib(test::data_path("agp/no-such-file.pol")), io_error);
}
