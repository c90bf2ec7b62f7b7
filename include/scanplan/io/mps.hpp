// MPS reader and writer: fixed- and free-format MPS text to and from
// lp::lp_problem, with integer markers, RHS, RANGES, BOUNDS and an objective constant.
#pragma once

#include "../core/error.hpp"
#include "../lp/lp_problem.hpp"
#include "detail/text_source.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <utility>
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

/// Joins text pieces into one string. (Used instead of "text" + temporary,
/// on which GCC 12 gives a false -Wrestrict warning.)
template <class... Parts>
std::string concat(const Parts&... parts) {
    std::string s;
    ((s += parts), ...);
    return s;
}

inline bool is_blank(char c) { return c == ' ' || c == '\t'; }

inline std::string_view trim(std::string_view s) {
    while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
    return s;
}

/// Blank-separated fields of `s`, replacing the contents of `out`.
inline void split_fields(std::string_view s, std::vector<std::string_view>& out) {
    out.clear();
    std::size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && is_blank(s[i])) ++i;
        const std::size_t begin = i;
        while (i < s.size() && !is_blank(s[i])) ++i;
        if (i > begin) out.push_back(s.substr(begin, i - begin));
    }
}

/// The characters [begin, end) of `s` (clipped to its length).
inline std::string_view slice(std::string_view s, std::size_t begin, std::size_t end) {
    if (begin >= s.size()) return {};
    return s.substr(begin, std::min(end, s.size()) - begin);
}

/// Parses all of `s` as a decimal number (optional sign, "inf"/"infinity"
/// allowed, NaN and trailing text rejected).
inline bool parse_number(std::string_view s, double& out) {
    if (!s.empty() && s.front() == '+') {
        s.remove_prefix(1);
        if (!s.empty() && (s.front() == '+' || s.front() == '-')) return false;
    }
    if (s.empty()) return false;
    const char* end = s.data() + s.size();
    const auto [ptr, ec] = std::from_chars(s.data(), end, out);
    return ec == std::errc{} && ptr == end && !std::isnan(out);
}

/// Characters enough for any double in shortest round-trip form.
inline constexpr std::size_t number_text_size = 32;

/// Shortest text that reads back to exactly `v`.
inline std::string format_number(double v) {
    std::array<char, number_text_size> text{};
    const auto result = std::to_chars(text.data(), text.data() + text.size(), v);
    return std::string(text.data(), result.ptr);
}

/// Makes names unique. Pass one keeps each non-empty wanted[i] the first time
/// it occurs and is not in `used`; pass two gives each other entry its wanted
/// name, or fallback(i) when that is empty, with "_<k>" appended (k = 1, 2, ...)
/// while taken. Every name handed out joins `used`.
inline std::vector<std::string> unique_names(const std::vector<std::string>& wanted,
                                             const std::function<std::string(std::size_t)>& fallback,
                                             std::unordered_set<std::string>& used) {
    std::vector<std::string> names(wanted.size());
    std::vector<bool> done(wanted.size(), false);
    for (std::size_t i = 0; i < wanted.size(); ++i)
        if (!wanted[i].empty() && used.insert(wanted[i]).second) {
            names[i] = wanted[i];
            done[i] = true;
        }
    for (std::size_t i = 0; i < wanted.size(); ++i) {
        if (done[i]) continue;
        const std::string base = wanted[i].empty() ? fallback(i) : wanted[i];
        std::string name = base;
        for (std::size_t k = 1; !used.insert(name).second; ++k) name = concat(base, "_", std::to_string(k));
        names[i] = std::move(name);
    }
    return names;
}

/// Hash allowing std::string_view look-ups in maps keyed by std::string.
struct string_hash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const noexcept { return std::hash<std::string_view>{}(s); }
};
using name_index = std::unordered_map<std::string, int, string_hash, std::equal_to<>>;

