// Plain double-precision points, rings and polygons: the CGAL-free vocabulary
// in which the geometry layer reports its results to the planning layer.
#pragma once

#include <cmath>
#include <vector>

namespace scanplan::geometry {

struct point {
    double x = 0;
    double y = 0;
    friend bool operator==(const point&, const point&) = default;
};

inline point operator+(point a, point b) { return {a.x + b.x, a.y + b.y}; }
inline point operator-(point a, point b) { return {a.x - b.x, a.y - b.y}; }
inline point operator*(double s, point a) { return {s * a.x, s * a.y}; }
inline double dot(point a, point b) { return a.x * b.x + a.y * b.y; }
inline double cross(point a, point b) { return a.x * b.y - a.y * b.x; }
inline double norm(point a) { return std::hypot(a.x, a.y); }
inline double distance(point a, point b) { return norm(a - b); }

/// A closed ring without the repeated closing vertex.
using ring = std::vector<point>;

/// Outer ring counter-clockwise, holes clockwise.
struct polygon {
    ring outer;
    std::vector<ring> holes;
};

/// Signed area of a ring (positive when counter-clockwise).
inline double signed_area(const ring& r) {
    double a = 0;
    for (std::size_t i = 0, n = r.size(); i < n; ++i) a += cross(r[i], r[(i + 1) % n]);
    return a / 2;
}

inline double area(const polygon& p) {
    double a = std::abs(signed_area(p.outer));
    for (const auto& h : p.holes) a -= std::abs(signed_area(h));
    return a;
}

/// Squared distance from c to the segment a-b.
inline double squared_distance(point c, point a, point b) {
    const point d = b - a;
    const double l2 = dot(d, d);
    double t = l2 > 0 ? dot(c - a, d) / l2 : 0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    const point e = c - (a + t * d);
    return dot(e, e);
}

} // namespace scanplan::geometry
