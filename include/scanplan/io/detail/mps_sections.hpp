// The section parsers of the MPS reader: ROWS, COLUMNS (with integer markers), RHS,
// RANGES and BOUNDS, each a small class over the problem read so far (mps_model).
#pragma once

#include "../../lp/lp_problem.hpp"
#include "mps_fields.hpp"
#include "mps_text.hpp"

#include <cctype>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace scanplan::io::detail {

/// The problem read so far and the name look-ups the sections share.
struct mps_model {
    static constexpr int objective_row = -1;
    static constexpr int dropped_row = -2;

    lp::lp_problem problem;
    std::string objname;           ///< the objective row named by OBJNAME (empty: the first N row)
    bool has_objective = false;
    bool has_objective_rhs = false;
    name_index rows;               ///< row name -> row index, objective_row or dropped_row
    std::vector<char> row_type;    ///< per row: E, L or G
    std::vector<double> rhs, range;
    std::vector<bool> has_rhs, has_range;
    name_index cols;
    std::vector<bool> lower_given; ///< per column: a BOUNDS line set its lower bound
    std::vector<lp::triplet> entries;

    int row(const mps_fields& in, std::string_view name) const {
        const auto it = rows.find(name);
        if (it == rows.end()) in.fail("mps.unknown_row", concat("row ", in.quoted(name), " is not in the ROWS section"));
        return it->second;
    }

    /// Row bounds from the RHS, RANGES and row types; the matrix from the entries.
    lp::lp_problem finish() {
        const std::size_t m = row_type.size();
        problem.row_lower.resize(m);
        problem.row_upper.resize(m);
        for (std::size_t i = 0; i < m; ++i) {
            const double r = rhs[i];
            const double rg = range[i];
            double lower = r, upper = r;
            if (row_type[i] == 'L') {
                lower = has_range[i] ? r - std::fabs(rg) : -lp::inf;
            } else if (row_type[i] == 'G') {
                upper = has_range[i] ? r + std::fabs(rg) : lp::inf;
            } else if (has_range[i]) { // E
                if (rg > 0) upper = r + rg;
                if (rg < 0) lower = r + rg;
            }
            problem.row_lower[i] = lower;
            problem.row_upper[i] = upper;
        }
        problem.matrix = lp::csc_matrix::from_triplets(static_cast<int>(m), problem.num_cols(), std::move(entries));
        return std::move(problem);
    }
};

/// The first non-empty set name of a section; lines naming another set are skipped.
struct mps_set_filter {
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

/// The (row name, value) pairs of an RHS or RANGES line of the set in force,
/// in order, each value parsed (`what` names it in errors) before f sees it.
template <class F>
void for_each_row_value(mps_fields& in, mps_set_filter& filter, std::string_view line, const char* what, F f) {
    std::string_view set;
    const mps_pairs p = in.set_pairs(line, set);
    if (!filter.accepts(set)) return;
    for (std::size_t k = 0; k < p.count; ++k) f(p.field[2 * k], in.number(p.field[2 * k + 1], what, true));
}

// ---- ROWS -------------------------------------------------------------------
class mps_rows_section {
public:
    mps_rows_section(mps_fields& in, mps_model& md) : in_(in), md_(md) {}

