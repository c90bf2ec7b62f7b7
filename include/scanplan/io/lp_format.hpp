// CPLEX LP format writer: lp::lp_problem as LP text (objective with constant,
// constraints, Bounds, General and Binary sections) for other solvers to read.
#pragma once

#include "../core/error.hpp"
#include "../lp/lp_problem.hpp"
#include "detail/atomic_file.hpp"
#include "mps.hpp" // detail::concat, detail::format_number, detail::unique_names

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cerrno>
#include <cstddef>
#include <cstring>
#include <fstream>
#include <ostream>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

/// \file
/// Layout written by write_lp:
///
///     \ Problem name: <name>
///     Minimize                      (or Maximize)
///      obj: 2 x - 3 y + 4.5         (objective constant as a trailing term)
///     Subject To
///      c1: x + y >= 1
///      c2_lo: x - y >= -2           (a boxed row lo <= a'x <= hi becomes two
///      c2_hi: x - y <= 5             rows <name>_lo and <name>_hi)
///     Bounds
///      x <= 4  |  -2 <= y <= 3  |  z >= 1  |  -inf <= u <= 2  |  v free  |  w = 2.5
///     General
///      y
///     Binary
///      b
///     End
///
/// Boxed rows are split in two because the two-sided "lo <= expr <= hi" form
/// is not read by every LP reader, and the CPLEX "expr - RgName = lo" form adds
/// a column; two plain rows are read by CPLEX, CBC (CoinLpIO), HiGHS, SCIP and
/// GLPK alike and keep the columns unchanged. Free rows are left out (with a
/// comment line), as are rows of a problem without columns. Default bounds
/// [0, +inf) are not written; integer columns with bounds [0, 1] go to Binary,
/// other integer columns to General. Numbers are in shortest round-trip form.
///
/// Names follow the CPLEX LP rules: characters other than letters, digits and
/// !#$%&(),.;?@_{}~ become '_'; a name that starts with a digit or '.', that
/// could read as a number exponent ("e", "E12", "ee..."), or that is an LP
/// keyword gets a leading '_'; names are cut to lp_max_name_length; empty
/// names become R<i> / C<j> / obj (a boxed row R<i>_lo, R<i>_hi), and a name
/// already taken gets "_<k>" appended (k = 1, 2, ...).
/// Lines wrap before lp_wrap_width characters where a term allows it, so no
/// line reaches the 255-character limit some readers have.

