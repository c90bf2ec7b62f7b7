// TSPLIB reader: symmetric TSP instances (.tsp, plain or gzip) to tsp_instance,
// with TSPLIB95's integer distance functions and a checked tour length.
#pragma once

#include "../core/error.hpp"
#include "detail/text_fields.hpp"
#include "detail/text_source.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

/// \file
/// Reading (parse_tsplib, read_tsplib)
/// ------------------------------------
/// The specification part is "KEY : value" or "KEY: value" lines (keywords in
/// any letter case); the data part is sections introduced by a line holding
/// only the section keyword (an optional trailing ':' is allowed). Blank lines
/// are skipped, line ends may be LF or CRLF, fields are separated by blanks or
/// tabs. "EOF" ends the file; it may be missing, and text after it is ignored.
///
/// - TYPE must be TSP (when present); ATSP, SOP, HCP, CVRP, TOUR and anything
///   else is rejected (tsplib.unsupported_type).
/// - DIMENSION is required before the first section: an integer in
///   [2, max_tsplib_dimension], at most max_tsplib_explicit_dimension for EXPLICIT.
/// - EDGE_WEIGHT_TYPE is required: EUC_2D, CEIL_2D, ATT, GEO or EXPLICIT.
/// - EDGE_WEIGHT_FORMAT (EXPLICIT only; FUNCTION is accepted and ignored for the
///   coordinate types): FULL_MATRIX, UPPER_ROW, LOWER_ROW, UPPER_DIAG_ROW,
///   LOWER_DIAG_ROW and their column-wise twins UPPER_COL, LOWER_COL,
///   UPPER_DIAG_COL, LOWER_DIAG_COL (for a symmetric matrix UPPER_COL lists the
///   same numbers in the same order as LOWER_ROW, and so on).
/// - NODE_COORD_TYPE TWOD_COORDS / NO_COORDS, DISPLAY_DATA_TYPE, CAPACITY and
///   EDGE_DATA_FORMAT are accepted and otherwise ignored. COMMENT may repeat
///   (the texts are joined with '\n'); every other keyword at most once.
/// - NODE_COORD_SECTION: one line "i x y" per node, i in 1..DIMENSION, each node
///   exactly once, in any order; |x|, |y| <= max_tsplib_coordinate.
/// - EDGE_WEIGHT_SECTION: integers in the order of EDGE_WEIGHT_FORMAT, spread
///   over lines in any way; FULL_MATRIX must be symmetric. Diagonal entries are
///   read and ignored (distance(i, i) is 0).
/// - DISPLAY_DATA_SECTION: checked like NODE_COORD_SECTION, then discarded.
/// - TOUR_SECTION, FIXED_EDGES_SECTION, DEPOT_SECTION, DEMAND_SECTION and
///   EDGE_DATA_SECTION are rejected (tsplib.unsupported_section).
///
/// Numbers must be complete decimal numbers ("1", "-2.5", "1e3", "+4"); text
/// such as "1.2.3", "abc", "nan" or "inf" is rejected. Node indices and
/// DIMENSION must be integers, edge weights integral values fitting in int.
///
/// Distances (TSPLIB95, Reinelt 1991; nint(v) = (int)(v + 0.5)):
/// - EUC_2D: nint(sqrt(dx^2 + dy^2)); CEIL_2D: ceil(sqrt(dx^2 + dy^2)).
/// - ATT: r = sqrt((dx^2 + dy^2) / 10), t = nint(r), distance t + 1 if t < r else t.
/// - GEO: x is latitude and y longitude in DDD.MM (degrees.minutes); each is
///   converted with PI = 3.141592, deg = (int)v, min = v - deg,
///   rad = PI * (deg + 5 * min / 3) / 180; with q1 = cos(lon_i - lon_j),
///   q2 = cos(lat_i - lat_j), q3 = cos(lat_i + lat_j) the distance is
///   (int)(6378.388 * acos(0.5 * ((1 + q1) * q2 - (1 - q1) * q3)) + 1).
/// - EXPLICIT: the matrix entry.
///
/// Errors are scanplan::parse_error naming the file and line (line 0 = the
/// whole file), with ids
///   tsplib.bad_line, tsplib.unknown_keyword, tsplib.duplicate_keyword,
///   tsplib.unexpected_data, tsplib.unsupported_type, tsplib.bad_dimension,
///   tsplib.missing_dimension, tsplib.unknown_edge_weight_type,
///   tsplib.unsupported_edge_weight_type, tsplib.missing_edge_weight_type,
///   tsplib.unsupported_edge_weight_format, tsplib.missing_edge_weight_format,
///   tsplib.unsupported_node_coord_type, tsplib.unsupported_section,
///   tsplib.duplicate_section, tsplib.unexpected_section, tsplib.missing_section,
///   tsplib.bad_coordinate_line, tsplib.bad_number, tsplib.node_out_of_range,
///   tsplib.duplicate_node, tsplib.coordinate_out_of_range,
///   tsplib.missing_coordinates, tsplib.bad_weight, tsplib.asymmetric_weights,
///   tsplib.missing_weights, tsplib.too_many_weights.
/// read_tsplib also throws scanplan::io_error (file.open_failed, file.read_failed).