    void line(std::string_view line) {
        std::string_view type, name;
        if (in_.fixed()) {
            in_.fixed_split(line);
            const auto& f = in_.fields();
            for (std::size_t k = 2; k < fixed_field_count; ++k)
                if (!f[k].empty()) in_.field_count("row type and row name");
            type = f[0];
            name = f[1];
            if (type.empty() || name.empty()) in_.field_count("row type and row name");
        } else {
            in_.split(line);
            const auto& t = in_.tokens();
            if (t.size() != 2) in_.field_count("row type and row name");
            type = t[0];
            name = t[1];
        }
        const char t = type.size() == 1 ? static_cast<char>(std::toupper(static_cast<unsigned char>(type[0]))) : '?';
        if (t != 'N' && t != 'E' && t != 'L' && t != 'G')
            in_.fail("mps.bad_row_type", concat("row type ", in_.quoted(type), " is not N, E, L or G"));
        if (md_.rows.count(name) != 0) in_.fail("mps.duplicate_row", concat("row ", in_.quoted(name), " defined twice"));
        if (t == 'N') {
            const bool is_objective = !md_.has_objective && (md_.objname.empty() || name == md_.objname);
            md_.rows.emplace(std::string(name), is_objective ? mps_model::objective_row : mps_model::dropped_row);
            if (is_objective) {
                md_.problem.objective_name = std::string(name);
                md_.has_objective = true;
            }
            return;
        }
        md_.rows.emplace(std::string(name), static_cast<int>(md_.row_type.size()));
        md_.row_type.push_back(t);
        md_.problem.row_names.emplace_back(name);
    }

    /// At the header after ROWS: there must be an objective row.
    void end() const {
        if (md_.has_objective) return;
        if (md_.objname.empty()) in_.fail("mps.no_objective", "the ROWS section has no N (objective) row");
        in_.fail("mps.no_objective",
                 concat("OBJNAME names ", in_.quoted(md_.objname), " but ROWS has no N row of that name"));
    }

private:
    mps_fields& in_;
    mps_model& md_;
};

// ---- COLUMNS ------------------------------------------------------------------
class mps_columns_section {
public:
    mps_columns_section(mps_fields& in, mps_model& md) : in_(in), md_(md) {}

    /// At the COLUMNS header: the rows are known, per-row data gets its size.
    void begin() {
        const std::size_t m = md_.row_type.size();
        last_col_.assign(m + 1, -1);
        md_.rhs.assign(m, 0.0);
        md_.range.assign(m, 0.0);
        md_.has_rhs.assign(m, false);
        md_.has_range.assign(m, false);
    }

    void line(std::string_view line) {
        static constexpr const char* expected = "column name and one or two (row, value) pairs";
        std::string_view col;
        mps_pairs p;
        if (in_.fixed()) {
            if (trim(slice(line, fixed_fields[fixed_marker_field].begin, fixed_fields[fixed_marker_field].end)) ==
                marker_keyword) {
                marker(trim(slice(line, fixed_fields[fixed_marker_field].end, line.size())));
                return;
            }
            in_.fixed_split(line);
            const auto& f = in_.fields();
            if (!f[0].empty() || f[1].empty()) in_.field_count(expected);
            col = f[1];
            p = in_.fixed_pairs(false, expected);
        } else {
            in_.split(line);
            const auto& t = in_.tokens();
            if (t.size() >= 2 && t[1] == marker_keyword) {
                if (t.size() != 3) in_.fail("mps.bad_marker", "a marker line needs a name, 'MARKER' and its type");
                marker(t[2]);
                return;
            }
            if (t.size() % 2 == 0 || t.size() > 5) in_.field_count(expected);
            col = t[0];
            p = in_.free_pairs(1);
        }
        const int j = column(col);
        for (std::size_t k = 0; k < p.count; ++k) entry(j, p.field[2 * k], p.field[2 * k + 1]);
    }

private:
    void marker(std::string_view type) {
        if (type == marker_begin) {
            if (in_integer_block_) in_.fail("mps.bad_marker", "INTORG marker inside an integer block");
            in_integer_block_ = true;
        } else if (type == marker_end) {
            if (!in_integer_block_) in_.fail("mps.bad_marker", "INTEND marker without a preceding INTORG");
            in_integer_block_ = false;
        } else {
            in_.fail("mps.bad_marker", concat("marker type ", in_.quoted(type), " is not 'INTORG' or 'INTEND'"));
        }
    }

