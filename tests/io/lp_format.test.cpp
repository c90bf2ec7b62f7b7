// Tests of io/lp_format.hpp: exact CPLEX LP text for small problems, name
// sanitising, line wrapping and the file overload.
#include <scanplan/io/lp_format.hpp>
#include <scanplan/io/mps.hpp>

#include <doctest/doctest.h>

#include "../support/temp_dir.hpp"

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace {

using scanplan::io::write_lp;
using scanplan::lp::inf;
using scanplan::lp::lp_problem;
using scanplan::lp::objective_sense;
using scanplan::lp::var_kind;

std::string lp_text(const lp_problem& p) {
    std::ostringstream out;
    write_lp(p, out);
    return out.str();
}

/// A problem touching every part of the writer.
lp_problem small_problem() {
    lp_problem p;
    p.name = "small";
    p.objective_name = "cost";
    p.objective_offset = 4.5;
    p.add_column(2.0, 0.0, 4.0, {}, {}, "x");
    p.add_column(-3.0, -2.0, 3.0, {}, {}, "y", var_kind::integer);
    p.add_column(1.0, 0.0, 1.0, {}, {}, "z", var_kind::integer);
    p.add_column(0.0, -inf, inf, {}, {}, "u");
    p.add_column(0.5, -inf, 2.0, {}, {}, "v");
    p.add_column(0.0, 2.5, 2.5, {}, {}, "w");
    p.add_column(0.0, 1.0, inf, {}, {}, "2bad name");
    p.add_column(0.0, 0.0, inf, {}, {}, "n", var_kind::integer);
    auto row = [&](double lo, double hi, std::vector<int> cols, std::vector<double> vals, const char* name) {
        p.add_row(lo, hi, cols, vals, name);
    };
    row(1.0, inf, {0, 1}, {1.0, 1.0}, "c1");
    row(-inf, 2.0, {0, 1}, {1.0, -1.0}, "c2");
    row(3.0, 3.0, {0, 2}, {1.0, 1.0}, "c3");
    row(-1.0, 5.0, {1, 3}, {1.0, 1.0}, "band");
    row(-inf, inf, {4}, {1.0}, "spare");
    row(-inf, 7.0, {}, {}, "");
    row(2.0, 2.0, {5, 6}, {1.0, 1.0}, "e12");
    return p;
}

} // namespace

