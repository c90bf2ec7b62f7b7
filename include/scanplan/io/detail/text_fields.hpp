// The text toolkit of every io/ reader: blanks, trimming, blank-separated fields and
// ASCII case, one definition for MPS, TSPLIB and solution files alike.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace scanplan::io::detail {

/// A blank within a line: space, tab, and the carriage return, form feed
/// and vertical tab that editors and other platforms leave behind.
constexpr bool is_blank(char c) noexcept { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

constexpr std::string_view trim(std::string_view s) noexcept {
    while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
    while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
    return s;
}

/// Blank-separated fields of `s`, replacing the contents of `out` (views into `s`).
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

/// Blank-separated fields of `s`, as strings.
inline std::vector<std::string> fields_of(std::string_view s) {
    std::vector<std::string_view> views;
    split_fields(s, views);
    return {views.begin(), views.end()};
}

inline std::string upper_case(std::string_view s) {
    std::string out(s);
    for (char& c : out)
        if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
    return out;
}

inline std::string lower_case(std::string_view s) {
    std::string out(s);
    for (char& c : out)
        if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    return out;
}

} // namespace scanplan::io::detail