    /// The column named `name`, created on first sight. Re-entering an
    /// earlier column (a split column) re-marks its rows for entry(), at the
    /// cost of one pass over the entries read so far (split columns are rare).
    int column(std::string_view name) {
        if (const auto it = md_.cols.find(name); it != md_.cols.end()) {
            const int j = it->second;
            if (j != current_col_) {
                for (const lp::triplet& t : md_.entries)
                    if (t.col == j) last_col_[static_cast<std::size_t>(t.row)] = j;
                if (has_cost_[static_cast<std::size_t>(j)]) last_col_[md_.row_type.size()] = j;
                current_col_ = j;
            }
            return j;
        }
        lp::lp_problem& p = md_.problem;
        const int j = p.num_cols();
        current_col_ = j;
        has_cost_.push_back(false);
        md_.cols.emplace(std::string(name), j);
        p.cost.push_back(0.0);
        p.col_lower.push_back(0.0);
        p.col_upper.push_back(lp::inf);
        p.col_kind.push_back(in_integer_block_ ? lp::var_kind::integer : lp::var_kind::continuous);
        p.col_names.emplace_back(name);
        md_.lower_given.push_back(false);
        return j;
    }

    void entry(int j, std::string_view row_name, std::string_view value_text) {
        const double v = in_.number(value_text, "coefficient", true);
        const int i = md_.row(in_, row_name);
        if (i == mps_model::dropped_row) return;
        // last_col_[slot] == j exactly when column j has an entry in that row
        // (slot m = objective): set when an entry is added, restored by column()
        // when a split column is re-entered.
        const std::size_t slot = i == mps_model::objective_row ? md_.row_type.size() : static_cast<std::size_t>(i);
        if (last_col_[slot] == j)
            in_.fail("mps.duplicate_entry",
                     concat("column ", in_.quoted(md_.problem.col_names[static_cast<std::size_t>(j)]),
                            " has a second entry for row ", in_.quoted(row_name)));
        last_col_[slot] = j;
        if (i == mps_model::objective_row) {
            md_.problem.cost[static_cast<std::size_t>(j)] = v;
            has_cost_[static_cast<std::size_t>(j)] = true;
        } else {
            md_.entries.push_back({i, j, v});
        }
    }

    mps_fields& in_;
    mps_model& md_;
    bool in_integer_block_ = false;
    std::vector<int> last_col_;   ///< per row, then the objective: last column with an entry there
    std::vector<bool> has_cost_;  ///< per column: an objective entry was given
    int current_col_ = -1;
};

// ---- RHS ----------------------------------------------------------------------
class mps_rhs_section {
public:
    mps_rhs_section(mps_fields& in, mps_model& md) : in_(in), md_(md) {}

    void line(std::string_view line) {
        for_each_row_value(in_, set_, line, "right-hand side", [&](std::string_view name, double v) {
            const int i = md_.row(in_, name);
            if (i == mps_model::dropped_row) return;
            if (i == mps_model::objective_row) {
                if (md_.has_objective_rhs)
                    in_.fail("mps.duplicate_rhs", concat("second RHS for the objective row ", in_.quoted(name)));
                md_.problem.objective_offset = -v;
                md_.has_objective_rhs = true;
                return;
            }
            const auto r = static_cast<std::size_t>(i);
            if (md_.has_rhs[r]) in_.fail("mps.duplicate_rhs", concat("second RHS for row ", in_.quoted(name)));
            md_.rhs[r] = v;
            md_.has_rhs[r] = true;
        });
    }

private:
    mps_fields& in_;
    mps_model& md_;
    mps_set_filter set_;
};

// ---- RANGES -------------------------------------------------------------------
class mps_ranges_section {
public:
    mps_ranges_section(mps_fields& in, mps_model& md) : in_(in), md_(md) {}

    void line(std::string_view line) {
        for_each_row_value(in_, set_, line, "range", [&](std::string_view name, double v) {
            const int i = md_.row(in_, name);
            if (i < 0) return; // ranges on N rows mean nothing
            const auto r = static_cast<std::size_t>(i);
            if (md_.has_range[r]) in_.fail("mps.duplicate_range", concat("second RANGES value for row ", in_.quoted(name)));
            md_.range[r] = v;
            md_.has_range[r] = true;
        });
    }

private:
    mps_fields& in_;
    mps_model& md_;
    mps_set_filter set_;
};

// ---- BOUNDS -------------------------------------------------------------------
class mps_bounds_section {
public:
    mps_bounds_section(mps_fields& in, mps_model& md) : in_(in), md_(md) {}

