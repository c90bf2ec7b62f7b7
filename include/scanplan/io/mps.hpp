// MPS reader and writer: fixed- and free-format MPS text to and from
// lp::lp_problem, with integer markers, RHS, RANGES, BOUNDS and an objective constant.
#pragma once

#include "../core/error.hpp"
#include "../lp/lp_problem.hpp"
#include "detail/atomic_file.hpp"
#include "detail/mps_reader.hpp"
#include "detail/mps_text.hpp"
#include "detail/text_source.hpp"

#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <ostream>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

/// \file
/// Reading (parse_mps, read_mps)
/// -----------------------------
/// Sections: NAME, OBJSENSE (MAX/MAXIMIZE/MAXIMISE/MIN/MINIMIZE/MINIMISE on the
/// next line or on the OBJSENSE line itself), OBJNAME (before ROWS), ROWS,
/// COLUMNS, RHS, RANGES, BOUNDS, ENDATA. NAME must come first when present;
/// OBJSENSE may appear anywhere once; RHS, RANGES and BOUNDS follow COLUMNS in
/// any order, each at most once. Lines starting with '*' and blank lines are
/// comments; section headers start in column 1, data lines are indented. Text
/// after ENDATA is ignored. Line ends may be LF or CRLF.
///
/// - ROWS: the first N row (or the one named by OBJNAME) is the objective; other
///   N rows are dropped together with their COLUMNS/RHS/RANGES entries.
/// - COLUMNS: 'MARKER' 'INTORG' / 'INTEND' lines delimit integer columns. An
///   integer column keeps the default bounds [0, +inf) unless BOUNDS says
///   otherwise (the MIPLIB 3 files give every integer column explicit bounds,
///   so they read the same under the older "binary by default" convention).
///   A column that reappears later (split column) gets its new entries
///   appended; it keeps the integrality of its first appearance. Zero values
///   are accepted and dropped from the matrix.
/// - RHS: a value on the objective row sets objective_offset = -value
///   (CPLEX/HiGHS convention: the objective is cost'x - rhs_obj).
/// - RANGES, with R the range of a row whose RHS is r:
///   E row: R > 0 gives [r, r + R], R < 0 gives [r + R, r], R = 0 gives [r, r];
///   L row: [r - |R|, r]; G row: [r, r + |R|]; ranges on N rows are ignored.
/// - BOUNDS (defaults [0, +inf)): UP, LO, FX, FR, MI, PL, BV (integer [0, 1]),
///   LI / UI (integer with lower / upper bound). An UP or UI bound below zero on
///   a column whose lower bound was not set by an earlier BOUNDS line also sets
///   the lower bound to -inf (the CPLEX/CBC rule; no warning is issued). Values
///   may be "inf"/"infinity" where meaningful; 1e30 and the like are kept as given.
/// - RHS, RANGES and BOUNDS may hold several sets; only the first set name met
///   in each section is used, lines of other sets are skipped. A line without
///   a set name (free format) belongs to the set in use.
///
/// Free format splits lines at blanks; a set name is recognised by the field
/// count (RHS/RANGES: odd count = set name present; BOUNDS: by whether the
/// bound type takes a value). Fixed format takes fields from columns 2-3,
/// 5-12, 15-22, 25-36, 40-47 and 50-61 (names may hold spaces); text outside
/// them is an error. mps_format::detect parses as free format first and, if
/// that throws a parse_error, as fixed format; if both fail it rethrows the
/// error from the parse that got further (the later line; free format on a
/// tie). A well-formed fixed file without spaces in names reads identically in
/// both formats, so the fallback only matters for names with spaces.
///
/// Numbers must be complete decimal numbers ("1.", ".5", "-1e-3", "+2"); text
/// such as "1.2.3", "abc", "1e" or "nan" is rejected.
///
/// Errors are scanplan::parse_error naming the file and line, with ids
///   mps.unknown_section, mps.section_order, mps.missing_section,
///   mps.missing_endata, mps.unexpected_data, mps.bad_field_count,
///   mps.bad_fixed_field, mps.bad_row_type, mps.duplicate_row, mps.no_objective,
///   mps.bad_objsense, mps.unknown_row, mps.unknown_column, mps.bad_number,
///   mps.duplicate_entry, mps.bad_marker, mps.duplicate_rhs, mps.duplicate_range,
///   mps.bad_bound_type, mps.bad_bound.
/// read_mps throws scanplan::io_error (file.open_failed, file.read_failed).
///
/// Writing (write_mps)
/// -------------------
/// Free-format MPS that parse_mps reads back to the same lp_problem: numbers in
/// shortest round-trip form (std::to_chars, as exact as %.17g), OBJSENSE MAX
/// for maximisation, the offset as RHS on the objective row, integer columns
/// inside markers, boxed rows as G or L rows with a RANGES value chosen so
/// that the reader recovers both bounds bit for bit, bounds as BV, FX, FR,
/// MI, LO, UP. Names are made fit for free format: blanks and control
/// characters become '_'; empty names become R<i> / C<j> / OBJ (0-based); a
/// name already taken gets "_<k>" appended (k = 1, 2, ...). Free rows
/// (both bounds infinite) are written as extra N rows, which readers drop;
/// explicit zeros in the matrix are not written.

