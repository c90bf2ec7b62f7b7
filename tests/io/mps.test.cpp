// Tests of io/mps.hpp and io/detail/text_source.hpp: the netlib and MIPLIB 3
// files, a hand-written problem with every feature, round trips and every error.
#include <scanplan/io/mps.hpp>

#include <doctest/doctest.h>

#include "../support/temp_dir.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace {

using scanplan::io::mps_format;
using scanplan::io::parse_mps;
using scanplan::io::read_mps;
using scanplan::io::write_mps;
using scanplan::lp::inf;
using scanplan::lp::lp_problem;
using scanplan::lp::objective_sense;
using scanplan::lp::var_kind;

const std::string data_dir = SCANPLAN_TEST_DATA;

template <class T>
std::string vector_difference(const char* what, const std::vector<T>& a, const std::vector<T>& b) {
    if (a.size() != b.size())
        return std::string(what) + " sizes " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
    for (std::size_t k = 0; k < a.size(); ++k)
        if (!(a[k] == b[k])) return std::string(what) + " differ at " + std::to_string(k);
    return {};
}

/// Empty when the problems hold the same data, else the first difference.
std::string difference(const lp_problem& a, const lp_problem& b) {
    if (a.name != b.name) return "name '" + a.name + "' vs '" + b.name + "'";
    if (a.sense != b.sense) return "sense";
    if (a.objective_name != b.objective_name) return "objective name '" + a.objective_name + "' vs '" + b.objective_name + "'";
    if (a.objective_offset != b.objective_offset)
        return "offset " + std::to_string(a.objective_offset) + " vs " + std::to_string(b.objective_offset);
    for (const std::string& d :
         {vector_difference("cost", a.cost, b.cost), vector_difference("col_lower", a.col_lower, b.col_lower),
          vector_difference("col_upper", a.col_upper, b.col_upper), vector_difference("col_kind", a.col_kind, b.col_kind),
          vector_difference("col_names", a.col_names, b.col_names), vector_difference("row_lower", a.row_lower, b.row_lower),
          vector_difference("row_upper", a.row_upper, b.row_upper), vector_difference("row_names", a.row_names, b.row_names),
          vector_difference("matrix start", a.matrix.start, b.matrix.start),
          vector_difference("matrix index", a.matrix.index, b.matrix.index),
          vector_difference("matrix value", a.matrix.value, b.matrix.value)})
        if (!d.empty()) return d;
    if (a.matrix.num_rows != b.matrix.num_rows || a.matrix.num_cols != b.matrix.num_cols) return "matrix shape";
    return {};
}

lp_problem round_trip(const lp_problem& p) {
    std::ostringstream out;
    write_mps(p, out);
    return parse_mps(out.str(), "<written>");
}

struct error_result {
    std::string id;
    std::size_t line = 0;
    std::string what;
};

error_result parse_failure(std::string_view text, mps_format f = mps_format::detect) {
    try {
        (void)parse_mps(text, "case.mps", f);
    } catch (const scanplan::parse_error& e) {
        return {e.id(), e.line(), e.what()};
    }
    return {"(no error)", 0, ""};
}

/// A fixed-format card with the given fields at their columns.
std::string card(const std::array<std::string_view, 6>& field) {
    static constexpr std::array<std::size_t, 6> start{1, 4, 14, 24, 39, 49};
    std::string line;
    for (std::size_t k = 0; k < field.size(); ++k) {
        if (field[k].empty()) continue;
        line.resize(start[k], ' ');
        line += field[k];
    }
    return line;
}

/// Lines of an MPS text: section headers as they are; data lines as fields
/// separated by '|' (leading '|' = empty first field). Built as free or fixed text.
std::string mps_text(const std::vector<std::string_view>& lines, bool fixed) {
    std::string text;
    for (std::string_view l : lines) {
        if (l.find('|') == std::string_view::npos) {
            text += std::string(l) + "\n";
            continue;
        }
        std::array<std::string_view, 6> field{};
        std::size_t k = 0;
        while (k < field.size()) {
            const std::size_t bar = l.find('|');
            field[k++] = l.substr(0, bar);
            if (bar == std::string_view::npos) break;
            l.remove_prefix(bar + 1);
        }
        if (fixed) {
            text += card(field) + "\n";
        } else {
            std::string line = "   ";
            for (std::string_view f : field)
                if (!f.empty()) line.append(" ").append(f);
            text += line + "\n";
        }
    }
    return text;
}