namespace scanplan::io {

/// Largest DIMENSION accepted (coordinates take 16 bytes per node).
inline constexpr int max_tsplib_dimension = 10'000'000;
/// Largest DIMENSION accepted for EXPLICIT weights (a full n x n int matrix is kept).
inline constexpr int max_tsplib_explicit_dimension = 10'000;
/// Largest coordinate magnitude accepted, so that every distance fits in int.
inline constexpr double max_tsplib_coordinate = 5e8;

/// A symmetric TSP instance. Nodes are 0-based (TSPLIB node i is node i - 1).
struct tsp_instance {
    std::string name;
    std::string comment;
    /// "EUC_2D", "CEIL_2D", "ATT", "GEO" or "EXPLICIT".
    std::string edge_weight_type;
    /// EDGE_WEIGHT_FORMAT as written in the file (upper case), empty when absent.
    std::string edge_weight_format;
    int dimension = 0;
    /// Coordinates (for GEO: latitude, longitude in DDD.MM); empty for EXPLICIT
    /// unless the file also has a NODE_COORD_SECTION.
    std::vector<double> x, y;
    /// Full symmetric matrix with zero diagonal; only for EXPLICIT.
    std::vector<std::vector<int>> explicit_weights;

    /// TSPLIB distance between nodes i and j (0-based); 0 when i == j.
    /// Throws invalid_argument "tsp.bad_node" for a node outside 0..dimension-1,
    /// "tsp.bad_instance" when the data does not match dimension /
    /// edge_weight_type (only possible for hand-built instances).
    int distance(int i, int j) const;