/// One column range [begin, end) (0-based) of the fixed MPS layout; the
/// 1-based card columns are 2-3, 5-12, 15-22, 25-36, 40-47, 50-61.
struct fixed_field {
    std::size_t begin;
    std::size_t end;
};
inline constexpr std::size_t fixed_field_count = 6;
inline constexpr std::array<fixed_field, fixed_field_count> fixed_fields{
    {{1, 3}, {4, 12}, {14, 22}, {24, 36}, {39, 47}, {49, 61}}};
/// Index of the field holding the 'MARKER' keyword in a fixed COLUMNS line.
inline constexpr std::size_t fixed_marker_field = 2;

/// Text of the integer markers.
inline constexpr std::string_view marker_keyword = "'MARKER'";
inline constexpr std::string_view marker_begin = "'INTORG'";
inline constexpr std::string_view marker_end = "'INTEND'";

/// Parses one MPS text in one format; use through parse_mps.
class mps_reader {
public:
    mps_reader(std::string_view text, const std::string& file, bool fixed)
        : text_(text), file_(file), fixed_(fixed) {}

    lp::lp_problem run() {
        std::size_t pos = 0;
        while (pos < text_.size()) {
            const std::size_t newline = text_.find('\n', pos);
            std::string_view line =
                text_.substr(pos, newline == std::string_view::npos ? std::string_view::npos : newline - pos);
            pos = newline == std::string_view::npos ? text_.size() : newline + 1;
            ++line_no_;
            if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
            if (line.empty() || line.front() == '*' || trim(line).empty()) continue;
            if (!is_blank(line.front())) {
                if (header(line)) return finish();
            } else {
                data_line(line);
            }
        }
        fail("mps.missing_endata", "file ends without an ENDATA line");
    }

private:
    enum class section { none, name, objsense, objname, rows, columns, rhs, ranges, bounds };
    static constexpr int objective_row = -1;
    static constexpr int dropped_row = -2;

    /// The first non-empty set name of a section; lines naming another set are skipped.
    struct set_filter {
        std::string name;
        bool chosen = false;
        bool accepts(std::string_view set) {
            if (set.empty()) return true;
            if (!chosen) {
                name = std::string(set);
                chosen = true;
                return true;
            }
            return set == name;
        }
    };

    [[noreturn]] void fail(const std::string& id, const std::string& reason) const {
        throw parse_error(id, file_, line_no_, reason);
    }

    static std::string quoted(std::string_view s) { return quoted_for_message(s); }

    double number(std::string_view text, const char* what, bool finite) const {
        double v = 0;
        if (!parse_number(text, v)) fail("mps.bad_number", concat(quoted(text), " is not a number (", what, ")"));
        if (finite && !std::isfinite(v)) fail("mps.bad_number", concat(what, " ", quoted(text), " must be finite"));
        return v;
    }

    static bool sense_word(std::string_view w, lp::objective_sense& sense) {
        std::string u(w);
        for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        if (u == "MAX" || u == "MAXIMIZE" || u == "MAXIMISE") {
            sense = lp::objective_sense::maximize;
            return true;
        }
        if (u == "MIN" || u == "MINIMIZE" || u == "MINIMISE") {
            sense = lp::objective_sense::minimize;
            return true;
        }
        return false;
    }

    void set_sense(std::string_view w) {
        if (!sense_word(w, problem_.sense))
            fail("mps.bad_objsense", concat(quoted(w), " is not an objective sense (MAX or MIN)"));
    }