// Every reader feature in one problem (see expected_all_features).
const std::vector<std::string_view> all_features_lines{
    "* every feature of the reader",
    "NAME          ALLFEATURES",
    "OBJSENSE",
    "|MAX",
    "ROWS",
    "N|COST",
    "L|LIM1",
    "G|LIM2",
    "E|MYEQN",
    "N|SPARE",
    "E|EQNEG",
    "G|RNGG",
    "L|RNGL",
    "COLUMNS",
    "|X1|COST|1|LIM1|1",
    "|X1|LIM2|1.|SPARE|3",
    "|M1|'MARKER'||'INTORG'",
    "|X2|COST|2|LIM1|1",
    "|X2|MYEQN|-1",
    "|X3|COST|-1|MYEQN|+1",
    "|M2|'MARKER'||'INTEND'",
    "|X4|COST|1.5|EQNEG|2",
    "|X5|RNGG|1|RNGL|1",
    "|X6|RNGG|-1",
    "|X7|COST|3",
    "|X8|LIM2|.5",
    "|X9|RNGL|1e-3",
    "|X10|EQNEG|-1",
    "|X4|RNGG|4",
    "RHS",
    "|RHS|COST|-7.5|LIM1|4",
    "|RHS|LIM2|1|MYEQN|7",
    "|RHS|EQNEG|3|RNGG|2",
    "|RHS|RNGL|10|SPARE|99",
    "|RHS2|LIM1|99",
    "RANGES",
    "|RNG|MYEQN|2.5|EQNEG|-1.5",
    "|RNG|RNGG|4|RNGL|-3",
    "|RNG2|LIM1|1",
    "BOUNDS",
    "UP|BND|X1|4",
    "LO|BND|X2|-1",
    "UP|BND|X2|5",
    "MI|BND|X3",
    "UP|BND|X3|8",
    "FX|BND|X4|2.5",
    "FR|BND|X5",
    "LO|BND|X6|1",
    "PL|BND|X6",
    "BV|BND|X7",
    "LI|BND|X8|-3",
    "UI|BND|X8|7",
    "UP|BND|X9|-2",
    "UI|BND|X10|-4",
    "UP|BND2|X1|100",
    "ENDATA",
};

lp_problem expected_all_features() {
    lp_problem p;
    p.name = "ALLFEATURES";
    p.sense = objective_sense::maximize;
    p.objective_name = "COST";
    p.objective_offset = 7.5;
    p.cost = {1, 2, -1, 1.5, 0, 0, 3, 0, 0, 0};
    p.col_lower = {0, -1, -inf, 2.5, -inf, 1, 0, -3, -inf, -inf};
    p.col_upper = {4, 5, 8, 2.5, inf, inf, 1, 7, -2, -4};
    const var_kind c = var_kind::continuous, i = var_kind::integer;
    p.col_kind = {c, i, i, c, c, c, i, i, c, i};
    p.col_names = {"X1", "X2", "X3", "X4", "X5", "X6", "X7", "X8", "X9", "X10"};
    p.row_names = {"LIM1", "LIM2", "MYEQN", "EQNEG", "RNGG", "RNGL"};
    p.row_lower = {-inf, 1, 7, 1.5, 2, 7};
    p.row_upper = {4, inf, 9.5, 3, 6, 10};
    p.matrix = scanplan::lp::csc_matrix::from_triplets(
        6, 10,
        {{0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {2, 1, -1}, {2, 2, 1}, {3, 3, 2}, {4, 3, 4}, {4, 4, 1}, {5, 4, 1},
         {4, 5, -1}, {1, 7, 0.5}, {5, 8, 1e-3}, {3, 9, -1}});
    return p;
}

struct data_file {
    const char* path;
    int rows;
    int cols;
    std::size_t nonzeros;
    int integers;
};

// Rows without the objective, columns and matrix nonzeros counted from the
// decompressed files with zcat | awk; integer counts from the MIPLIB headers.
constexpr std::array<data_file, 21> data_files{{
    {"netlib/adlittle.mps.gz", 56, 97, 383, 0},   {"netlib/afiro.mps.gz", 27, 32, 83, 0},
    {"netlib/blend.mps.gz", 74, 83, 491, 0},      {"netlib/israel.mps.gz", 174, 142, 2269, 0},
    {"netlib/kb2.mps.gz", 43, 41, 286, 0},        {"netlib/recipe.mps.gz", 91, 180, 663, 0},
    {"netlib/sc105.mps.gz", 105, 103, 280, 0},    {"netlib/sc50a.mps.gz", 50, 48, 130, 0},
    {"netlib/sc50b.mps.gz", 50, 48, 118, 0},      {"netlib/share2b.mps.gz", 96, 79, 694, 0},
    {"netlib/stocfor1.mps.gz", 117, 111, 447, 0}, {"miplib3/bell5.mps.gz", 91, 104, 266, 58},
    {"miplib3/egout.mps.gz", 98, 141, 282, 55},   {"miplib3/enigma.mps.gz", 21, 100, 289, 100},
    {"miplib3/flugpl.mps.gz", 18, 18, 46, 11},    {"miplib3/lseu.mps.gz", 28, 89, 309, 89},
    {"miplib3/mod008.mps.gz", 6, 319, 1243, 319}, {"miplib3/p0033.mps.gz", 16, 33, 98, 33},
    {"miplib3/p0201.mps.gz", 133, 201, 1923, 201}, {"miplib3/p0282.mps.gz", 241, 282, 1966, 282},
    {"miplib3/stein27.mps.gz", 118, 27, 378, 27},
}};

int count_integers(const lp_problem& p) {
    int k = 0;
    for (var_kind v : p.col_kind) k += v == var_kind::integer ? 1 : 0;
    return k;
}

std::size_t column_of(const lp_problem& p, const std::string& name) {
    for (std::size_t j = 0; j < p.col_names.size(); ++j)
        if (p.col_names[j] == name) return j;
    FAIL("no column " << name);
    return 0;
}

std::size_t row_of(const lp_problem& p, const std::string& name) {
    for (std::size_t i = 0; i < p.row_names.size(); ++i)
        if (p.row_names[i] == name) return i;
    FAIL("no row " << name);
    return 0;
}

double coefficient(const lp_problem& p, std::size_t row, std::size_t col) {
    for (int k = p.matrix.start[col]; k < p.matrix.start[col + 1]; ++k)
        if (static_cast<std::size_t>(p.matrix.index[static_cast<std::size_t>(k)]) == row)
            return p.matrix.value[static_cast<std::size_t>(k)];
    return 0.0;
}


const char* const preamble = "NAME t\nROWS\n N obj\n L r1\n G r2\nCOLUMNS\n"; // data starts on line 7

} // namespace