    /// Length of the closed tour tour[0] -> tour[1] -> ... -> tour[n-1] -> tour[0].
    /// Throws invalid_argument "tsp.bad_tour" unless `tour` is a permutation of 0..n-1.
    long long tour_length(std::span<const int> tour) const;
};

namespace detail::tsplib {

/// Drops one leading '+' (not followed by another sign), as from_chars wants.
inline bool strip_plus(std::string_view& s) {
    if (!s.empty() && s.front() == '+') {
        s.remove_prefix(1);
        if (s.empty() || s.front() == '+' || s.front() == '-') return false;
    }
    return !s.empty();
}

/// All of `s` as a finite decimal number.
inline bool parse_real(std::string_view s, double& out) {
    if (!strip_plus(s)) return false;
    const char* end = s.data() + s.size();
    const auto [ptr, ec] = std::from_chars(s.data(), end, out, std::chars_format::general);
    return ec == std::errc{} && ptr == end && std::isfinite(out);
}

/// All of `s` as a decimal integer.
inline bool parse_integer(std::string_view s, long long& out) {
    if (!strip_plus(s)) return false;
    const char* end = s.data() + s.size();
    const auto [ptr, ec] = std::from_chars(s.data(), end, out);
    return ec == std::errc{} && ptr == end;
}

inline std::string quoted(std::string_view s) { return quoted_for_message(s); }

struct text_line {
    std::string_view text; ///< trimmed
    std::size_t number;    ///< 1-based
    std::size_t offset;    ///< byte offset of the line end in the whole text
};

/// Non-blank lines, trimmed, with their numbers.
inline std::vector<text_line> split_lines(std::string_view text) {
    std::vector<text_line> lines;
    std::size_t number = 0, begin = 0;
    while (begin < text.size()) {
        std::size_t end = text.find('\n', begin);
        if (end == std::string_view::npos) end = text.size();
        ++number;
        const std::string_view t = trim(text.substr(begin, end - begin));
        if (!t.empty()) lines.push_back({t, number, end});
        begin = end + 1;
    }
    return lines;
}

inline constexpr std::string_view header_keywords[] = {
    "NAME",           "TYPE",            "COMMENT",          "DIMENSION",        "CAPACITY",
    "EDGE_WEIGHT_TYPE", "EDGE_WEIGHT_FORMAT", "EDGE_DATA_FORMAT", "NODE_COORD_TYPE", "DISPLAY_DATA_TYPE"};
inline constexpr std::string_view section_keywords[] = {
    "NODE_COORD_SECTION",  "EDGE_WEIGHT_SECTION", "DISPLAY_DATA_SECTION", "TOUR_SECTION",
    "FIXED_EDGES_SECTION", "DEPOT_SECTION",       "DEMAND_SECTION",       "EDGE_DATA_SECTION"};

template <std::size_t N>
bool contains(const std::string_view (&list)[N], std::string_view s) {
    return std::find(std::begin(list), std::end(list), s) != std::end(list);
}

/// The keyword a line starts with: the text before ':' or the first blank, upper-cased.
inline std::string leading_keyword(std::string_view line) {
    std::size_t end = 0;
    while (end < line.size() && line[end] != ':' && !is_blank(line[end])) ++end;
    return upper_case(line.substr(0, end));
}

/// True for a line that starts a section, gives a keyword, or is EOF.
inline bool is_keyword_line(std::string_view line) {
    const std::string k = leading_keyword(line);
    return k == "EOF" || contains(header_keywords, k) || contains(section_keywords, k);
}

enum class weight_kind { euc_2d, ceil_2d, att, geo, explicit_matrix };

inline bool weight_kind_of(std::string_view type, weight_kind& out) {
    if (type == "EUC_2D") out = weight_kind::euc_2d;
    else if (type == "CEIL_2D") out = weight_kind::ceil_2d;
    else if (type == "ATT") out = weight_kind::att;
    else if (type == "GEO") out = weight_kind::geo;
    else if (type == "EXPLICIT") out = weight_kind::explicit_matrix;
    else return false;
    return true;
}

/// nint of TSPLIB95: (int)(v + 0.5), for v >= 0.
inline int nint(double v) { return static_cast<int>(v + 0.5); }

/// GEO: DDD.MM to radians with TSPLIB's PI.
inline double geo_radians(double v) {
    constexpr double pi = 3.141592;
    const double deg = std::trunc(v);
    const double min = v - deg;
    return pi * (deg + 5.0 * min / 3.0) / 180.0;
}

inline int geo_distance(double lat_i, double lon_i, double lat_j, double lon_j) {
    constexpr double rrr = 6378.388;
    const double la_i = geo_radians(lat_i), lo_i = geo_radians(lon_i);
    const double la_j = geo_radians(lat_j), lo_j = geo_radians(lon_j);
    const double q1 = std::cos(lo_i - lo_j);
    const double q2 = std::cos(la_i - la_j);
    const double q3 = std::cos(la_i + la_j);
    // Rounding can push the argument a hair past +-1 for (near-)equal points.
    const double c = std::clamp(0.5 * ((1.0 + q1) * q2 - (1.0 - q1) * q3), -1.0, 1.0);
    return static_cast<int>(rrr * std::acos(c) + 1.0);
}

inline int coordinate_distance(weight_kind kind, double xi, double yi, double xj, double yj) {
    const double dx = xi - xj, dy = yi - yj;
    switch (kind) {
    case weight_kind::euc_2d: return nint(std::sqrt(dx * dx + dy * dy));
    case weight_kind::ceil_2d: return static_cast<int>(std::ceil(std::sqrt(dx * dx + dy * dy)));
    case weight_kind::att: {
        const double r = std::sqrt((dx * dx + dy * dy) / 10.0);
        const int t = nint(r);
        return t < r ? t + 1 : t;
    }
    case weight_kind::geo: return geo_distance(xi, yi, xj, yj);
    case weight_kind::explicit_matrix: break;
    }
    return 0;
}

/// Which (row, column) entries of the matrix an EDGE_WEIGHT_FORMAT lists, row by row.
struct matrix_layout {
    bool full = false;  ///< all n x n entries
    bool upper = false; ///< row i lists columns > i (or >= i with diag); else columns < i (<= i)
    bool diag = false;  ///< includes the diagonal
};

inline bool layout_of(std::string_view format, matrix_layout& out) {
    if (format == "FULL_MATRIX") out = {true, false, false};
    else if (format == "UPPER_ROW" || format == "LOWER_COL") out = {false, true, false};
    else if (format == "LOWER_ROW" || format == "UPPER_COL") out = {false, false, false};
    else if (format == "UPPER_DIAG_ROW" || format == "LOWER_DIAG_COL") out = {false, true, true};
    else if (format == "LOWER_DIAG_ROW" || format == "UPPER_DIAG_COL") out = {false, false, true};
    else return false;
    return true;
}

/// Number of values a layout needs for n nodes.
inline long long layout_count(const matrix_layout& l, long long n) {
    if (l.full) return n * n;
    return l.diag ? n * (n + 1) / 2 : n * (n - 1) / 2;
}

/// Claims this large are checked against the bytes left before memory is
/// allocated for them (a few megabytes); smaller ones are parsed normally so
/// their error names the first missing item.
inline constexpr long long prealloc_check_items = 1 << 16;

class parser {
public:
    parser(std::string_view text, const std::string& file) : file_(file), lines_(split_lines(text)), total_(text.size()) {}