    void line(std::string_view line) {
        static constexpr const char* expected = "bound type, [set name], column name and value";
        std::string_view type, set, col, value;
        if (in_.fixed()) {
            in_.fixed_split(line);
            const auto& f = in_.fields();
            if (!f[4].empty() || !f[5].empty() || f[2].empty()) in_.field_count(expected);
            type = f[0];
            set = f[1];
            col = f[2];
            value = f[3];
        } else {
            in_.split(line);
            type = in_.tokens()[0];
        }
        const bool takes_value = type == "UP" || type == "LO" || type == "FX" || type == "LI" || type == "UI";
        const bool no_value = type == "FR" || type == "MI" || type == "PL" || type == "BV";
        if (!takes_value && !no_value)
            in_.fail("mps.bad_bound_type",
                     concat("bound type ", in_.quoted(type), " is not UP, LO, FX, FR, MI, PL, BV, LI or UI"));
        if (!in_.fixed()) {
            const auto& t = in_.tokens();
            const std::size_t n = t.size();
            if (takes_value && n == 4) {
                set = t[1], col = t[2], value = t[3];
            } else if (takes_value && n == 3) {
                col = t[1], value = t[2];
            } else if (no_value && n == 2) {
                col = t[1];
            } else if (no_value && (n == 3 || n == 4)) {
                set = t[1], col = t[2];
                if (n == 4) value = t[3];
            } else {
                in_.field_count(expected);
            }
        }
        if (takes_value && value.empty()) in_.field_count(expected);
        // A value after FR/MI/PL/BV is tolerated but must be a number; it is ignored.
        const double v = value.empty() ? 0.0 : in_.number(value, "bound", false);
        if (!set_.accepts(set)) return;
        const auto it = md_.cols.find(col);
        if (it == md_.cols.end())
            in_.fail("mps.unknown_column", concat("column ", in_.quoted(col), " is not in the COLUMNS section"));
        const auto j = static_cast<std::size_t>(it->second);
        apply(type, col, value, v, j);
    }

private:
    /// Sets the bounds (and integrality) of column j for bound `type` with value v.
    void apply(std::string_view type, std::string_view col, std::string_view value, double v, std::size_t j) {
        double& lower = md_.problem.col_lower[j];
        double& upper = md_.problem.col_upper[j];
        auto infinite_bound = [&] {
            in_.fail("mps.bad_bound", concat(type, " bound ", in_.quoted(value), " on column ", in_.quoted(col),
                                             " is not a valid value for this bound type"));
        };
        if (type == "UP" || type == "UI") {
            if (v == -lp::inf) infinite_bound();
            upper = v;
            if (!md_.lower_given[j] && v < 0) lower = -lp::inf;
        } else if (type == "LO" || type == "LI") {
            if (v == lp::inf) infinite_bound();
            lower = v;
            md_.lower_given[j] = true;
        } else if (type == "FX") {
            if (!std::isfinite(v)) infinite_bound();
            lower = upper = v;
            md_.lower_given[j] = true;
        } else if (type == "FR") {
            lower = -lp::inf;
            upper = lp::inf;
            md_.lower_given[j] = true;
        } else if (type == "MI") {
            lower = -lp::inf;
            md_.lower_given[j] = true;
        } else if (type == "PL") {
            upper = lp::inf;
        } else { // BV
            lower = 0.0;
            upper = 1.0;
            md_.lower_given[j] = true;
        }
        if (type == "BV" || type == "LI" || type == "UI") md_.problem.col_kind[j] = lp::var_kind::integer;
    }

    mps_fields& in_;
    mps_model& md_;
    mps_set_filter set_;
};

} // namespace scanplan::io::detail
