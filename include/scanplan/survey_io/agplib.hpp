// read_agplib: the AGPLIB art-gallery polygon format (.pol: vertex counts and
// rational "p/q" coordinates) as a plain double polygon with holes (no CGAL).
#pragma once

#include "../core/error.hpp"
#include "../geometry/point.hpp"
#include "../io/detail/text_source.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace scanplan::io {

/// An AGPLIB polygon. `polygon.outer` is counter-clockwise and every hole
/// clockwise (rings are reversed when the file lists them the other way;
/// `reversed_rings` counts them).
struct agp_polygon {
    geometry::polygon polygon;
    /// Coordinates p/q whose value is not exactly a double (rounded to nearest).
    int inexact_coordinates = 0;
    int reversed_rings = 0;
};

/// Largest vertex count of one ring (guards against absurd preallocation).
inline constexpr long long max_agplib_ring = 10'000'000;

namespace detail::agplib {

struct token {
    std::string_view text;
    std::size_t line;
};

inline std::vector<token> tokenize(std::string_view s) {
    std::vector<token> out;
    std::size_t line = 1, k = 0;
    while (k < s.size()) {
        const char c = s[k];
        if (c == '\n') {
            ++line, ++k;
        } else if (c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v') {
            ++k;
        } else {
            const std::size_t b = k;
            while (k < s.size() && !(s[k] == ' ' || s[k] == '\t' || s[k] == '\r' || s[k] == '\n' || s[k] == '\f' ||
                                     s[k] == '\v'))
                ++k;
            out.push_back({s.substr(b, k - b), line});
        }
    }
    return out;
}

/// Optional sign, then decimal digits; the value as a double (rounded when
/// more than 2^53) and whether it is exact.
inline bool parse_integer(std::string_view s, double& value, bool& exact) {
    bool neg = false;
    if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
        neg = s[0] == '-';
        s.remove_prefix(1);
    }
    if (s.empty()) return false;
    std::uint64_t v = 0;
    bool big = false;
    double d = 0;
    for (char c : s) {
        if (c < '0' || c > '9') return false;
        if (!big && v <= (std::numeric_limits<std::uint64_t>::max() - 9) / 10) {
            v = v * 10 + static_cast<std::uint64_t>(c - '0');
        } else {
            if (!big) d = static_cast<double>(v);
            big = true;
            d = d * 10 + (c - '0');
        }
    }
    if (!big) d = static_cast<double>(v);
    exact = !big && v <= (std::uint64_t{1} << 53);
    value = neg ? -d : d;
    return std::isfinite(value);
}

class parser {
public:
    parser(std::string_view text, std::string name) : tokens_(tokenize(text)), name_(std::move(name)) {}

    agp_polygon run() {
        agp_polygon out;
        if (tokens_.empty()) throw parse_error("agplib.empty", name_, 0, "no vertex count: the file is empty");
        out.polygon.outer = ring("outer boundary", out);
        if (pos_ < tokens_.size()) {
            const long long h = count("number of holes", 0);
            for (long long k = 0; k < h; ++k)
                out.polygon.holes.push_back(ring("hole " + std::to_string(k + 1), out, true));
        }
        if (pos_ < tokens_.size())
            throw parse_error("agplib.trailing", name_, tokens_[pos_].line,
                              "unexpected \"" + std::string(tokens_[pos_].text) + "\" after the last ring");
        return out;
    }

private:
    long long count(const std::string& what, long long min) {
        const token& t = next(what);
        double v = 0;
        bool exact = false;
        if (!parse_integer(t.text, v, exact) || !exact || v < static_cast<double>(min) ||
            v > static_cast<double>(max_agplib_ring))
            throw parse_error("agplib.bad_count", name_, t.line,
                              what + ": expected an integer " + std::to_string(min) + ".." +
                                  std::to_string(max_agplib_ring) + ", found \"" + std::string(t.text) + "\"");
        return static_cast<long long>(v);
    }