    tsp_instance run() {
        std::size_t i = 0;
        while (i < lines_.size()) {
            const text_line& line = lines_[i];
            const std::string key = leading_keyword(line.text);
            if (key == "EOF") {
                if (trim(line.text.substr(3)) != "" && trim(line.text.substr(3)) != ":")
                    fail("tsplib.bad_line", line.number, "unexpected text after EOF: " + quoted(line.text));
                break;
            }
            if (contains(section_keywords, key)) {
                const std::string_view rest = trim(line.text.substr(key.size()));
                if (!rest.empty() && rest != ":")
                    fail("tsplib.bad_line", line.number,
                         "section keyword " + key + " must stand alone on its line, got " + quoted(line.text));
                i = section(key, i);
                continue;
            }
            header(line, key);
            ++i;
        }
        finish();
        return std::move(inst_);
    }

private:
    [[noreturn]] void fail(const std::string& id, std::size_t line, const std::string& reason) const {
        throw parse_error(id, file_, line, reason);
    }

    void header(const text_line& line, const std::string& key) {
        const std::size_t colon = line.text.find(':');
        if (!contains(header_keywords, key)) {
            if (!line.text.empty() && (std::isdigit(static_cast<unsigned char>(line.text.front())) ||
                                       line.text.front() == '-' || line.text.front() == '+' || line.text.front() == '.'))
                fail("tsplib.unexpected_data", line.number, "data line outside a section: " + quoted(line.text));
            if (colon != std::string_view::npos && colon > 0)
                fail("tsplib.unknown_keyword", line.number,
                     "unknown keyword " + quoted(trim(line.text.substr(0, colon))));
            fail("tsplib.bad_line", line.number, "expected 'KEY : value' or a section keyword, got " + quoted(line.text));
        }
        if (colon == std::string_view::npos || upper_case(trim(line.text.substr(0, colon))) != key)
            fail("tsplib.bad_line", line.number, "expected '" + key + " : value', got " + quoted(line.text));
        const std::string_view value = trim(line.text.substr(colon + 1));

        if (key == "COMMENT") {
            if (!inst_.comment.empty()) inst_.comment += '\n';
            inst_.comment += value;
            return;
        }
        if (std::find(seen_keys_.begin(), seen_keys_.end(), key) != seen_keys_.end())
            fail("tsplib.duplicate_keyword", line.number, key + " given twice");
        seen_keys_.push_back(key);

        if (key == "NAME") {
            inst_.name = value;
        } else if (key == "TYPE") {
            if (upper_case(value) != "TSP")
                fail("tsplib.unsupported_type", line.number,
                     "TYPE " + quoted(value) + " is not supported (only TSP, the symmetric travelling salesman problem)");
        } else if (key == "DIMENSION") {
            long long n = 0;
            if (!parse_integer(value, n)) fail("tsplib.bad_dimension", line.number, "DIMENSION " + quoted(value) + " is not an integer");
            if (n <= 1) fail("tsplib.bad_dimension", line.number, "DIMENSION " + quoted(value) + " must be at least 2");
            if (n > max_tsplib_dimension)
                fail("tsplib.bad_dimension", line.number,
                     "DIMENSION " + quoted(value) + " exceeds the limit " + std::to_string(max_tsplib_dimension));
            inst_.dimension = static_cast<int>(n);
            dimension_line_ = line.number;
        } else if (key == "EDGE_WEIGHT_TYPE") {
            const std::string type = upper_case(value);
            if (!weight_kind_of(type, kind_)) {
                static constexpr std::string_view known[] = {"MAX_2D", "MAN_2D", "EUC_3D", "MAX_3D", "MAN_3D",
                                                             "GEOM",   "XRAY1",  "XRAY2",  "SPECIAL"};
                if (contains(known, type))
                    fail("tsplib.unsupported_edge_weight_type", line.number,
                         "EDGE_WEIGHT_TYPE " + type + " is not supported (EUC_2D, CEIL_2D, ATT, GEO, EXPLICIT are)");
                fail("tsplib.unknown_edge_weight_type", line.number,
                     "unknown EDGE_WEIGHT_TYPE " + quoted(value) + " (supported: EUC_2D, CEIL_2D, ATT, GEO, EXPLICIT)");
            }
            inst_.edge_weight_type = type;
            has_kind_ = true;
        } else if (key == "EDGE_WEIGHT_FORMAT") {
            const std::string format = upper_case(value);
            if (format != "FUNCTION" && !layout_of(format, layout_))
                fail("tsplib.unsupported_edge_weight_format", line.number,
                     "EDGE_WEIGHT_FORMAT " + quoted(value) + " is not supported");
            inst_.edge_weight_format = format;
        } else if (key == "NODE_COORD_TYPE") {
            const std::string type = upper_case(value);
            if (type != "TWOD_COORDS" && type != "NO_COORDS")
                fail("tsplib.unsupported_node_coord_type", line.number,
                     "NODE_COORD_TYPE " + quoted(value) + " is not supported (TWOD_COORDS, NO_COORDS are)");
        }
        // CAPACITY, EDGE_DATA_FORMAT, DISPLAY_DATA_TYPE: accepted, ignored.
    }