namespace scanplan::io {

namespace detail {

/// Longest name written (leaves room for a coefficient on one line).
inline constexpr std::size_t lp_max_name_length = 128;
/// Lines are wrapped before they pass this width (a single long term may
/// exceed it, never lp_line_limit).
inline constexpr std::size_t lp_wrap_width = 80;
/// Line length that must never be reached.
inline constexpr std::size_t lp_line_limit = 255;

inline bool lp_name_char(char c) {
    static constexpr std::string_view symbols = "!#$%&(),.;?@_{}~";
    const auto u = static_cast<unsigned char>(c);
    return u < 0x80 && (std::isalnum(u) != 0 || symbols.find(c) != std::string_view::npos);
}

inline bool lp_keyword(std::string_view s) {
    static constexpr std::string_view keywords[] = {
        "minimize", "maximize", "minimise", "maximise", "minimum",  "maximum", "min",  "max",
        "subject",  "such",     "that",     "to",       "st",       "s.t.",    "st.",  "bounds",
        "bound",    "general",  "generals", "gen",      "integer",  "integers", "int", "binary",
        "binaries", "bin",      "semi-continuous", "semis", "semi", "sos",     "end",  "free",
        "inf",      "infinity"};
    std::string lower(s);
    for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (std::string_view k : keywords)
        if (lower == k) return true;
    return false;
}

/// `raw` made a legal CPLEX LP name, or empty when it is empty.
inline std::string lp_name(std::string_view raw) {
    std::string s(raw.substr(0, std::min(raw.size(), lp_max_name_length)));
    for (char& c : s)
        if (!lp_name_char(c)) c = '_';
    if (s.empty()) return s;
    const auto first = static_cast<unsigned char>(s[0]);
    const bool exponent_like =
        (s[0] == 'e' || s[0] == 'E') &&
        (s.size() == 1 || std::isdigit(static_cast<unsigned char>(s[1])) != 0 || s[1] == 'e' || s[1] == 'E');
    if (std::isdigit(first) != 0 || s[0] == '.' || exponent_like || lp_keyword(s)) s.insert(s.begin(), '_');
    return s;
}

/// Collects the tokens of one statement and wraps it into lines.
class lp_line {
public:
    explicit lp_line(std::ostream& out) : out_(out) {}
    /// Appends a token, which starts with its separating blank.
    void add(std::string_view token) {
        if (!line_.empty() && line_.size() + token.size() > lp_wrap_width) {
            out_ << line_ << '\n';
            line_.clear();
        }
        line_ += token;
    }
    void end() {
        if (!line_.empty()) out_ << line_ << '\n';
        line_.clear();
    }

private:
    std::ostream& out_;
    std::string line_;
};

/// " + 2 x", " - x"; the first term of an expression drops the "+".
inline std::string lp_term(double coefficient, const std::string& name, bool first) {
    std::string t = coefficient < 0 ? " -" : (first ? "" : " +");
    const double magnitude = std::fabs(coefficient);
    if (magnitude != 1.0) t = concat(t, " ", format_number(magnitude));
    return concat(t, " ", name);
}

} // namespace detail

/// Writes `p` in CPLEX LP format (see the file comment). Throws
/// invalid_argument when `p` fails lp_problem::validate().
inline void write_lp(const lp::lp_problem& p, std::ostream& out) {
    p.validate();
    using detail::format_number;
    const auto m = static_cast<std::size_t>(p.num_rows());
    const auto n = static_cast<std::size_t>(p.num_cols());

    // Column names.
    std::vector<std::string> wanted(n);
    for (std::size_t j = 0; j < n && j < p.col_names.size(); ++j) wanted[j] = detail::lp_name(p.col_names[j]);
    std::unordered_set<std::string> used;
    const std::vector<std::string> col =
        detail::unique_names(wanted, [](std::size_t j) { return detail::concat("C", std::to_string(j)); }, used);

    // Row kinds and the labels they need: the objective, then one per row,
    // two per boxed row.
    enum class row_kind { omitted, equal, less, greater, boxed };
    std::vector<std::size_t> row_count(m, 0);
    for (std::size_t j = 0; j < n; ++j)
        for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k)
            ++row_count[static_cast<std::size_t>(p.matrix.index[static_cast<std::size_t>(k)])];
    std::vector<row_kind> kind(m);
    std::vector<std::string> label_wanted{detail::lp_name(p.objective_name)};
    std::vector<std::string> label_fallback{"obj"};
    std::vector<std::size_t> first_label(m, 0);
    for (std::size_t i = 0; i < m; ++i) {
        const double lo = p.row_lower[i], hi = p.row_upper[i];
        kind[i] = lo == hi                               ? row_kind::equal
                  : lo == -lp::inf && hi == lp::inf      ? row_kind::omitted
                  : lo == -lp::inf                        ? row_kind::less
                  : hi == lp::inf                         ? row_kind::greater
                                                          : row_kind::boxed;
        if (n == 0) kind[i] = row_kind::omitted;
        if (kind[i] == row_kind::omitted) continue;
        const std::string base = i < p.row_names.size() ? detail::lp_name(p.row_names[i]) : std::string();
        const std::string generated = detail::concat("R", std::to_string(i));
        first_label[i] = label_wanted.size();
        if (kind[i] == row_kind::boxed) {
            label_wanted.push_back(base.empty() ? std::string() : detail::concat(base, "_lo"));
            label_wanted.push_back(base.empty() ? std::string() : detail::concat(base, "_hi"));
            label_fallback.push_back(detail::concat(generated, "_lo"));
            label_fallback.push_back(detail::concat(generated, "_hi"));
        } else {
            label_wanted.push_back(base);
            label_fallback.push_back(generated);
        }
    }
    used.clear();
    const std::vector<std::string> label =
        detail::unique_names(label_wanted, [&](std::size_t k) { return label_fallback[k]; }, used);