TEST_SUITE("io") {

TEST_CASE("lp_format: the exact text of a small problem") {
    CHECK(lp_text(small_problem()) == "\\ Problem name: small\n"
                                      "Minimize\n"
                                      " cost: 2 x - 3 y + z + 0.5 v + 4.5\n"
                                      "Subject To\n"
                                      " c1: x + y >= 1\n"
                                      " c2: x - y <= 2\n"
                                      " c3: x + z = 3\n"
                                      " band_lo: y + u >= -1\n"
                                      " band_hi: y + u <= 5\n"
                                      "\\ row spare is free and is left out\n"
                                      " R5: 0 x <= 7\n"
                                      " _e12: w + _2bad_name = 2\n"
                                      "Bounds\n"
                                      " x <= 4\n"
                                      " -2 <= y <= 3\n"
                                      " u free\n"
                                      " -inf <= v <= 2\n"
                                      " w = 2.5\n"
                                      " _2bad_name >= 1\n"
                                      "General\n"
                                      " y n\n"
                                      "Binary\n"
                                      " z\n"
                                      "End\n");
}

TEST_CASE("lp_format: maximisation, negative first terms, empty objective, no names") {
    lp_problem p;
    p.sense = objective_sense::maximize;
    p.objective_offset = -1.0;
    p.add_column(-1.0, 0.0, inf);
    p.add_column(-2.5, -3.0, inf);
    const std::vector<int> cols{0, 1};
    const std::vector<double> vals{-1.0, 1e-5};
    p.add_row(-inf, 1e30, cols, vals);
    CHECK(lp_text(p) == "Maximize\n"
                        " obj: - C0 - 2.5 C1 - 1\n"
                        "Subject To\n"
                        " R0: - C0 + 1e-05 C1 <= 1e+30\n"
                        "Bounds\n"
                        " C1 >= -3\n"
                        "End\n");
    p.cost = {0.0, 0.0};
    p.objective_offset = 0.0;
    CHECK(lp_text(p).find(" obj: 0 C0\n") != std::string::npos);
    p.objective_offset = 3.0;
    CHECK(lp_text(p).find(" obj: 3\n") != std::string::npos);
}

TEST_CASE("lp_format: names are made legal and unique") {
    lp_problem p;
    for (const char* name : {"free", "st", "End", "inf", "x:y<z", "a b", "a_b", ".dot", "E7", "ee", "e", "eta"})
        p.add_column(1.0, 0.0, inf, {}, {}, name);
    p.objective_name = "R0";
    const std::vector<int> cols{0};
    const std::vector<double> vals{1.0};
    p.add_row(1.0, inf, cols, vals, "R0");
    p.add_row(1.0, 2.0, cols, vals, "band");
    p.add_row(1.0, inf, cols, vals, "band_lo");
    const std::string text = lp_text(p);
    // The objective (named R0) lists every column, wrapped before 80 characters.
    CHECK(text.find("\n R0: _free + _st + _End + _inf + x_y_z + a_b + a_b_1 + _.dot + _E7 + _ee + _e\n + eta\n") !=
          std::string::npos);
    CHECK(text.find(" R0_1: _free >= 1\n") != std::string::npos);
    CHECK(text.find(" band_lo_1: _free >= 1\n") != std::string::npos);
    CHECK(text.find(" band_hi: _free <= 2\n") != std::string::npos);
    CHECK(text.find(" band_lo: _free >= 1\n") != std::string::npos);
}

TEST_CASE("lp_format: long expressions wrap and no line reaches 255 characters") {
    lp_problem p;
    std::vector<int> cols;
    std::vector<double> vals;
    for (int j = 0; j < 300; ++j) {
        p.add_column(1.0 / (j + 3), 0.0, inf, {}, {}, std::string(j == 7 ? 400 : 40, 'v') + std::to_string(j));
        cols.push_back(j);
        vals.push_back(-1.0 / (j + 7));
    }
    p.add_row(-1.0, 1.0, cols, vals, std::string(300, 'r'));
    const std::string text = lp_text(p);
    std::istringstream in(text);
    std::size_t lines = 0;
    for (std::string line; std::getline(in, line); ++lines) {
        CAPTURE(line);
        CHECK(line.size() < 255);
    }
    CHECK(lines > 600);
    CHECK(text.find(std::string(40, 'v') + "299") != std::string::npos);
    CHECK(text.find(std::string(128, 'v')) != std::string::npos); // the 400-character name, cut to 128
    CHECK(text.find(std::string(129, 'v')) == std::string::npos);
}

TEST_CASE("lp_format: every data file writes, file overload and io_error") {
    for (const char* f : {"netlib/afiro.mps.gz", "netlib/adlittle.mps.gz", "miplib3/p0033.mps.gz", "miplib3/flugpl.mps.gz"}) {
        CAPTURE(f);
        const lp_problem p = scanplan::io::read_mps(std::string(SCANPLAN_TEST_DATA) + "/" + f);
        const std::string text = lp_text(p);
        CHECK(text.substr(text.size() - 4) == "End\n");
        std::istringstream in(text);
        for (std::string line; std::getline(in, line);) CHECK(line.size() < 255);
    }
    const lp_problem p = small_problem();
    const scanplan::test::temp_dir dir;
    const std::string path = dir.file("small.lp");
    write_lp(p, path);
    {
        std::ifstream in(path, std::ios::binary);
        const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        CHECK(text == lp_text(p));
    }
    std::filesystem::remove(path);
    try {
        write_lp(p, std::string("/nonexistent_dir_scanplan/x.lp"));
        FAIL("no exception");
    } catch (const scanplan::io_error& e) {
        CHECK(e.id() == "scanplan.io_error.file.open_failed");
    }
    lp_problem bad = p;
    bad.col_lower[0] = inf;
    CHECK_THROWS_AS(lp_text(bad), scanplan::invalid_argument);
}

} // TEST_SUITE