namespace scanplan::io {

enum class mps_format { detect, fixed, free };

namespace detail {

// ---- writing --------------------------------------------------------------

/// Steps of one unit in the last place tried either way when looking for a
/// RANGES value that reproduces both row bounds exactly.
inline constexpr int range_search_steps = 4;

/// How one row is written: its type, RHS and (for boxed rows) RANGES value.
struct mps_row_form {
    char type;
    double rhs;
    bool ranged = false;
    double range = 0.0;
};

inline mps_row_form mps_row_form_of(double lower, double upper) {
    if (lower == upper) return {'E', lower};
    if (lower == -lp::inf && upper == lp::inf) return {'N', 0.0};
    if (lower == -lp::inf) return {'L', upper};
    if (upper == lp::inf) return {'G', lower};
    // lower + (upper - lower) need not round to upper; nudge the range a few
    // ulps until the reader's formula (G: r + |R|, L: r - |R|) gives it back.
    const double width = std::fabs(upper - lower);
    for (int step = 0; step <= range_search_steps; ++step) {
        for (const double direction : {lp::inf, -lp::inf}) {
            double r = width;
            for (int k = 0; k < step; ++k) r = std::nextafter(r, direction);
            if (lower + std::fabs(r) == upper) return {'G', lower, true, r};
            if (upper - std::fabs(r) == lower) return {'L', upper, true, r};
        }
    }
    return {'G', lower, true, width}; // crossed bounds cannot be written exactly
}

/// A name usable as a free-format MPS field: blanks and control characters
/// become '_'; empty when nothing usable remains.
inline std::string mps_name(std::string_view raw) {
    std::string s(raw);
    for (char& c : s)
        if (static_cast<unsigned char>(c) <= static_cast<unsigned char>(' ') || c == '\x7f') c = '_';
    if (s == marker_keyword) return {}; // would read as an integer marker
    return s;
}

} // namespace detail

/// Parses MPS text; `name_for_messages` names the source in errors.
inline lp::lp_problem parse_mps(std::string_view text, const std::string& name_for_messages = "<string>",
                                mps_format f = mps_format::detect) {
    if (f != mps_format::detect) return detail::mps_reader(text, name_for_messages, f == mps_format::fixed).run();
    try {
        return detail::mps_reader(text, name_for_messages, false).run();
    } catch (const parse_error& free_error) {
        try {
            return detail::mps_reader(text, name_for_messages, true).run();
        } catch (const parse_error& fixed_error) {
            if (fixed_error.line() > free_error.line()) throw;
            throw free_error;
        }
    }
}

/// Reads an MPS file, gzip-compressed or not.
inline lp::lp_problem read_mps(const std::string& path, mps_format f = mps_format::detect) {
    return parse_mps(detail::read_text_file(path), path, f);
}

/// Writes `p` as free-format MPS (see the file comment). Throws
/// invalid_argument when `p` fails lp_problem::validate().
inline void write_mps(const lp::lp_problem& p, std::ostream& out) {
    p.validate();
    const auto m = static_cast<std::size_t>(p.num_rows());
    const auto n = static_cast<std::size_t>(p.num_cols());
    using detail::format_number;

    // Objective first, then rows: one namespace.
    std::vector<std::string> wanted(m + 1);
    wanted[0] = detail::mps_name(p.objective_name);
    for (std::size_t i = 0; i < m; ++i) wanted[i + 1] = i < p.row_names.size() ? detail::mps_name(p.row_names[i]) : "";
    std::unordered_set<std::string> used;
    const std::vector<std::string> row_names =
        detail::unique_names(wanted, [](std::size_t i) { return i == 0 ? std::string("OBJ") : detail::concat("R", std::to_string(i - 1)); }, used);
    wanted.assign(n, "");
    for (std::size_t j = 0; j < n && j < p.col_names.size(); ++j) wanted[j] = detail::mps_name(p.col_names[j]);
    used.clear();
    const std::vector<std::string> col_names =
        detail::unique_names(wanted, [](std::size_t j) { return detail::concat("C", std::to_string(j)); }, used);
    const std::string& obj = row_names[0];

    std::string name(p.name);
    for (char& c : name)
        if (c == '\n' || c == '\r') c = ' ';
    name = std::string(detail::trim(name));
    out << "NAME" << (name.empty() ? "" : " ") << name << '\n';
    if (p.sense == lp::objective_sense::maximize) out << "OBJSENSE\n    MAX\n";

    std::vector<detail::mps_row_form> form(m);
    out << "ROWS\n N  " << obj << '\n';
    for (std::size_t i = 0; i < m; ++i) {
        form[i] = detail::mps_row_form_of(p.row_lower[i], p.row_upper[i]);
        out << ' ' << form[i].type << "  " << row_names[i + 1] << '\n';
    }

    out << "COLUMNS\n";
    bool in_block = false;
    int markers = 0;
    for (std::size_t j = 0; j < n; ++j) {
        const bool integer = p.col_kind[j] == lp::var_kind::integer;
        if (integer != in_block) {
            out << "    MARKER" << markers++ << "  " << detail::marker_keyword << "  "
                << (integer ? detail::marker_begin : detail::marker_end) << '\n';
            in_block = integer;
        }
        bool written = false;
        if (p.cost[j] != 0.0) {
            out << "    " << col_names[j] << "  " << obj << "  " << format_number(p.cost[j]) << '\n';
            written = true;
        }
        for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k) {
            const auto ku = static_cast<std::size_t>(k);
            if (p.matrix.value[ku] == 0.0) continue;
            out << "    " << col_names[j] << "  " << row_names[static_cast<std::size_t>(p.matrix.index[ku]) + 1] << "  "
                << format_number(p.matrix.value[ku]) << '\n';
            written = true;
        }
        if (!written) out << "    " << col_names[j] << "  " << obj << "  0\n"; // keeps an empty column
    }
    if (in_block) out << "    MARKER" << markers << "  " << detail::marker_keyword << "  " << detail::marker_end << '\n';