    /// Parses the section whose keyword is at lines_[at]; returns the index of the line after it.
    std::size_t section(const std::string& key, std::size_t at) {
        const std::size_t number = lines_[at].number;
        if (key != "NODE_COORD_SECTION" && key != "EDGE_WEIGHT_SECTION" && key != "DISPLAY_DATA_SECTION")
            fail("tsplib.unsupported_section", number, key + " is not supported");
        if (std::find(seen_sections_.begin(), seen_sections_.end(), key) != seen_sections_.end())
            fail("tsplib.duplicate_section", number, key + " given twice");
        seen_sections_.push_back(key);
        if (inst_.dimension == 0) fail("tsplib.missing_dimension", number, key + " before DIMENSION");

        if (key == "EDGE_WEIGHT_SECTION") return weights(at);
        if (key == "NODE_COORD_SECTION") {
            has_coords_ = true;
            return coordinates(at, inst_.x, inst_.y, key);
        }
        std::vector<double> dx, dy; // DISPLAY_DATA_SECTION: checked, then dropped
        return coordinates(at, dx, dy, key);
    }

    std::size_t bytes_after(std::size_t at) const { return total_ - std::min(total_, lines_[at].offset); }

    std::size_t coordinates(std::size_t at, std::vector<double>& xs, std::vector<double>& ys, const std::string& key) {
        const int n = inst_.dimension;
        const std::size_t header_line = lines_[at].number;
        // A coordinate line takes at least 6 bytes ("1 0 0\n").
        if (n > prealloc_check_items && bytes_after(at) / 6 + 1 < static_cast<std::size_t>(n))
            fail("tsplib.missing_coordinates", header_line,
                 key + " cannot hold DIMENSION " + std::to_string(n) + " nodes: only " +
                     std::to_string(bytes_after(at)) + " bytes follow");
        xs.assign(static_cast<std::size_t>(n), 0.0);
        ys.assign(static_cast<std::size_t>(n), 0.0);
        std::vector<std::size_t> seen_at(static_cast<std::size_t>(n), 0);
        int count = 0;
        std::size_t i = at + 1;
        for (; i < lines_.size() && !is_keyword_line(lines_[i].text); ++i) {
            const text_line& line = lines_[i];
            split_fields(line.text, fields_);
            if (fields_.size() != 3)
                fail("tsplib.bad_coordinate_line", line.number,
                     "expected 'node x y' (3 fields), got " + std::to_string(fields_.size()) + " in " + quoted(line.text));
            long long node = 0;
            if (!parse_integer(fields_[0], node))
                fail("tsplib.bad_number", line.number, "node index " + quoted(fields_[0]) + " is not an integer");
            if (node < 1 || node > n)
                fail("tsplib.node_out_of_range", line.number,
                     "node " + std::string(fields_[0]) + " outside 1.." + std::to_string(n) + " (DIMENSION)");
            const auto k = static_cast<std::size_t>(node - 1);
            if (seen_at[k] != 0)
                fail("tsplib.duplicate_node", line.number,
                     "node " + std::to_string(node) + " already given on line " + std::to_string(seen_at[k]));
            double v[2] = {0.0, 0.0};
            for (int c = 0; c < 2; ++c) {
                if (!parse_real(fields_[1 + c], v[c]))
                    fail("tsplib.bad_number", line.number,
                         std::string(c == 0 ? "x" : "y") + " coordinate " + quoted(fields_[1 + c]) + " of node " +
                             std::to_string(node) + " is not a finite number");
                if (std::abs(v[c]) > max_tsplib_coordinate)
                    fail("tsplib.coordinate_out_of_range", line.number,
                         "coordinate " + quoted(fields_[1 + c]) + " of node " + std::to_string(node) +
                             " exceeds the limit 5e8 in magnitude");
            }
            xs[k] = v[0];
            ys[k] = v[1];
            seen_at[k] = line.number;
            ++count;
        }
        if (count < n) {
            const auto missing = std::find(seen_at.begin(), seen_at.end(), std::size_t{0}) - seen_at.begin();
            const std::size_t where = i < lines_.size() ? lines_[i].number : (lines_.back().number);
            fail("tsplib.missing_coordinates", where,
                 key + " (line " + std::to_string(header_line) + ") gives " + std::to_string(count) + " of " +
                     std::to_string(n) + " nodes; node " + std::to_string(missing + 1) + " is missing");
        }
        return i;
    }