    /// A line starting in column 1; returns true at ENDATA.
    bool header(std::string_view line) {
        split_fields(line, tokens_);
        const std::string_view keyword = tokens_.front();
        const std::string_view rest = trim(line.substr(keyword.size()));
        lp::objective_sense ignored{};
        // Some writers put the sense word of an OBJSENSE section in column 1.
        if (section_ == section::objsense && tokens_.size() == 1 && sense_word(keyword, ignored)) {
            set_sense(keyword);
            return false;
        }
        if (section_ == section::rows) end_rows();

        auto once = [&](bool& seen) {
            if (seen) fail("mps.section_order", concat(keyword, " section given twice"));
            seen = true;
        };
        if (keyword == "NAME") {
            if (section_ != section::none) fail("mps.section_order", "NAME must be the first section");
            problem_.name = std::string(rest);
            section_ = section::name;
        } else if (keyword == "OBJSENSE") {
            once(seen_objsense_);
            section_ = section::objsense;
            if (!rest.empty()) objsense_fields(rest);
        } else if (keyword == "OBJNAME") {
            if (seen_rows_) fail("mps.section_order", "OBJNAME must come before ROWS");
            once(seen_objname_);
            section_ = section::objname;
            if (!rest.empty()) objname_fields(rest);
        } else if (keyword == "ROWS") {
            once(seen_rows_);
            section_ = section::rows;
        } else if (keyword == "COLUMNS") {
            if (!seen_rows_) fail("mps.missing_section", "COLUMNS section before any ROWS section");
            once(seen_columns_);
            begin_columns();
            section_ = section::columns;
        } else if (keyword == "RHS" || keyword == "RANGES" || keyword == "BOUNDS") {
            if (!seen_columns_) fail("mps.missing_section", concat(keyword, " section before any COLUMNS section"));
            if (keyword == "RHS") {
                once(seen_rhs_);
                section_ = section::rhs;
            } else if (keyword == "RANGES") {
                once(seen_ranges_);
                section_ = section::ranges;
            } else {
                once(seen_bounds_);
                section_ = section::bounds;
            }
        } else if (keyword == "ENDATA") {
            if (!seen_rows_) fail("mps.missing_section", "ENDATA without a ROWS section");
            if (!seen_columns_) fail("mps.missing_section", "ENDATA without a COLUMNS section");
            return true;
        } else {
            fail("mps.unknown_section", concat("unknown or unsupported section ", quoted(keyword)));
        }
        return false;
    }

    void data_line(std::string_view line) {
        switch (section_) {
        case section::none: fail("mps.unexpected_data", "data line before the first section");
        case section::name: fail("mps.unexpected_data", "data line in the NAME section");
        case section::objsense: objsense_fields(trim(line)); return;
        case section::objname: objname_fields(trim(line)); return;
        case section::rows: rows_line(line); return;
        case section::columns: columns_line(line); return;
        case section::rhs: rhs_line(line); return;
        case section::ranges: ranges_line(line); return;
        case section::bounds: bounds_line(line); return;
        }
    }

    /// Splits a fixed-format data line into fields_, rejecting text between
    /// or after the field columns.
    void fixed_split(std::string_view line) {
        std::size_t gap_begin = 0;
        auto check_gap = [&](std::size_t gap_end) {
            for (std::size_t i = gap_begin; i < std::min(gap_end, line.size()); ++i)
                if (!is_blank(line[i]))
                    fail("mps.bad_fixed_field",
                         concat("text outside the fixed-format fields at column ", std::to_string(i + 1)));
        };
        for (std::size_t k = 0; k < fixed_field_count; ++k) {
            check_gap(fixed_fields[k].begin);
            fields_[k] = trim(slice(line, fixed_fields[k].begin, fixed_fields[k].end));
            gap_begin = fixed_fields[k].end;
        }
        check_gap(line.size());
    }

    void field_count(const char* expected) const {
        fail("mps.bad_field_count", concat("wrong number of fields, expected ", expected));
    }

    void objsense_fields(std::string_view text) {
        if (!fixed_) {
            split_fields(text, tokens_);
            if (tokens_.size() != 1) field_count("one objective sense");
        }
        set_sense(text);
    }

    void objname_fields(std::string_view text) {
        if (!fixed_) {
            split_fields(text, tokens_);
            if (tokens_.size() != 1) field_count("one row name");
        }
        objname_ = std::string(text);
    }

