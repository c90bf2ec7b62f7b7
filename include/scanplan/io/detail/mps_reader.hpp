// mps_reader: one MPS text in one format (free or fixed) to an lp_problem: the line loop,
// the section headers (NAME, OBJSENSE, OBJNAME, order rules) and dispatch to the sections.
#pragma once

#include "../../lp/lp_problem.hpp"
#include "mps_fields.hpp"
#include "mps_sections.hpp"
#include "mps_text.hpp"

#include <cctype>
#include <cstddef>
#include <string>
#include <string_view>

namespace scanplan::io::detail {

/// Parses one MPS text in one format; use through parse_mps.
class mps_reader {
public:
    mps_reader(std::string_view text, const std::string& file, bool fixed) : text_(text), in_(file, fixed) {}

    lp::lp_problem run() {
        std::size_t pos = 0;
        while (pos < text_.size()) {
            const std::size_t newline = text_.find('\n', pos);
            std::string_view line =
                text_.substr(pos, newline == std::string_view::npos ? std::string_view::npos : newline - pos);
            pos = newline == std::string_view::npos ? text_.size() : newline + 1;
            in_.next_line();
            if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
            if (line.empty() || line.front() == '*' || trim(line).empty()) continue;
            if (!is_blank(line.front())) {
                if (header(line)) return md_.finish();
            } else {
                data_line(line);
            }
        }
        in_.fail("mps.missing_endata", "file ends without an ENDATA line");
    }

private:
    enum class section { none, name, objsense, objname, rows, columns, rhs, ranges, bounds };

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
        if (!sense_word(w, md_.problem.sense))
            in_.fail("mps.bad_objsense", concat(in_.quoted(w), " is not an objective sense (MAX or MIN)"));
    }

    /// A line starting in column 1; returns true at ENDATA.
    bool header(std::string_view line) {
        in_.split(line);
        const std::string_view keyword = in_.tokens().front();
        const std::string_view rest = trim(line.substr(keyword.size()));
        lp::objective_sense ignored{};
        // Some writers put the sense word of an OBJSENSE section in column 1.
        if (section_ == section::objsense && in_.tokens().size() == 1 && sense_word(keyword, ignored)) {
            set_sense(keyword);
            return false;
        }
        if (section_ == section::rows) rows_.end();

        auto once = [&](bool& seen) {
            if (seen) in_.fail("mps.section_order", concat(keyword, " section given twice"));
            seen = true;
        };
        if (keyword == "NAME") {
            if (section_ != section::none) in_.fail("mps.section_order", "NAME must be the first section");
            md_.problem.name = std::string(rest);
            section_ = section::name;
        } else if (keyword == "OBJSENSE") {
            once(seen_objsense_);
            section_ = section::objsense;
            if (!rest.empty()) objsense_fields(rest);
        } else if (keyword == "OBJNAME") {
            if (seen_rows_) in_.fail("mps.section_order", "OBJNAME must come before ROWS");
            once(seen_objname_);
            section_ = section::objname;
            if (!rest.empty()) objname_fields(rest);
        } else if (keyword == "ROWS") {
            once(seen_rows_);
            section_ = section::rows;
        } else if (keyword == "COLUMNS") {
            if (!seen_rows_) in_.fail("mps.missing_section", "COLUMNS section before any ROWS section");
            once(seen_columns_);
            columns_.begin();
            section_ = section::columns;
        } else if (keyword == "RHS" || keyword == "RANGES" || keyword == "BOUNDS") {
            if (!seen_columns_)
                in_.fail("mps.missing_section", concat(keyword, " section before any COLUMNS section"));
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
            if (!seen_rows_) in_.fail("mps.missing_section", "ENDATA without a ROWS section");
            if (!seen_columns_) in_.fail("mps.missing_section", "ENDATA without a COLUMNS section");
            return true;
        } else {
            in_.fail("mps.unknown_section", concat("unknown or unsupported section ", in_.quoted(keyword)));
        }
        return false;
    }

    void data_line(std::string_view line) {
        switch (section_) {
        case section::none: in_.fail("mps.unexpected_data", "data line before the first section");
        case section::name: in_.fail("mps.unexpected_data", "data line in the NAME section");
        case section::objsense: objsense_fields(trim(line)); return;
        case section::objname: objname_fields(trim(line)); return;
        case section::rows: rows_.line(line); return;
        case section::columns: columns_.line(line); return;
        case section::rhs: rhs_.line(line); return;
        case section::ranges: ranges_.line(line); return;
        case section::bounds: bounds_.line(line); return;
        }
    }

    // ---- OBJSENSE and OBJNAME (one field, on the header line or the next) ----
    void objsense_fields(std::string_view text) {
        if (!in_.fixed()) {
            in_.split(text);
            if (in_.tokens().size() != 1) in_.field_count("one objective sense");
        }
        set_sense(text);
    }

    void objname_fields(std::string_view text) {
        if (!in_.fixed()) {
            in_.split(text);
            if (in_.tokens().size() != 1) in_.field_count("one row name");
        }
        md_.objname = std::string(text);
    }

    std::string_view text_;
    mps_fields in_;
    mps_model md_;
    mps_rows_section rows_{in_, md_};
    mps_columns_section columns_{in_, md_};
    mps_rhs_section rhs_{in_, md_};
    mps_ranges_section ranges_{in_, md_};
    mps_bounds_section bounds_{in_, md_};
    section section_ = section::none;
    bool seen_objsense_ = false, seen_objname_ = false, seen_rows_ = false, seen_columns_ = false;
    bool seen_rhs_ = false, seen_ranges_ = false, seen_bounds_ = false;
};

} // namespace scanplan::io::detail