    // Row-wise copy of the matrix.
    std::vector<std::size_t> row_start(m + 1, 0);
    for (std::size_t i = 0; i < m; ++i) row_start[i + 1] = row_start[i] + row_count[i];
    std::vector<std::size_t> fill(row_start.begin(), row_start.end() - 1);
    std::vector<std::size_t> entry_col(row_start[m]);
    std::vector<double> entry_value(row_start[m]);
    for (std::size_t j = 0; j < n; ++j)
        for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k) {
            const auto ku = static_cast<std::size_t>(k);
            const std::size_t e = fill[static_cast<std::size_t>(p.matrix.index[ku])]++;
            entry_col[e] = j;
            entry_value[e] = p.matrix.value[ku];
        }

    std::string name(p.name);
    for (char& c : name)
        if (c == '\n' || c == '\r') c = ' ';
    if (name.size() > detail::lp_max_name_length) name.resize(detail::lp_max_name_length);
    if (!name.empty()) out << "\\ Problem name: " << name << '\n';
    out << (p.sense == lp::objective_sense::maximize ? "Maximize\n" : "Minimize\n");

    detail::lp_line line(out);
    line.add(detail::concat(" ", label[0], ":"));
    bool first = true;
    for (std::size_t j = 0; j < n; ++j) {
        if (p.cost[j] == 0.0) continue;
        line.add(detail::lp_term(p.cost[j], col[j], first));
        first = false;
    }
    if (p.objective_offset != 0.0) {
        const double c = p.objective_offset;
        line.add(detail::concat(c < 0 ? " -" : (first ? "" : " +"), " ", format_number(std::fabs(c))));
        first = false;
    }
    if (first) line.add(n > 0 ? detail::concat(" 0 ", col[0]) : std::string(" 0"));
    line.end();

    out << "Subject To\n";
    auto constraint = [&](std::size_t i, const std::string& row_label, std::string_view sense, double rhs) {
        line.add(detail::concat(" ", row_label, ":"));
        for (std::size_t e = row_start[i]; e < row_start[i + 1]; ++e)
            line.add(detail::lp_term(entry_value[e], col[entry_col[e]], e == row_start[i]));
        if (row_start[i] == row_start[i + 1]) line.add(detail::concat(" 0 ", col[0]));
        line.add(detail::concat(" ", sense, " ", format_number(rhs)));
        line.end();
    };
    for (std::size_t i = 0; i < m; ++i) {
        const std::size_t l = first_label[i];
        switch (kind[i]) {
        case row_kind::omitted:
            out << "\\ row " << detail::lp_name(p.row_label(i))
                << (n == 0 ? " has no columns" : " is free") << " and is left out\n";
            break;
        case row_kind::equal: constraint(i, label[l], "=", p.row_lower[i]); break;
        case row_kind::less: constraint(i, label[l], "<=", p.row_upper[i]); break;
        case row_kind::greater: constraint(i, label[l], ">=", p.row_lower[i]); break;
        case row_kind::boxed:
            constraint(i, label[l], ">=", p.row_lower[i]);
            constraint(i, label[l + 1], "<=", p.row_upper[i]);
            break;
        }
    }

    std::vector<std::size_t> general, binary;
    bool bounds_header = false;
    for (std::size_t j = 0; j < n; ++j) {
        const double lo = p.col_lower[j], hi = p.col_upper[j];
        if (p.col_kind[j] == lp::var_kind::integer) {
            if (lo == 0.0 && hi == 1.0) {
                binary.push_back(j);
                continue;
            }
            general.push_back(j);
        }
        std::string bound;
        if (lo == hi)
            bound = detail::concat(col[j], " = ", format_number(lo));
        else if (lo == -lp::inf && hi == lp::inf)
            bound = detail::concat(col[j], " free");
        else if (lo == -lp::inf)
            bound = detail::concat("-inf <= ", col[j], " <= ", format_number(hi));
        else if (hi == lp::inf && lo != 0.0)
            bound = detail::concat(col[j], " >= ", format_number(lo));
        else if (hi != lp::inf && lo == 0.0 && hi >= 0.0)
            bound = detail::concat(col[j], " <= ", format_number(hi));
        else if (hi != lp::inf)
            bound = detail::concat(format_number(lo), " <= ", col[j], " <= ", format_number(hi));
        if (bound.empty()) continue;
        if (!bounds_header) out << "Bounds\n";
        bounds_header = true;
        out << ' ' << bound << '\n';
    }
    auto name_list = [&](const char* header, const std::vector<std::size_t>& which) {
        if (which.empty()) return;
        out << header << '\n';
        for (std::size_t j : which) line.add(detail::concat(" ", col[j]));
        line.end();
    };
    name_list("General", general);
    name_list("Binary", binary);
    out << "End\n";
}

/// Writes `p` in CPLEX LP format to the file at `path`. Throws io_error
/// "file.open_failed" / "file.write_failed".
inline void write_lp(const lp::lp_problem& p, const std::string& path) {
    p.validate();
    detail::write_file_atomically(path, "file.open_failed", "file.write_failed", [&](std::ostream& out) { write_lp(p, out); });
}

} // namespace scanplan::io