    // ---- ROWS -------------------------------------------------------------
    void rows_line(std::string_view line) {
        std::string_view type, name;
        if (fixed_) {
            fixed_split(line);
            for (std::size_t k = 2; k < fixed_field_count; ++k)
                if (!fields_[k].empty()) field_count("row type and row name");
            type = fields_[0];
            name = fields_[1];
            if (type.empty() || name.empty()) field_count("row type and row name");
        } else {
            split_fields(line, tokens_);
            if (tokens_.size() != 2) field_count("row type and row name");
            type = tokens_[0];
            name = tokens_[1];
        }
        const char t = type.size() == 1 ? static_cast<char>(std::toupper(static_cast<unsigned char>(type[0]))) : '?';
        if (t != 'N' && t != 'E' && t != 'L' && t != 'G')
            fail("mps.bad_row_type", concat("row type ", quoted(type), " is not N, E, L or G"));
        if (rows_.count(name) != 0) fail("mps.duplicate_row", concat("row ", quoted(name), " defined twice"));
        if (t == 'N') {
            const bool is_objective = !has_objective_ && (objname_.empty() || name == objname_);
            rows_.emplace(std::string(name), is_objective ? objective_row : dropped_row);
            if (is_objective) {
                problem_.objective_name = std::string(name);
                has_objective_ = true;
            }
            return;
        }
        rows_.emplace(std::string(name), static_cast<int>(row_type_.size()));
        row_type_.push_back(t);
        problem_.row_names.emplace_back(name);
    }

    void end_rows() {
        if (has_objective_) return;
        if (objname_.empty()) fail("mps.no_objective", "the ROWS section has no N (objective) row");
        fail("mps.no_objective", concat("OBJNAME names ", quoted(objname_), " but ROWS has no N row of that name"));
    }

    // ---- COLUMNS ----------------------------------------------------------
    void begin_columns() {
        const std::size_t m = row_type_.size();
        last_col_.assign(m + 1, -1);
        rhs_.assign(m, 0.0);
        range_.assign(m, 0.0);
        has_rhs_.assign(m, false);
        has_range_.assign(m, false);
    }

    void marker(std::string_view type) {
        if (type == marker_begin) {
            if (in_integer_block_) fail("mps.bad_marker", "INTORG marker inside an integer block");
            in_integer_block_ = true;
        } else if (type == marker_end) {
            if (!in_integer_block_) fail("mps.bad_marker", "INTEND marker without a preceding INTORG");
            in_integer_block_ = false;
        } else {
            fail("mps.bad_marker", concat("marker type ", quoted(type), " is not 'INTORG' or 'INTEND'"));
        }
    }

    /// The column named `name`, created on first sight. Re-entering an
    /// earlier column (a split column) re-marks its rows for entry(), at the
    /// cost of one pass over the entries read so far (split columns are rare).
    int column(std::string_view name) {
        if (const auto it = cols_.find(name); it != cols_.end()) {
            const int j = it->second;
            if (j != current_col_) {
                for (const lp::triplet& t : entries_)
                    if (t.col == j) last_col_[static_cast<std::size_t>(t.row)] = j;
                if (has_cost_[static_cast<std::size_t>(j)]) last_col_[row_type_.size()] = j;
                current_col_ = j;
            }
            return j;
        }
        const int j = problem_.num_cols();
        current_col_ = j;
        has_cost_.push_back(false);
        cols_.emplace(std::string(name), j);
        problem_.cost.push_back(0.0);
        problem_.col_lower.push_back(0.0);
        problem_.col_upper.push_back(lp::inf);
        problem_.col_kind.push_back(in_integer_block_ ? lp::var_kind::integer : lp::var_kind::continuous);
        problem_.col_names.emplace_back(name);
        lower_given_.push_back(false);
        return j;
    }