    const token& next(const std::string& what) {
        if (pos_ >= tokens_.size())
            throw parse_error("agplib.truncated", name_, tokens_.empty() ? 0 : tokens_.back().line,
                              "the file ends where the " + what + " was expected");
        return tokens_[pos_++];
    }

    double coordinate(const std::string& what, agp_polygon& out) {
        const token& t = next(what);
        const std::size_t slash = t.text.find('/');
        const std::string_view ps = t.text.substr(0, slash);
        const std::string_view qs = slash == std::string_view::npos ? std::string_view("1") : t.text.substr(slash + 1);
        double p = 0, q = 0;
        bool pe = false, qe = false;
        if (!parse_integer(ps, p, pe) || !parse_integer(qs, q, qe) || qs[0] == '+' || qs[0] == '-')
            throw parse_error("agplib.bad_rational", name_, t.line,
                              what + ": expected a rational p/q (integers, q > 0), found \"" + std::string(t.text) + "\"");
        if (q == 0)
            throw parse_error("agplib.zero_denominator", name_, t.line, what + ": \"" + std::string(t.text) + "\" divides by zero");
        const double v = p / q;
        if (!std::isfinite(v))
            throw parse_error("agplib.bad_rational", name_, t.line, what + ": \"" + std::string(t.text) + "\" overflows a double");
        // p and q exact: v is exact iff v * q == p without rounding.
        if (!(pe && qe && std::fma(v, q, -p) == 0.0)) ++out.inexact_coordinates;
        return v;
    }

    geometry::ring ring(const std::string& what, agp_polygon& out, bool hole = false) {
        const std::size_t first_line = pos_ < tokens_.size() ? tokens_[pos_].line : 0;
        const long long n = count("vertex count of the " + what, 3);
        geometry::ring r;
        r.reserve(static_cast<std::size_t>(std::min<long long>(n, 1 << 16)));
        for (long long k = 0; k < n; ++k) {
            const std::string v = what + ", vertex " + std::to_string(k + 1);
            const double x = coordinate(v + " x", out);
            const double y = coordinate(v + " y", out);
            const geometry::point p{x, y};
            if (!r.empty() && r.back() == p)
                throw parse_error("agplib.repeated_vertex", name_, tokens_[pos_ - 1].line,
                                  v + " repeats the previous vertex");
            r.push_back(p);
        }
        if (r.front() == r.back())
            throw parse_error("agplib.repeated_vertex", name_, tokens_[pos_ - 1].line,
                              what + ": the last vertex repeats the first (rings are implicitly closed)");
        const double a = geometry::signed_area(r);
        if (!(a != 0))
            throw parse_error("agplib.degenerate", name_, first_line, what + " has zero area");
        if ((a < 0) != hole) {
            std::reverse(r.begin(), r.end());
            ++out.reversed_rings;
        }
        return r;
    }

    std::vector<token> tokens_;
    std::size_t pos_ = 0;
    std::string name_;
};

} // namespace detail::agplib

/// Parses AGPLIB .pol text: the vertex count n of the outer boundary, then
/// its n vertices as "x y" pairs of rationals "p/q" (a plain integer means
/// p/1); optionally the number of holes h, then each hole the same way
/// (count, vertices). Tokens are separated by any white space, lines do not
/// matter. Errors (parse_error, with the line): "agplib.empty",
/// "agplib.bad_count", "agplib.truncated", "agplib.bad_rational",
/// "agplib.zero_denominator", "agplib.repeated_vertex", "agplib.degenerate",
/// "agplib.trailing". Simplicity of the rings is not checked here (the
/// geometry layer does that when it builds P).
inline agp_polygon parse_agplib(std::string_view text, const std::string& name_for_messages = "<string>") {
    return detail::agplib::parser(text, name_for_messages).run();
}

/// Reads an AGPLIB .pol file (gzip-compressed files are decompressed on the fly).
inline agp_polygon read_agplib(const std::string& path) {
    const std::string text = detail::read_text_file(path);
    return parse_agplib(text, path);
}

} // namespace scanplan::io