    out << "RHS\n";
    if (p.objective_offset != 0.0) out << "    RHS  " << obj << "  " << format_number(-p.objective_offset) << '\n';
    for (std::size_t i = 0; i < m; ++i)
        if (form[i].type != 'N' && form[i].rhs != 0.0)
            out << "    RHS  " << row_names[i + 1] << "  " << format_number(form[i].rhs) << '\n';

    bool any_range = false;
    for (std::size_t i = 0; i < m; ++i) {
        if (!form[i].ranged) continue;
        if (!any_range) out << "RANGES\n";
        any_range = true;
        out << "    RNG  " << row_names[i + 1] << "  " << format_number(form[i].range) << '\n';
    }

    out << "BOUNDS\n";
    for (std::size_t j = 0; j < n; ++j) {
        const double lower = p.col_lower[j], upper = p.col_upper[j];
        const std::string& c = col_names[j];
        if (p.col_kind[j] == lp::var_kind::integer && lower == 0.0 && upper == 1.0) {
            out << " BV BND  " << c << '\n';
        } else if (lower == upper) {
            out << " FX BND  " << c << "  " << format_number(lower) << '\n';
        } else if (lower == -lp::inf && upper == lp::inf) {
            out << " FR BND  " << c << '\n';
        } else {
            if (lower == -lp::inf)
                out << " MI BND  " << c << '\n';
            else if (lower != 0.0 || upper < 0.0) // an UP below 0 alone would read as lower -inf
                out << " LO BND  " << c << "  " << format_number(lower) << '\n';
            if (upper != lp::inf) out << " UP BND  " << c << "  " << format_number(upper) << '\n';
        }
    }
    out << "ENDATA\n";
}

/// Writes `p` as free-format MPS to the file at `path`. Throws io_error
/// "file.open_failed" / "file.write_failed".
inline void write_mps(const lp::lp_problem& p, const std::string& path) {
    p.validate();
    detail::write_file_atomically(path, "file.open_failed", "file.write_failed", [&](std::ostream& out) { write_mps(p, out); });
}

} // namespace scanplan::io