    int row(std::string_view name) const {
        const auto it = rows_.find(name);
        if (it == rows_.end()) fail("mps.unknown_row", concat("row ", quoted(name), " is not in the ROWS section"));
        return it->second;
    }

    void entry(int j, std::string_view row_name, std::string_view value_text) {
        const double v = number(value_text, "coefficient", true);
        const int i = row(row_name);
        if (i == dropped_row) return;
        // last_col_[slot] == j exactly when column j has an entry in that row
        // (slot m = objective): set when an entry is added, restored by column()
        // when a split column is re-entered.
        const std::size_t slot = i == objective_row ? row_type_.size() : static_cast<std::size_t>(i);
        if (last_col_[slot] == j)
            fail("mps.duplicate_entry", concat("column ", quoted(problem_.col_names[static_cast<std::size_t>(j)]),
                                               " has a second entry for row ", quoted(row_name)));
        last_col_[slot] = j;
        if (i == objective_row) {
            problem_.cost[static_cast<std::size_t>(j)] = v;
            has_cost_[static_cast<std::size_t>(j)] = true;
        } else {
            entries_.push_back({i, j, v});
        }
    }

    /// Up to two (row, value) pairs; fails unless the pairs are complete.
    struct pairs {
        std::array<std::string_view, 4> field{};
        std::size_t count = 0;
    };

    /// Pairs from fixed fields 2..5 (0-based); a pair is both empty or both set.
    pairs fixed_pairs(bool required, const char* expected) const {
        pairs p;
        for (std::size_t k = 2; k < fixed_field_count; k += 2) {
            const bool has_name = !fields_[k].empty();
            const bool has_value = !fields_[k + 1].empty();
            if (has_name != has_value || (!has_name && k == 2 && fields_[4].size() + fields_[5].size() > 0))
                field_count(expected);
            if (has_name) {
                p.field[p.count * 2] = fields_[k];
                p.field[p.count * 2 + 1] = fields_[k + 1];
                ++p.count;
            }
        }
        if (required && p.count == 0) field_count(expected);
        return p;
    }

    pairs free_pairs(std::size_t first) const {
        pairs p;
        for (std::size_t k = first; k + 1 < tokens_.size(); k += 2) {
            p.field[p.count * 2] = tokens_[k];
            p.field[p.count * 2 + 1] = tokens_[k + 1];
            ++p.count;
        }
        return p;
    }

    void columns_line(std::string_view line) {
        static constexpr const char* expected = "column name and one or two (row, value) pairs";
        std::string_view col;
        pairs p;
        if (fixed_) {
            if (trim(slice(line, fixed_fields[fixed_marker_field].begin, fixed_fields[fixed_marker_field].end)) ==
                marker_keyword) {
                marker(trim(slice(line, fixed_fields[fixed_marker_field].end, line.size())));
                return;
            }
            fixed_split(line);
            if (!fields_[0].empty() || fields_[1].empty()) field_count(expected);
            col = fields_[1];
            p = fixed_pairs(false, expected);
        } else {
            split_fields(line, tokens_);
            if (tokens_.size() >= 2 && tokens_[1] == marker_keyword) {
                if (tokens_.size() != 3) fail("mps.bad_marker", "a marker line needs a name, 'MARKER' and its type");
                marker(tokens_[2]);
                return;
            }
            if (tokens_.size() % 2 == 0 || tokens_.size() > 5) field_count(expected);
            col = tokens_[0];
            p = free_pairs(1);
        }
        const int j = column(col);
        for (std::size_t k = 0; k < p.count; ++k) entry(j, p.field[2 * k], p.field[2 * k + 1]);
    }