    std::size_t weights(std::size_t at) {
        const std::size_t header_line = lines_[at].number;
        if (!has_kind_) fail("tsplib.missing_edge_weight_type", header_line, "EDGE_WEIGHT_SECTION before EDGE_WEIGHT_TYPE");
        if (kind_ != weight_kind::explicit_matrix)
            fail("tsplib.unexpected_section", header_line,
                 "EDGE_WEIGHT_SECTION with EDGE_WEIGHT_TYPE " + inst_.edge_weight_type + " (only EXPLICIT has one)");
        if (inst_.edge_weight_format.empty() || inst_.edge_weight_format == "FUNCTION")
            fail("tsplib.missing_edge_weight_format", header_line,
                 "EDGE_WEIGHT_SECTION needs an EDGE_WEIGHT_FORMAT such as FULL_MATRIX or UPPER_ROW");
        const int n = inst_.dimension;
        if (n > max_tsplib_explicit_dimension)
            fail("tsplib.bad_dimension", dimension_line_,
                 "DIMENSION " + std::to_string(n) + " exceeds the limit " + std::to_string(max_tsplib_explicit_dimension) +
                     " for EXPLICIT weights");
        const long long needed = layout_count(layout_, n);
        // A value takes at least 2 bytes ("0 ").
        if (needed > prealloc_check_items && static_cast<long long>(bytes_after(at) / 2) + 1 < needed)
            fail("tsplib.missing_weights", header_line,
                 "EDGE_WEIGHT_SECTION cannot hold the " + std::to_string(needed) + " values " + inst_.edge_weight_format +
                     " needs for DIMENSION " + std::to_string(n) + ": only " + std::to_string(bytes_after(at)) + " bytes follow");

        auto& w = inst_.explicit_weights;
        w.assign(static_cast<std::size_t>(n), std::vector<int>(static_cast<std::size_t>(n), 0));
        // Position of the next value: row r, column c.
        int r = 0, c = 0;
        auto first_column = [&](int row) { return layout_.full ? 0 : layout_.upper ? (layout_.diag ? row : row + 1) : 0; };
        auto row_end = [&](int row) { return layout_.full ? n : layout_.upper ? n : (layout_.diag ? row + 1 : row); };
        auto settle = [&] { // skip empty rows (row 0 of LOWER_ROW, row n-1 of UPPER_ROW)
            while (r < n && c >= row_end(r)) {
                ++r;
                if (r < n) c = first_column(r);
            }
        };
        c = first_column(0);
        settle();
        long long got = 0;
        std::size_t i = at + 1;
        for (; i < lines_.size() && !is_keyword_line(lines_[i].text); ++i) {
            const text_line& line = lines_[i];
            split_fields(line.text, fields_);
            for (const std::string_view f : fields_) {
                if (got == needed)
                    fail("tsplib.too_many_weights", line.number,
                         "EDGE_WEIGHT_SECTION has more than the " + std::to_string(needed) + " values " +
                             inst_.edge_weight_format + " needs for DIMENSION " + std::to_string(n));
                double v = 0.0;
                if (!parse_real(f, v)) fail("tsplib.bad_number", line.number, "edge weight " + quoted(f) + " is not a finite number");
                if (v != std::trunc(v) || std::abs(v) > static_cast<double>(std::numeric_limits<int>::max()))
                    fail("tsplib.bad_weight", line.number, "edge weight " + quoted(f) + " is not an integer that fits in int");
                const int value = static_cast<int>(v);
                if (r != c) {
                    if (layout_.full && c < r && w[r][c] != value)
                        fail("tsplib.asymmetric_weights", line.number,
                             "FULL_MATRIX entry (" + std::to_string(r + 1) + "," + std::to_string(c + 1) + ") = " +
                                 std::to_string(value) + " differs from (" + std::to_string(c + 1) + "," +
                                 std::to_string(r + 1) + ") = " + std::to_string(w[r][c]) + " (TYPE TSP is symmetric)");
                    w[r][c] = value;
                    w[c][r] = value;
                }
                ++got;
                ++c;
                settle();
            }
        }
        if (got < needed) {
            const std::size_t where = i < lines_.size() ? lines_[i].number : lines_.back().number;
            fail("tsplib.missing_weights", where,
                 "EDGE_WEIGHT_SECTION (line " + std::to_string(header_line) + ") gives " + std::to_string(got) + " of the " +
                     std::to_string(needed) + " values " + inst_.edge_weight_format + " needs for DIMENSION " +
                     std::to_string(n));
        }
        has_weights_ = true;
        return i;
    }

