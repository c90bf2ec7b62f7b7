// The field level of the MPS reader: a data line split in free format (blank-separated)
// or fixed format (card columns), (row, value) pairs, numbers, and errors naming the line.
#pragma once

#include "../../core/error.hpp"
#include "mps_text.hpp"
#include "text_source.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace scanplan::io::detail {

/// Up to two (name, value) pairs of a COLUMNS, RHS or RANGES line.
struct mps_pairs {
    std::array<std::string_view, 4> field{};
    std::size_t count = 0;
};

/// Splits the data lines of one MPS text in one format (free or fixed) and
/// reports errors as parse_error at the current line.
class mps_fields {
public:
    mps_fields(const std::string& file, bool fixed) : file_(file), fixed_(fixed) {}

    bool fixed() const { return fixed_; }
    std::size_t line_no() const { return line_no_; }
    void next_line() { ++line_no_; }

    [[noreturn]] void fail(const std::string& id, const std::string& reason) const {
        throw parse_error(id, file_, line_no_, reason);
    }

    void field_count(const char* expected) const {
        fail("mps.bad_field_count", concat("wrong number of fields, expected ", expected));
    }

    static std::string quoted(std::string_view s) { return quoted_for_message(s); }

    double number(std::string_view text, const char* what, bool finite) const {
        double v = 0;
        if (!parse_number(text, v)) fail("mps.bad_number", concat(quoted(text), " is not a number (", what, ")"));
        if (finite && !std::isfinite(v)) fail("mps.bad_number", concat(what, " ", quoted(text), " must be finite"));
        return v;
    }

    // ---- free format ------------------------------------------------------
    /// Splits `line` at blanks into tokens().
    void split(std::string_view line) { split_fields(line, tokens_); }
    const std::vector<std::string_view>& tokens() const { return tokens_; }

    /// Pairs from tokens()[first...] (a trailing odd token is left out).
    mps_pairs free_pairs(std::size_t first) const {
        mps_pairs p;
        for (std::size_t k = first; k + 1 < tokens_.size(); k += 2) {
            p.field[p.count * 2] = tokens_[k];
            p.field[p.count * 2 + 1] = tokens_[k + 1];
            ++p.count;
        }
        return p;
    }

    // ---- fixed format -----------------------------------------------------
    /// Splits a fixed-format data line into fields(), rejecting text between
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
    const std::array<std::string_view, fixed_field_count>& fields() const { return fields_; }

    /// Pairs from fixed fields 2..5 (0-based); a pair is both empty or both set.
    mps_pairs fixed_pairs(bool required, const char* expected) const {
        mps_pairs p;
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

    // ---- either -----------------------------------------------------------
    /// The set name and pairs of an RHS or RANGES line.
    mps_pairs set_pairs(std::string_view line, std::string_view& set) {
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

private:
    const std::string& file_;
    bool fixed_;
    std::size_t line_no_ = 0;
    std::vector<std::string_view> tokens_;
    std::array<std::string_view, fixed_field_count> fields_{};
};

} // namespace scanplan::io::detail