    // ---- RHS and RANGES ---------------------------------------------------
    /// The set name and pairs of an RHS or RANGES line.
    pairs set_pairs(std::string_view line, std::string_view& set) {
        static constexpr const char* expected = "[set name] and one or two (row, value) pairs";
        if (fixed_) {
            fixed_split(line);
            if (!fields_[0].empty()) field_count(expected);
            set = fields_[1];
            return fixed_pairs(true, expected);
        }
        split_fields(line, tokens_);
        const std::size_t n = tokens_.size();
        if (n < 2 || n > 5) field_count(expected);
        const bool has_set = n % 2 == 1;
        set = has_set ? tokens_[0] : std::string_view{};
        return free_pairs(has_set ? 1 : 0);
    }

    void rhs_line(std::string_view line) {
        std::string_view set;
        const pairs p = set_pairs(line, set);
        if (!rhs_set_.accepts(set)) return;
        for (std::size_t k = 0; k < p.count; ++k) {
            const std::string_view name = p.field[2 * k];
            const double v = number(p.field[2 * k + 1], "right-hand side", true);
            const int i = row(name);
            if (i == dropped_row) continue;
            if (i == objective_row) {
                if (has_objective_rhs_) fail("mps.duplicate_rhs", concat("second RHS for the objective row ", quoted(name)));
                problem_.objective_offset = -v;
                has_objective_rhs_ = true;
                continue;
            }
            const auto r = static_cast<std::size_t>(i);
            if (has_rhs_[r]) fail("mps.duplicate_rhs", concat("second RHS for row ", quoted(name)));
            rhs_[r] = v;
            has_rhs_[r] = true;
        }
    }

    void ranges_line(std::string_view line) {
        std::string_view set;
        const pairs p = set_pairs(line, set);
        if (!range_set_.accepts(set)) return;
        for (std::size_t k = 0; k < p.count; ++k) {
            const std::string_view name = p.field[2 * k];
            const double v = number(p.field[2 * k + 1], "range", true);
            const int i = row(name);
            if (i < 0) continue; // ranges on N rows mean nothing
            const auto r = static_cast<std::size_t>(i);
            if (has_range_[r]) fail("mps.duplicate_range", concat("second RANGES value for row ", quoted(name)));
            range_[r] = v;
            has_range_[r] = true;
        }
    }

    // ---- BOUNDS -----------------------------------------------------------
    void bounds_line(std::string_view line) {
        static constexpr const char* expected = "bound type, [set name], column name and value";
        std::string_view type, set, col, value;
        if (fixed_) {
            fixed_split(line);
            if (!fields_[4].empty() || !fields_[5].empty() || fields_[2].empty()) field_count(expected);
            type = fields_[0];
            set = fields_[1];
            col = fields_[2];
            value = fields_[3];
        } else {
            split_fields(line, tokens_);
            type = tokens_[0];
        }
        const bool takes_value = type == "UP" || type == "LO" || type == "FX" || type == "LI" || type == "UI";
        const bool no_value = type == "FR" || type == "MI" || type == "PL" || type == "BV";
        if (!takes_value && !no_value)
            fail("mps.bad_bound_type", concat("bound type ", quoted(type), " is not UP, LO, FX, FR, MI, PL, BV, LI or UI"));
        if (!fixed_) {
            const std::size_t n = tokens_.size();
            if (takes_value && n == 4) {
                set = tokens_[1], col = tokens_[2], value = tokens_[3];
            } else if (takes_value && n == 3) {
                col = tokens_[1], value = tokens_[2];
            } else if (no_value && n == 2) {
                col = tokens_[1];
            } else if (no_value && (n == 3 || n == 4)) {
                set = tokens_[1], col = tokens_[2];
                if (n == 4) value = tokens_[3];
            } else {
                field_count(expected);
            }
        }
        if (takes_value && value.empty()) field_count(expected);
        // A value after FR/MI/PL/BV is tolerated but must be a number; it is ignored.
        const double v = value.empty() ? 0.0 : number(value, "bound", false);
        if (!bound_set_.accepts(set)) return;
        const auto it = cols_.find(col);
        if (it == cols_.end()) fail("mps.unknown_column", concat("column ", quoted(col), " is not in the COLUMNS section"));
        const auto j = static_cast<std::size_t>(it->second);
        double& lower = problem_.col_lower[j];
        double& upper = problem_.col_upper[j];
        auto infinite_bound = [&] {
            fail("mps.bad_bound", concat(type, " bound ", quoted(value), " on column ", quoted(col),
                                         " is not a valid value for this bound type"));
        };
        if (type == "UP" || type == "UI") {
            if (v == -lp::inf) infinite_bound();
            upper = v;
            if (!lower_given_[j] && v < 0) lower = -lp::inf;
        } else if (type == "LO" || type == "LI") {
            if (v == lp::inf) infinite_bound();
            lower = v;
            lower_given_[j] = true;
        } else if (type == "FX") {
            if (!std::isfinite(v)) infinite_bound();
            lower = upper = v;
            lower_given_[j] = true;
        } else if (type == "FR") {
            lower = -lp::inf;
            upper = lp::inf;
            lower_given_[j] = true;
        } else if (type == "MI") {
            lower = -lp::inf;
            lower_given_[j] = true;
        } else if (type == "PL") {
            upper = lp::inf;
        } else { // BV
            lower = 0.0;
            upper = 1.0;
            lower_given_[j] = true;
        }
        if (type == "BV" || type == "LI" || type == "UI") problem_.col_kind[j] = lp::var_kind::integer;
    }