    void finish() {
        if (inst_.dimension == 0) fail("tsplib.missing_dimension", 0, "no DIMENSION given");
        if (!has_kind_) fail("tsplib.missing_edge_weight_type", 0, "no EDGE_WEIGHT_TYPE given");
        if (kind_ == weight_kind::explicit_matrix) {
            if (inst_.edge_weight_format.empty() || inst_.edge_weight_format == "FUNCTION")
                fail("tsplib.missing_edge_weight_format", 0, "EDGE_WEIGHT_TYPE EXPLICIT needs an EDGE_WEIGHT_FORMAT");
            if (!has_weights_) fail("tsplib.missing_section", 0, "EDGE_WEIGHT_TYPE EXPLICIT needs an EDGE_WEIGHT_SECTION");
        } else if (!has_coords_) {
            fail("tsplib.missing_section", 0, "EDGE_WEIGHT_TYPE " + inst_.edge_weight_type + " needs a NODE_COORD_SECTION");
        }
    }

    const std::string& file_;
    std::vector<text_line> lines_;
    std::size_t total_;
    tsp_instance inst_;
    weight_kind kind_ = weight_kind::euc_2d;
    matrix_layout layout_;
    bool has_kind_ = false, has_coords_ = false, has_weights_ = false;
    std::size_t dimension_line_ = 0;
    std::vector<std::string> seen_keys_, seen_sections_;
    std::vector<std::string_view> fields_;
};

} // namespace detail::tsplib

inline int tsp_instance::distance(int i, int j) const {
    namespace t = detail::tsplib;
    if (i < 0 || i >= dimension || j < 0 || j >= dimension)
        throw invalid_argument("tsp.bad_node", "distance(" + std::to_string(i) + ", " + std::to_string(j) +
                                                   "): nodes are 0.." + std::to_string(dimension - 1));
    t::weight_kind kind{};
    if (!t::weight_kind_of(edge_weight_type, kind))
        throw invalid_argument("tsp.bad_instance", "unsupported edge_weight_type " + t::quoted(edge_weight_type));
    const auto n = static_cast<std::size_t>(dimension);
    if (kind == t::weight_kind::explicit_matrix) {
        if (explicit_weights.size() != n || explicit_weights[static_cast<std::size_t>(i)].size() != n)
            throw invalid_argument("tsp.bad_instance", "explicit_weights is not a dimension x dimension matrix");
        return i == j ? 0 : explicit_weights[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
    }
    if (x.size() != n || y.size() != n)
        throw invalid_argument("tsp.bad_instance", "x and y must hold dimension coordinates");
    if (i == j) return 0;
    const auto a = static_cast<std::size_t>(i), b = static_cast<std::size_t>(j);
    return t::coordinate_distance(kind, x[a], y[a], x[b], y[b]);
}

inline long long tsp_instance::tour_length(std::span<const int> tour) const {
    if (tour.size() != static_cast<std::size_t>(std::max(dimension, 0)))
        throw invalid_argument("tsp.bad_tour", "tour has " + std::to_string(tour.size()) + " nodes, dimension is " +
                                                   std::to_string(dimension));
    std::vector<char> seen(tour.size(), 0);
    for (std::size_t k = 0; k < tour.size(); ++k) {
        const int v = tour[k];
        if (v < 0 || v >= dimension)
            throw invalid_argument("tsp.bad_tour", "tour[" + std::to_string(k) + "] = " + std::to_string(v) +
                                                       " is not a node 0.." + std::to_string(dimension - 1));
        if (seen[static_cast<std::size_t>(v)] != 0)
            throw invalid_argument("tsp.bad_tour", "node " + std::to_string(v) + " appears twice in the tour");
        seen[static_cast<std::size_t>(v)] = 1;
    }
    long long length = 0;
    for (std::size_t k = 0; k < tour.size(); ++k) length += distance(tour[k], tour[(k + 1) % tour.size()]);
    return length;
}

/// Parses TSPLIB text; `name_for_messages` names the source in errors.
inline tsp_instance parse_tsplib(std::string_view text, const std::string& name_for_messages = "<string>") {
    return detail::tsplib::parser(text, name_for_messages).run();
}

/// Reads a TSPLIB file (gzip-compressed files are decompressed on the fly).
inline tsp_instance read_tsplib(const std::string& path) {
    const std::string text = detail::read_text_file(path);
    return parse_tsplib(text, path);
}

} // namespace scanplan::io