TEST_SUITE("io") {

TEST_CASE("mps: afiro has the known size, entries and right-hand sides") {
    const lp_problem p = read_mps(data_dir + "/netlib/afiro.mps.gz");
    CHECK(p.name == "AFIRO");
    CHECK(p.objective_name == "COST");
    CHECK(p.sense == objective_sense::minimize);
    CHECK(p.objective_offset == 0.0);
    CHECK(p.num_rows() == 27);
    CHECK(p.num_cols() == 32);
    CHECK(p.matrix.nonzeros() == 83);
    CHECK(std::count_if(p.cost.begin(), p.cost.end(), [](double c) { return c != 0.0; }) == 5);
    CHECK_NOTHROW(p.validate());
    // "    X01       X48               .301   R09                -1."
    const std::size_t x01 = column_of(p, "X01");
    CHECK(coefficient(p, row_of(p, "X48"), x01) == 0.301);
    CHECK(coefficient(p, row_of(p, "R09"), x01) == -1.0);
    CHECK(coefficient(p, row_of(p, "R10"), x01) == -1.06);
    CHECK(p.cost[column_of(p, "X02")] == -0.4);
    // RHS: X50 (L row) 310, R23 (E row) 44; R09 (E row) has none.
    CHECK(p.row_lower[row_of(p, "X50")] == -inf);
    CHECK(p.row_upper[row_of(p, "X50")] == 310.0);
    CHECK(p.row_lower[row_of(p, "R23")] == 44.0);
    CHECK(p.row_upper[row_of(p, "R23")] == 44.0);
    CHECK(p.row_lower[row_of(p, "R09")] == 0.0);
    for (std::size_t j = 0; j < p.col_lower.size(); ++j) {
        CHECK(p.col_lower[j] == 0.0);
        CHECK(p.col_upper[j] == inf);
    }
}

TEST_CASE("mps: p0033 has 33 binary columns, flugpl has general integers") {
    const lp_problem p = read_mps(data_dir + "/miplib3/p0033.mps.gz");
    CHECK(p.num_cols() == 33);
    CHECK(p.num_rows() == 16);
    CHECK(count_integers(p) == 33);
    for (std::size_t j = 0; j < 33; ++j) {
        CHECK(p.col_lower[j] == 0.0);
        CHECK(p.col_upper[j] == 1.0);
    }
    const lp_problem f = read_mps(data_dir + "/miplib3/flugpl.mps.gz");
    CHECK(count_integers(f) == 11);
    const std::size_t stm1 = column_of(f, "STM1"), stm2 = column_of(f, "STM2"), anm1 = column_of(f, "ANM1");
    CHECK(f.col_kind[stm1] == var_kind::continuous); // before the first marker
    CHECK(f.col_kind[stm2] == var_kind::integer);
    CHECK(f.col_lower[stm2] == 57.0);
    CHECK(f.col_upper[stm2] == 75.0);
    CHECK(f.col_lower[anm1] == 0.0);
    CHECK(f.col_upper[anm1] == 18.0);
}

TEST_CASE("mps: all netlib and MIPLIB 3 files parse, identically in free, fixed and detect format") {
    for (const data_file& d : data_files) {
        CAPTURE(d.path);
        const std::string path = data_dir + "/" + d.path;
        const lp_problem p = read_mps(path);
        CHECK(p.num_rows() == d.rows);
        CHECK(p.num_cols() == d.cols);
        CHECK(p.matrix.nonzeros() == d.nonzeros);
        CHECK(count_integers(p) == d.integers);
        CHECK_NOTHROW(p.validate());
        CHECK(difference(p, read_mps(path, mps_format::free)) == "");
        CHECK(difference(p, read_mps(path, mps_format::fixed)) == "");
    }
}

TEST_CASE("mps: write then parse gives the same problem for every data file") {
    for (const data_file& d : data_files) {
        CAPTURE(d.path);
        const lp_problem p = read_mps(data_dir + "/" + d.path);
        CHECK(difference(p, round_trip(p)) == "");
    }
}

TEST_CASE("mps: a hand-written problem with every feature reads exactly") {
    const lp_problem expected = expected_all_features();
    const std::string free_text = mps_text(all_features_lines, false);
    const std::string fixed_text = mps_text(all_features_lines, true);
    CHECK(difference(parse_mps(free_text), expected) == "");
    CHECK(difference(parse_mps(free_text, "x", mps_format::free), expected) == "");
    CHECK(difference(parse_mps(fixed_text, "x", mps_format::fixed), expected) == "");
    CHECK(difference(parse_mps(fixed_text), expected) == "");
    CHECK(difference(round_trip(expected), expected) == "");

    std::string crlf;
    for (char ch : free_text) crlf += ch == '\n' ? std::string("\r\n") : std::string(1, ch);
    CHECK(difference(parse_mps(crlf), expected) == "");
}

TEST_CASE("mps: fixed format with spaces in names, detect falls back to it") {
    const std::vector<std::string_view> lines{
        "NAME          FIXED SPACES",
        "ROWS",
        "N|COST",
        "L|LIM 1",
        "G|LIM 2",
        "COLUMNS",
        "|X 1|COST|1.0|LIM 1|1.0",
        "|X 1|LIM 2|1.0",
        "|X 2|COST|2.0|LIM 2|-1.0",
        "RHS",
        "|RHS|LIM 1|4.0|LIM 2|1.0",
        "BOUNDS",
        "UP|BND|X 1|3.0",
        "ENDATA",
    };
    const std::string text = mps_text(lines, true);
    const lp_problem p = parse_mps(text);
    CHECK(p.name == "FIXED SPACES");
    CHECK(p.row_names == std::vector<std::string>{"LIM 1", "LIM 2"});
    CHECK(p.col_names == std::vector<std::string>{"X 1", "X 2"});
    CHECK(p.cost == std::vector<double>{1.0, 2.0});
    CHECK(p.row_upper[0] == 4.0);
    CHECK(p.row_lower[1] == 1.0);
    CHECK(p.col_upper[0] == 3.0);
    CHECK(coefficient(p, 1, 1) == -1.0);
    CHECK(difference(p, parse_mps(text, "x", mps_format::fixed)) == "");
    const error_result as_free = parse_failure(text, mps_format::free);
    CHECK(as_free.id == "scanplan.parse_error.mps.bad_field_count");
    CHECK(as_free.line == 4);

    // Written back in free format the blanks become '_'.
    const lp_problem q = round_trip(p);
    CHECK(q.col_names == std::vector<std::string>{"X_1", "X_2"});
    CHECK(q.row_names == std::vector<std::string>{"LIM_1", "LIM_2"});
    CHECK(q.cost == p.cost);
}

TEST_CASE("mps: detect reports the error of the parse that got further") {
    // Fixed file with spaces in names and an unknown row on line 8: the free
    // parse stops at line 4, the fixed parse at line 8, which is reported.
    const std::vector<std::string_view> lines{
        "NAME", "ROWS", "N|COST", "L|LIM 1", "COLUMNS", "|X 1|COST|1", "|X 1|LIM 1|1", "|X 2|NOPE|1", "ENDATA",
    };
    const error_result e = parse_failure(mps_text(lines, true));
    CHECK(e.id == "scanplan.parse_error.mps.unknown_row");
    CHECK(e.line == 8);
    // A free file with long names and an error: fixed fails early (text
    // outside the fields), so the free error is reported.
    const std::string text = "NAME\nROWS\n N  objective_row\n L  a_long_row_name\nCOLUMNS\n"
                             "    a_long_column_name  a_long_row_name  1.5.1\nENDATA\n";
    const error_result f = parse_failure(text);
    CHECK(f.id == "scanplan.parse_error.mps.bad_number");
    CHECK(f.line == 6);
    CHECK(parse_failure(text, mps_format::fixed).id == "scanplan.parse_error.mps.bad_fixed_field");
}

TEST_CASE("mps: OBJSENSE forms, OBJNAME and extra N rows") {
    const std::string body = "ROWS\n N obj\n N other\n L r\nCOLUMNS\n x obj 1 other 5\n x r 1\nRHS\n rhs r 2 other 9\nENDATA\n";
    CHECK(parse_mps("NAME\n" + body).sense == objective_sense::minimize);
    CHECK(parse_mps("NAME\nOBJSENSE\n    MAX\n" + body).sense == objective_sense::maximize);
    CHECK(parse_mps("NAME\nOBJSENSE\n    MAXIMIZE\n" + body).sense == objective_sense::maximize);
    CHECK(parse_mps("NAME\nOBJSENSE\nMAX\n" + body).sense == objective_sense::maximize);
    CHECK(parse_mps("NAME\nOBJSENSE MAX\n" + body).sense == objective_sense::maximize);
    CHECK(parse_mps("NAME\nOBJSENSE\n    MIN\n" + body).sense == objective_sense::minimize);
    const lp_problem p = parse_mps("NAME\n" + body);
    CHECK(p.objective_name == "obj");
    CHECK(p.num_rows() == 1);
    CHECK(p.cost == std::vector<double>{1.0});
    CHECK(p.matrix.nonzeros() == 1);
    const lp_problem q = parse_mps("NAME\nOBJNAME\n    other\n" + body);
    CHECK(q.objective_name == "other");
    CHECK(q.cost == std::vector<double>{5.0});
    CHECK(q.objective_offset == -9.0);
    CHECK(q.num_rows() == 1);
}

TEST_CASE("mps: RHS on the objective is the negated offset, negative UP rule") {
    const std::string head = "NAME\nROWS\n N obj\nCOLUMNS\n x obj 1\n y obj 1\n z obj 1\nRHS\n rhs obj 12.5\nBOUNDS\n";
    const lp_problem p = parse_mps(head + " UP bnd x -5\n LO bnd y 0\n UP bnd y -5\n UP bnd z -5\n LO bnd z -10\nENDATA\n");
    CHECK(p.objective_offset == -12.5);
    CHECK(p.col_lower == std::vector<double>{-inf, 0.0, -10.0});
    CHECK(p.col_upper == std::vector<double>{-5.0, -5.0, -5.0});
    CHECK(difference(round_trip(p), p) == "");
    // Bounds without a set name, a value after FR, and infinite values.
    const lp_problem q = parse_mps(head + " UP x 3\n FR bnd y 0\n UP bnd z inf\n MI z\nENDATA\n");
    CHECK(q.col_upper == std::vector<double>{3.0, inf, inf});
    CHECK(q.col_lower == std::vector<double>{0.0, -inf, -inf});
}

TEST_CASE("mps: numbers") {
    auto value = [](const std::string& text) {
        const lp_problem p = parse_mps("NAME\nROWS\n N obj\nCOLUMNS\n x obj " + text + "\nENDATA\n");
        return p.cost.at(0);
    };
    CHECK(value("1.") == 1.0);
    CHECK(value(".5") == 0.5);
    CHECK(value("-.4") == -0.4);
    CHECK(value("+2") == 2.0);
    CHECK(value("-1e-3") == -1e-3);
    CHECK(value("1E5") == 1e5);
    CHECK(value("0.1") == 0.1);
    for (const char* bad : {"1.2.3", "abc", "nan", "NaN", "1e", "+-1", "--1", "1,5", "0x10", "inf", "-infinity", "1e400"}) {
        CAPTURE(bad);
        const error_result e = parse_failure(std::string("NAME\nROWS\n N obj\nCOLUMNS\n x obj ") + bad + "\nENDATA\n");
        CHECK(e.id == "scanplan.parse_error.mps.bad_number");
        CHECK(e.line == 5);
    }
}

TEST_CASE("mps: a split column gets its entries appended") {
    const lp_problem p = parse_mps(std::string(preamble) + " x r1 1\n y r1 2\n x r2 3 obj 4\nENDATA\n");
    CHECK(p.col_names == std::vector<std::string>{"x", "y"});
    CHECK(p.cost == std::vector<double>{4.0, 0.0});
    CHECK(coefficient(p, 0, 0) == 1.0);
    CHECK(coefficient(p, 1, 0) == 3.0);
    CHECK(coefficient(p, 0, 1) == 2.0);
}

TEST_CASE("mps: malformed input throws parse_error with id, file and line") {
    struct error_case {
        std::string text;
        const char* id;
        std::size_t line;
        mps_format format = mps_format::detect;
    };
    const std::string pre = preamble;
    const std::string fixed_pre = "NAME t\nROWS\n N  obj\n L  r1\n G  r2\nCOLUMNS\n";
    const std::vector<error_case> cases{
        {"NAME t\nCOLUMNS\n x obj 1\nENDATA\n", "mps.missing_section", 2},
        {"NAME t\nROWS\n N obj\nENDATA\n", "mps.missing_section", 4},
        {"NAME t\nROWS\n N obj\nRHS\n", "mps.missing_section", 4},
        {"NAME t\nROWS\n N obj\nCOLUMNS\n x obj 1\n", "mps.missing_endata", 5},
        {pre + " x r1 1\n", "mps.missing_endata", 7},
        {pre + " x obj 1 r9 2\nENDATA\n", "mps.unknown_row", 7},
        {pre + " x r1 1\nRHS\n rhs r3 1\nENDATA\n", "mps.unknown_row", 9},
        {pre + " x r1 1\nRANGES\n rng r3 1\nENDATA\n", "mps.unknown_row", 9},
        {pre + " x r1 1.2.3\nENDATA\n", "mps.bad_number", 7},
        {pre + " x r1 1\nRHS\n rhs r1 abc\nENDATA\n", "mps.bad_number", 9},
        {pre + " x r1 1\nBOUNDS\n UP bnd x nan\nENDATA\n", "mps.bad_number", 9},
        {pre + " x r1 1 r1 2\nENDATA\n", "mps.duplicate_entry", 7},
        {pre + " x obj 1\n x obj 2\nENDATA\n", "mps.duplicate_entry", 8},
        {pre + " x r1 1\n y r1 1\n x r1 3\nENDATA\n", "mps.duplicate_entry", 9},
        {pre + " x obj 1\n y r1 1\n x r2 1 obj 2\nENDATA\n", "mps.duplicate_entry", 9},
        {"NAME t\nROWS\n N obj\n L r1\n G r1\n", "mps.duplicate_row", 5},
        {"NAME t\nROWS\n N obj\n L obj\n", "mps.duplicate_row", 4},
        {pre + " x r1 1\nRHS\n rhs r1 1 r1 2\nENDATA\n", "mps.duplicate_rhs", 9},
        {pre + " x r1 1\nRHS\n rhs r1 1\n rhs r2 1\n rhs r1 2\nENDATA\n", "mps.duplicate_rhs", 11},
        {pre + " x r1 1\nRHS\n rhs obj 1\n rhs obj 2\nENDATA\n", "mps.duplicate_rhs", 10},
        {pre + " x r1 1\nRANGES\n rng r1 1\n rng r1 2\nENDATA\n", "mps.duplicate_range", 10},
        {pre + " x r1 1\nSOS\n", "mps.unknown_section", 8},
        {"NAME t\nROWS\n N obj\n X r3\n", "mps.bad_row_type", 4},
        {"NAME t\nROWS\n N obj\n NE r3\n", "mps.bad_row_type", 4},
        {pre + " x r1 1\nBOUNDS\n SC bnd x 1\nENDATA\n", "mps.bad_bound_type", 9},
        {pre + " x r1 1\nBOUNDS\n UP bnd y 1\nENDATA\n", "mps.unknown_column", 9},
        {pre + " x r1 1\nBOUNDS\n LO bnd x inf\nENDATA\n", "mps.bad_bound", 9},
        {pre + " x r1 1\nBOUNDS\n FX bnd x -inf\nENDATA\n", "mps.bad_bound", 9},
        {pre + " x r1 1\nBOUNDS\n UP bnd x -inf\nENDATA\n", "mps.bad_bound", 9},
        {"NAME t\nROWS\n L r1\nCOLUMNS\n", "mps.no_objective", 4},
        {"NAME t\nOBJNAME\n o2\nROWS\n N o1\n L r1\nCOLUMNS\n", "mps.no_objective", 7},
        {pre + " m 'MARKER' 'INTEND'\nENDATA\n", "mps.bad_marker", 7},
        {pre + " m 'MARKER' 'INTORG'\n m 'MARKER' 'INTORG'\nENDATA\n", "mps.bad_marker", 8},
        {pre + " m 'MARKER' 'FOO'\nENDATA\n", "mps.bad_marker", 7},
        {"NAME t\nOBJSENSE\n    UP\n", "mps.bad_objsense", 3},
        {"NAME t\nOBJSENSE SIDEWAYS\n", "mps.bad_objsense", 2},
        {pre + " x r1\nENDATA\n", "mps.bad_field_count", 7},
        {pre + " x r1 1 r2\nENDATA\n", "mps.bad_field_count", 7},
        {"NAME t\nROWS\n N obj extra\n", "mps.bad_field_count", 3},
        {pre + " x r1 1\nBOUNDS\n UP x\nENDATA\n", "mps.bad_field_count", 9},
        {pre + " x r1 1\nRHS\n r1\nENDATA\n", "mps.bad_field_count", 9},
        {"NAME t\nROWS\n N obj\nROWS\n", "mps.section_order", 4},
        {"ROWS\n N obj\nNAME t\n", "mps.section_order", 3},
        {pre + " x r1 1\nRHS\nBOUNDS\nRHS\n", "mps.section_order", 10},
        {"NAME t\nROWS\n N obj\nOBJNAME\n", "mps.section_order", 4},
        {"* comment\n  x y\nNAME t\n", "mps.unexpected_data", 2},
        {"NAME t\n  more name\n", "mps.unexpected_data", 2},
        {fixed_pre + "    x         r1           1                 junk\nENDATA\n", "mps.bad_fixed_field", 7,
         mps_format::fixed},
        {fixed_pre + "    x        r1            1\nENDATA\n", "mps.bad_fixed_field", 7, mps_format::fixed},
        {fixed_pre + "    x         r1           1\nBOUNDS\n UP BND       y            1\nENDATA\n",
         "mps.unknown_column", 9, mps_format::fixed},
    };
    for (const error_case& c : cases) {
        CAPTURE(c.text);
        const error_result e = parse_failure(c.text, c.format);
        CHECK(e.id == std::string("scanplan.parse_error.") + c.id);
        CHECK(e.line == c.line);
        CHECK(e.what.find(std::string("case.mps:").append(std::to_string(c.line)).append(": ")) != std::string::npos);
    }
}

TEST_CASE("mps: the writer keeps ranges exact, names unique and empty columns") {
    // Boxed rows with awkward bounds must come back bit for bit.
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    std::uniform_int_distribution<int> exponent(-12, 12);
    lp_problem p;
    p.add_column(1.0, 0.0, inf);
    for (int k = 0; k < 2000; ++k) {
        const double a = unit(rng) * std::pow(10.0, exponent(rng));
        const double b = a + std::fabs(unit(rng)) * std::pow(10.0, exponent(rng));
        if (a == b) continue;
        p.row_lower.push_back(a);
        p.row_upper.push_back(b);
        p.row_names.emplace_back();
    }
    p.row_lower.push_back(0.1);
    p.row_upper.push_back(0.3);
    p.row_names.emplace_back();
    p.matrix = scanplan::lp::csc_matrix::from_triplets(p.num_rows(), 1, {{0, 0, 1.0}});
    const lp_problem q = round_trip(p);
    CHECK(q.row_lower == p.row_lower);
    CHECK(q.row_upper == p.row_upper);
    CHECK(q.row_names[0] == "R0");
    CHECK(q.col_names[0] == "C0");
    CHECK(q.objective_name == "OBJ");

    // Empty, blank and repeated names; an empty column; no names at all.
    lp_problem r;
    r.add_column(0.0, 0.0, inf, {}, {}, "R0");
    r.add_column(2.0, -inf, inf, {}, {}, "a b");
    r.add_column(0.0, 1.0, 2.0, {}, {}, "a_b");
    r.add_column(0.0, 0.0, 1.0, {}, {}, "", var_kind::integer);
    const std::vector<int> cols{0, 1};
    const std::vector<double> vals{1.0, -1.0};
    r.add_row(-inf, 1.0, cols, vals, "R1");
    r.add_row(2.0, 2.0, cols, vals, "");
    r.add_row(-inf, 3.0, cols, vals, "R1");
    r.objective_name = "R1";
    const lp_problem s = round_trip(r);
    CHECK(s.col_names == std::vector<std::string>{"R0", "a_b", "a_b_1", "C3"});
    // The objective keeps "R1"; the repeated names and the generated "R1" get suffixes.
    CHECK(s.objective_name == "R1");
    CHECK(s.row_names == std::vector<std::string>{"R1_1", "R1_2", "R1_3"});
    CHECK(s.cost == r.cost);
    CHECK(s.col_lower == r.col_lower);
    CHECK(s.col_upper == r.col_upper);
    CHECK(s.col_kind == r.col_kind);
    CHECK(s.row_lower == r.row_lower);
    CHECK(s.row_upper == r.row_upper);
    CHECK(s.matrix.value == r.matrix.value);

    lp_problem bare;
    bare.cost = {1.0};
    bare.col_lower = {0.0};
    bare.col_upper = {1.0};
    bare.col_kind = {var_kind::integer};
    bare.row_lower = {1.0};
    bare.row_upper = {inf};
    bare.matrix = scanplan::lp::csc_matrix::from_triplets(1, 1, {{0, 0, 3.0}});
    const lp_problem t = round_trip(bare);
    CHECK(t.col_names == std::vector<std::string>{"C0"});
    CHECK(t.row_names == std::vector<std::string>{"R0"});
    CHECK(t.col_kind == bare.col_kind);
    CHECK(t.matrix.value == bare.matrix.value);
}

TEST_CASE("mps: free rows are written as N rows and dropped on reading") {
    lp_problem p;
    p.add_column(1.0, 0.0, inf, {}, {}, "x");
    const std::vector<int> cols{0};
    const std::vector<double> vals{1.0};
    p.add_row(-inf, inf, cols, vals, "free");
    p.add_row(1.0, inf, cols, vals, "g");
    std::ostringstream out;
    write_mps(p, out);
    CHECK(out.str().find(" N  free\n") != std::string::npos);
    const lp_problem q = parse_mps(out.str());
    CHECK(q.row_names == std::vector<std::string>{"g"});
    CHECK(q.matrix.nonzeros() == 1);
}

TEST_CASE("mps: the writer's text") {
    lp_problem p;
    p.name = "tiny";
    p.sense = objective_sense::maximize;
    p.objective_name = "profit";
    p.objective_offset = 2.5;
    p.add_column(3.0, 0.0, 4.0, {}, {}, "x");
    p.add_column(0.0, 0.0, 1.0, {}, {}, "b", var_kind::integer);
    const std::vector<int> cols{0, 1};
    const std::vector<double> vals{1.0, 0.1};
    p.add_row(1.0, 5.0, cols, vals, "box");
    std::ostringstream out;
    write_mps(p, out);
    CHECK(out.str() == "NAME tiny\n"
                       "OBJSENSE\n    MAX\n"
                       "ROWS\n N  profit\n G  box\n"
                       "COLUMNS\n"
                       "    x  profit  3\n"
                       "    x  box  1\n"
                       "    MARKER0  'MARKER'  'INTORG'\n"
                       "    b  box  0.1\n"
                       "    MARKER1  'MARKER'  'INTEND'\n"
                       "RHS\n    RHS  profit  -2.5\n    RHS  box  1\n"
                       "RANGES\n    RNG  box  4\n"
                       "BOUNDS\n UP BND  x  4\n BV BND  b\n"
                       "ENDATA\n");
    CHECK(difference(parse_mps(out.str()), p) == "");
}

TEST_CASE("mps: files: plain and gzip reading, io_error for missing, truncated and unwritable files") {
    const lp_problem afiro = read_mps(data_dir + "/netlib/afiro.mps.gz");
    const scanplan::test::temp_dir dir;
    const std::string plain = dir.file("plain.mps");
    write_mps(afiro, plain);
    CHECK(difference(read_mps(plain), afiro) == "");

    try {
        (void)read_mps(data_dir + "/netlib/no_such_file.mps");
        FAIL("no exception");
    } catch (const scanplan::io_error& e) {
        CHECK(e.id() == "scanplan.io_error.file.open_failed");
        CHECK(e.file() == data_dir + "/netlib/no_such_file.mps");
        CHECK(std::string(e.what()).find("no_such_file.mps") != std::string::npos);
    }

    // The first half of a gzip file: zlib notices the missing end.
    std::ifstream in(data_dir + "/netlib/afiro.mps.gz", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE(bytes.size() > 100);
    const std::string cut = dir.file("cut.mps.gz");
    {
        std::ofstream out(cut, std::ios::binary);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
    }
    try {
        (void)read_mps(cut);
        FAIL("no exception");
    } catch (const scanplan::io_error& e) {
        CHECK(e.id() == "scanplan.io_error.file.read_failed");
    }

    CHECK_THROWS_AS(write_mps(afiro, "/nonexistent_dir_scanplan/x.mps"), scanplan::io_error);
    lp_problem bad = afiro;
    bad.cost[0] = std::nan("");
    CHECK_THROWS_AS(write_mps(bad, plain), scanplan::invalid_argument);
}

} // TEST_SUITE