    // ---- result -----------------------------------------------------------
    lp::lp_problem finish() {
        const std::size_t m = row_type_.size();
        problem_.row_lower.resize(m);
        problem_.row_upper.resize(m);
        for (std::size_t i = 0; i < m; ++i) {
            const double r = rhs_[i];
            const double range = range_[i];
            double lower = r, upper = r;
            if (row_type_[i] == 'L') {
                lower = has_range_[i] ? r - std::fabs(range) : -lp::inf;
            } else if (row_type_[i] == 'G') {
                upper = has_range_[i] ? r + std::fabs(range) : lp::inf;
            } else if (has_range_[i]) { // E
                if (range > 0) upper = r + range;
                if (range < 0) lower = r + range;
            }
            problem_.row_lower[i] = lower;
            problem_.row_upper[i] = upper;
        }
        problem_.matrix = lp::csc_matrix::from_triplets(static_cast<int>(m), problem_.num_cols(), std::move(entries_));
        return std::move(problem_);
    }

    std::string_view text_;
    const std::string& file_;
    bool fixed_;
    std::size_t line_no_ = 0;
    section section_ = section::none;
    bool seen_objsense_ = false, seen_objname_ = false, seen_rows_ = false, seen_columns_ = false;
    bool seen_rhs_ = false, seen_ranges_ = false, seen_bounds_ = false;

    std::vector<std::string_view> tokens_;
    std::array<std::string_view, fixed_field_count> fields_{};

    lp::lp_problem problem_;
    std::string objname_;
    bool has_objective_ = false;
    bool has_objective_rhs_ = false;
    name_index rows_;
    std::vector<char> row_type_;
    std::vector<double> rhs_, range_;
    std::vector<bool> has_rhs_, has_range_;
    name_index cols_;
    std::vector<bool> lower_given_;
    bool in_integer_block_ = false;
    std::vector<lp::triplet> entries_;
    std::vector<int> last_col_;   ///< per row, then the objective: last column with an entry there
    std::vector<bool> has_cost_;  ///< per column: an objective entry was given
    int current_col_ = -1;
    set_filter rhs_set_, range_set_, bound_set_;
};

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
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw io_error("file.open_failed", path, detail::concat("cannot open for writing: ", std::strerror(errno)));
    write_mps(p, out);
    out.flush();
    if (!out) throw io_error("file.write_failed", path, "writing failed");
}

} // namespace scanplan::io
