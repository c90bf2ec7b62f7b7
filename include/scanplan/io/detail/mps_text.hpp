// Text helpers of the MPS reader and writer: blank-separated fields, fixed-format card
// columns and markers, exact number parsing and printing, unique names, name look-ups.
#pragma once

#include "text_fields.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace scanplan::io::detail {

/// Joins text pieces into one string. (Used instead of "text" + temporary,
/// on which GCC 12 gives a false -Wrestrict warning.)
template <class... Parts>
std::string concat(const Parts&... parts) {
    std::string s;
    ((s += parts), ...);
    return s;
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

} // namespace scanplan::io::detail
