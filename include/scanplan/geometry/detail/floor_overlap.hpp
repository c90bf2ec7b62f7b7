// Exact floor overlap A_pq = area(V(p) ∩ V(q)): Green's theorem over the
// boundary of the intersection of two range-limited, star-shaped visibility regions.
#pragma once

#include "../point.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace scanplan::geometry::detail {

/// V(p) = vis(p) ∩ {d_min <= |x - p| <= d_max} for a ring vis(p) that is
/// star-shaped around p (counter-clockwise), as its oriented boundary pieces
/// (V(p) on their left): the parts of vis(p)'s edges inside the annulus, the
/// arcs of |x - p| = d_max inside vis(p) (counter-clockwise) and of
/// |x - p| = d_min inside vis(p) (clockwise). Coordinates relative to p.
struct floor_region {
    struct segment {
        point a, b;
    };
    struct arc {
        double radius = 0, theta = 0, span = 0; ///< from angle theta counter-clockwise by span (<= pi / 4)
        double sign = 1;                        ///< +1: counter-clockwise (outer circle), -1: clockwise (the hole)
        point mid;                              ///< midpoint of the arc
        double reach = 0;                       ///< every point of the arc is within this distance of mid
    };
    point centre;
    double dmin = 0, dmax = 0;
    std::vector<point> vertex;  ///< vis(p) relative to p
    std::vector<double> inv_length; ///< per edge (vertex i to i + 1): 1 / its length (0: degenerate)
    std::vector<double> angle;  ///< vertex angles around p from `angle0`, made non-decreasing, in [0, 2 pi]
    double angle0 = 0;
    std::vector<segment> segments;
    std::vector<arc> arcs;
    point lo{0, 0}, hi{0, 0};   ///< bounding box of V(p), relative to p
    double area = 0;            ///< area(V(p))
    bool empty() const { return segments.empty() && arcs.empty(); }
};

namespace floor_overlap_impl {

constexpr double two_pi = 2 * std::numbers::pi;

inline double wrap(double a) { // into [0, 2 pi)
    a = std::fmod(a, two_pi);
    if (a < 0) a += two_pi;
    return a >= two_pi ? 0.0 : a;
}

inline point polar(double r, double t) { return {r * std::cos(t), r * std::sin(t)}; }

/// Roots t of |a + t e|^2 = r^2 (none, or t0 <= t1); returns false when the line misses the circle.
inline bool line_circle(point a, point e, double r, double& t0, double& t1) {
    const double ee = dot(e, e);
    if (!(ee > 0)) return false;
    const double b = dot(a, e) / ee, c = (dot(a, a) - r * r) / ee;
    const double disc = b * b - c;
    if (disc < 0) return false;
    const double s = std::sqrt(disc);
    // Stable: the root of larger magnitude first, the other from the product c.
    const double big = b > 0 ? -b - s : -b + s;
    if (big == 0) {
        t0 = t1 = 0;
        return true;
    }
    const double other = c / big;
    t0 = std::min(big, other), t1 = std::max(big, other);
    return true;
}

/// Green's-theorem integral 1/2 ∮ (x dy - y dx) of a segment.
inline double segment_integral(point a, point b) { return 0.5 * cross(a, b); }

/// ... of the arc of the circle (centre c, radius r) from angle t0 to t1 (counter-clockwise when t1 > t0).
inline double arc_integral(point c, double r, double t0, double t1) {
    return 0.5 * (r * r * (t1 - t0) + r * (c.x * (std::sin(t1) - std::sin(t0)) - c.y * (std::cos(t1) - std::cos(t0))));
}

inline void add_arcs(floor_region& g, double r, double sign, double from, double to) {
    // from, to: angles; the arc runs counter-clockwise from `from` to `to` by less than pi.
    double span = wrap(to - from);
    if (!(span > 0) || span > std::numbers::pi + 1e-9) return;
    const int pieces = static_cast<int>(std::ceil(span / (std::numbers::pi / 4)));
    const double step = span / pieces;
    for (int k = 0; k < pieces; ++k) {
        floor_region::arc a;
        a.radius = r, a.theta = from + k * step, a.span = step, a.sign = sign;
        a.mid = polar(r, a.theta + step / 2);
        a.reach = 2 * r * std::sin(step / 4) * (1 + 1e-12);
        g.arcs.push_back(a);
    }
}

} // namespace floor_overlap_impl

/// The boundary pieces of V(p) for the star-shaped ring `vis` around p.
inline floor_region make_floor_region(point p, const ring& vis, double dmin, double dmax) {
    using namespace floor_overlap_impl;
    floor_region g;
    g.centre = p, g.dmin = dmin, g.dmax = dmax;
    const std::size_t n = vis.size();
    if (n < 3 || !(dmax > 0)) return g;
    g.vertex.reserve(n);
    for (const point& v : vis) g.vertex.push_back(v - p);
    // p on the ring (a standpoint on a wall): start right after it.
    const auto at_p = std::find(g.vertex.begin(), g.vertex.end(), point{0, 0});
    if (at_p != g.vertex.end()) std::rotate(g.vertex.begin(), at_p + 1, g.vertex.end());
    if (g.vertex[0] == point{0, 0}) return g;
    g.angle0 = std::atan2(g.vertex[0].y, g.vertex[0].x);
    g.angle.resize(n);
    // Cumulative turn of the ray from p round the ring (negative turns, rounding
    // at radial edges, count as 0; p on the ring: the jump over p's exterior side).
    g.angle[0] = 0;
    std::size_t prev = 0;
    bool over_p = false;
    for (std::size_t i = 1; i < n; ++i) {
        const point a = g.vertex[prev], b = g.vertex[i];
        if (b == point{0, 0}) {
            g.angle[i] = g.angle[i - 1], over_p = true;
            continue;
        }
        const double turn = over_p ? wrap(std::atan2(b.y, b.x) - std::atan2(a.y, a.x))
                                   : std::max(0.0, std::atan2(cross(a, b), dot(a, b)));
        g.angle[i] = std::min(two_pi, g.angle[i - 1] + turn);
        prev = i, over_p = false;
    }
    g.inv_length.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        const point e = g.vertex[(i + 1) % n] - g.vertex[i];
        g.inv_length[i] = e == point{0, 0} ? 0.0 : 1 / std::sqrt(dot(e, e));
    }
    const bool hole = dmin > 0;
    for (std::size_t i = 0; i < n; ++i) {
        const point a = g.vertex[i], b = g.vertex[(i + 1) % n], e = b - a;
        if (a == b) continue;
        // Parameters on the edge: inside the outer disk [o0, o1], inside the hole (h0, h1).
        double o0 = 0, o1 = 0, h0 = 1, h1 = 0;
        const bool meets = line_circle(a, e, dmax, o0, o1);
        if (!meets) o0 = 1, o1 = 0;
        if (hole && !line_circle(a, e, dmin, h0, h1)) h0 = 1, h1 = 0;
        auto at = [&](double t) { return a + t * e; };
        // Segment pieces: [max(0, o0), min(1, o1)] minus (h0, h1).
        const double s0 = std::max(0.0, o0), s1 = std::min(1.0, o1);
        auto put = [&](double t0, double t1) {
            if (t0 < t1) g.segments.push_back({t0 == 0 ? a : at(t0), t1 == 1 ? b : at(t1)});
        };
        if (s0 < s1) {
            if (h0 < h1 && h1 > s0 && h0 < s1) {
                put(s0, std::max(s0, h0));
                put(std::min(s1, h1), s1);
            } else {
                put(s0, s1);
            }
        }
        // Arcs: the angular ranges of the edge's parts beyond each circle.
        const double turn = cross(a, b);
        if (!(turn > 0)) continue; // radial (a window seen along its length) or facing away
        auto angle_of = [&](double t) {
            const point x = t <= 0 ? a : (t >= 1 ? b : at(t));
            return std::atan2(x.y, x.x);
        };
        auto beyond = [&](double c0, double c1, double r, double sign) {
            // Parts of [0, 1] outside [c0, c1] (c0 > c1: the whole edge).
            if (c0 > c1 || c1 <= 0 || c0 >= 1) {
                add_arcs(g, r, sign, angle_of(0), angle_of(1));
                return;
            }
            if (c0 > 0) add_arcs(g, r, sign, angle_of(0), angle_of(c0));
            if (c1 < 1) add_arcs(g, r, sign, angle_of(c1), angle_of(1));
        };
        if (meets) beyond(o0, o1, dmax, 1);
        else beyond(1, 0, dmax, 1);
        if (hole) {
            if (h0 < h1) beyond(h0, h1, dmin, -1);
            else beyond(1, 0, dmin, -1);
        }
    }
    // Bounding box and area.
    bool first = true;
    auto grow = [&](point x, double pad) {
        if (first) g.lo = {x.x - pad, x.y - pad}, g.hi = {x.x + pad, x.y + pad}, first = false;
        g.lo.x = std::min(g.lo.x, x.x - pad), g.lo.y = std::min(g.lo.y, x.y - pad);
        g.hi.x = std::max(g.hi.x, x.x + pad), g.hi.y = std::max(g.hi.y, x.y + pad);
    };
    double area = 0;
    for (const auto& s : g.segments) grow(s.a, 0), grow(s.b, 0), area += segment_integral(s.a, s.b);
    for (const auto& c : g.arcs) {
        grow(c.mid, c.reach);
        area += c.sign * arc_integral({0, 0}, c.radius, c.theta, c.theta + c.span);
    }
    g.area = area;
    return g;
}

namespace floor_overlap_impl {

enum class where { out, in, on };

struct verdict {
    where w = where::out;
    point dir;  ///< unit direction of the boundary the point lies on (region on its left)
};

/// Where the point y (relative to g.centre) lies with respect to V(g);
/// within `tol` of the boundary counts as on it.
inline verdict classify(const floor_region& g, point y, double tol) {
    verdict v;
    const double r = std::sqrt(dot(y, y));
    if (r > g.dmax + tol) return v;
    if (g.dmin > 0 && r < g.dmin - tol) return v;
    const std::size_t n = g.vertex.size();
    if (n < 3) return v;
    bool on_vis = false;
    if (r > tol) {
        const double a = wrap(std::atan2(y.y, y.x) - g.angle0);
        std::size_t i = static_cast<std::size_t>(std::upper_bound(g.angle.begin(), g.angle.end(), a) - g.angle.begin());
        i = i == 0 ? 0 : i - 1; // edge i runs from vertex i to vertex i + 1
        // Near the boundary: the closest of the nearby edges.
        double best = tol * tol;
        for (std::size_t k = 0; k < 5; ++k) {
            const std::size_t j = (i + n + k - 2) % n;
            if (g.inv_length[j] == 0) continue;
            const point pa = g.vertex[j], pb = g.vertex[(j + 1) % n];
            if (std::abs(cross(pb - pa, y - pa)) * g.inv_length[j] > tol) continue; // far from the edge's line
            const double d2 = squared_distance(y, pa, pb);
            if (d2 <= best) {
                best = d2, on_vis = true;
                v.dir = g.inv_length[j] * (pb - pa);
            }
        }
        if (!on_vis) {
            const point pa = g.vertex[i], pb = g.vertex[(i + 1) % n];
            if (pa == point{0, 0} || pb == point{0, 0}) return v; // the exterior side of p on the ring
            if (!(cross(pb - pa, y - pa) > 0)) return v;
        }
    }
    if (on_vis) {
        v.w = where::on;
        return v;
    }
    if (std::abs(r - g.dmax) <= tol) {
        v.w = where::on, v.dir = (1.0 / r) * point{-y.y, y.x};
        return v;
    }
    if (g.dmin > 0 && std::abs(r - g.dmin) <= tol) {
        v.w = where::on, v.dir = (-1.0 / r) * point{-y.y, y.x};
        return v;
    }
    v.w = where::in;
    return v;
}

/// Does the boundary sub-piece (points at(w), unit tangents tangent(w) for
/// w in (0, 1)) belong to the boundary of V(a) ∩ V(b), `other` being the
/// other region? Decided at w = 1/2, or at 1/4 or 3/4 when the midpoint lies
/// on the other boundary (a tangency or a vertex touching the piece); a piece
/// on the other boundary at all three points lies along it: with the same
/// orientation it counts once (for `first`), with the opposite never.
template <class At, class Tangent>
bool belongs(const floor_region& other, At&& at, Tangent&& tangent, bool first, double tol) {
    verdict on;
    for (double w : {0.5, 0.25, 0.75}) {
        const verdict v = classify(other, at(w), tol);
        if (v.w == where::in) return true;
        if (v.w == where::out) return false;
        if (w == 0.5) on = v;
    }
    const point t = tangent(0.5);
    return first && dot(t, on.dir) > 0 && std::abs(cross(t, on.dir)) <= 1e-3;
}

/// Edge index range of `g` (relative to its centre) whose angular sectors
/// meet the counter-clockwise window [a0, a0 + span]; calls f(edge) for each.
template <class F>
void edges_in_window(const floor_region& g, double a0, double span, F&& f) {
    const std::size_t n = g.vertex.size();
    if (span >= two_pi - 1e-9) {
        for (std::size_t i = 0; i < n; ++i) f(i);
        return;
    }
    auto index = [&](double a) {
        const double w = wrap(a - g.angle0);
        std::size_t i = static_cast<std::size_t>(std::upper_bound(g.angle.begin(), g.angle.end(), w) - g.angle.begin());
        return i == 0 ? std::size_t{0} : i - 1;
    };
    const std::size_t i0 = index(a0), i1 = index(a0 + span);
    std::size_t count = (i1 + n - i0) % n + 1;
    if (span > std::numbers::pi && count < n / 2) count = n; // the window wrapped round the whole ring
    count = std::min(n, count + 4);
    for (std::size_t k = 0; k < count; ++k) f((i0 + n - 2 + k) % n);
}

/// 1/2 ∮ (x dy - y dx) over the pieces of ∂V(a) that bound V(a) ∩ V(b), in
/// coordinates relative to the point `origin` (a.centre = origin + oa).
inline double half_boundary(const floor_region& a, const floor_region& b, point oa, point ob, bool first, double tol,
                            std::vector<double>& cuts) {
    const point ab = ob - oa; // b's centre relative to a's centre
    const double reach = b.dmax + tol;
    double total = 0;
    // The window of angles around b's centre subtended by a's segment s (relative to a).
    for (const auto& s : a.segments) {
        const point sa = s.a - ab, sb = s.b - ab; // relative to b's centre
        if (std::max(sa.x, sb.x) < b.lo.x - tol || std::min(sa.x, sb.x) > b.hi.x + tol ||
            std::max(sa.y, sb.y) < b.lo.y - tol || std::min(sa.y, sb.y) > b.hi.y + tol)
            continue;
        if (squared_distance({0, 0}, sa, sb) > reach * reach) continue;
        cuts.clear();
        cuts.push_back(0), cuts.push_back(1);
        const point e = sb - sa;
        double t0, t1;
        auto keep = [&](double t) {
            if (t > 0 && t < 1) cuts.push_back(t);
        };
        if (line_circle(sa, e, b.dmax, t0, t1)) keep(t0), keep(t1);
        if (b.dmin > 0 && line_circle(sa, e, b.dmin, t0, t1)) keep(t0), keep(t1);
        auto edge = [&](std::size_t i) {
            const point c = b.vertex[i], d = b.vertex[(i + 1) % b.vertex.size()];
            const point f = d - c;
            const double den = cross(e, f);
            if (den == 0) return;
            const point w = c - sa;
            const double t = cross(w, f) / den, u = cross(w, e) / den;
            const double slack = tol * b.inv_length[i];
            if (u >= -slack && u <= 1 + slack) keep(t);
        };
        const double ca = std::atan2(sa.y, sa.x), cb = std::atan2(sb.y, sb.x);
        const double turn = cross(sa, sb), along = dot(sa, sb);
        const double lens = std::sqrt(dot(e, e));
        if (std::abs(turn) <= tol * lens && along <= 0) {
            edges_in_window(b, ca, 0, edge); // b's centre on the segment: the two directions
            edges_in_window(b, cb, 0, edge);
        } else if (turn >= 0) {
            edges_in_window(b, ca, wrap(cb - ca) > std::numbers::pi ? 0 : wrap(cb - ca), edge);
        } else {
            edges_in_window(b, cb, wrap(ca - cb) > std::numbers::pi ? 0 : wrap(ca - cb), edge);
        }
        std::sort(cuts.begin(), cuts.end());
        const point dir = (1.0 / lens) * e;
        for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
            const double u0 = cuts[k], u1 = cuts[k + 1];
            if (!(u1 > u0)) continue;
            if (!belongs(b, [&](double w) { return sa + (u0 + w * (u1 - u0)) * e; }, [&](double) { return dir; }, first, tol))
                continue;
            total += segment_integral(oa + s.a + u0 * (s.b - s.a), oa + s.a + u1 * (s.b - s.a));
        }
    }
    const double dist = std::sqrt(dot(ab, ab));
    for (const auto& c : a.arcs) {
        if (c.mid.x + c.reach < b.lo.x + ab.x - tol || c.mid.x - c.reach > b.hi.x + ab.x + tol ||
            c.mid.y + c.reach < b.lo.y + ab.y - tol || c.mid.y - c.reach > b.hi.y + ab.y + tol)
            continue;
        const point mb = c.mid - ab;
        if (dot(mb, mb) > (reach + c.reach) * (reach + c.reach)) continue;
        const double r = c.radius;
        cuts.clear();
        cuts.push_back(0), cuts.push_back(c.span);
        auto keep = [&](double theta) {
            const double u = wrap(theta - c.theta);
            if (u > 0 && u < c.span) cuts.push_back(u);
        };
        // Circles of b: circle-circle intersections.
        auto circle = [&](double rb) {
            if (!(dist > 0) || dist > r + rb || dist < std::abs(r - rb)) return;
            const double cosv = std::clamp((r * r + dist * dist - rb * rb) / (2 * r * dist), -1.0, 1.0);
            const double base = std::atan2(ab.y, ab.x), half = std::acos(cosv);
            keep(base + half), keep(base - half);
        };
        circle(b.dmax);
        if (b.dmin > 0) circle(b.dmin);
        // Edges of vis(b) in the angular window of the arc seen from b's centre.
        auto edge = [&](std::size_t i) {
            const point cc = b.vertex[i] + ab, d = b.vertex[(i + 1) % b.vertex.size()] + ab; // relative to a's centre
            double t0, t1;
            if (!line_circle(cc, d - cc, r, t0, t1)) return;
            const double slack = tol * b.inv_length[i];
            for (double t : {t0, t1})
                if (t >= -slack && t <= 1 + slack) {
                    const point x = cc + t * (d - cc);
                    keep(std::atan2(x.y, x.x));
                }
        };
        const point x0 = polar(r, c.theta) - ab, x1 = polar(r, c.theta + c.span) - ab; // ends relative to b
        if (dist < r - tol) {
            // b's centre inside the circle: the angle seen from it grows along the arc.
            const double a0 = std::atan2(x0.y, x0.x), a1 = std::atan2(x1.y, x1.x);
            edges_in_window(b, a0, wrap(a1 - a0), edge);
        } else {
            // Outside or on the circle: relative to the direction towards a's centre, within +-pi/2.
            const point u = (1.0 / dist) * (-1.0 * ab);
            const double base = std::atan2(u.y, u.x);
            double lo = 10, hi = -10;
            auto see = [&](point x) {
                if (norm(x) <= tol) return;
                const double rel = std::atan2(cross(u, x), dot(u, x));
                lo = std::min(lo, rel), hi = std::max(hi, rel);
            };
            see(x0), see(x1);
            const double tangent = std::acos(std::clamp(r / dist, -1.0, 1.0)), towards = std::atan2(ab.y, ab.x);
            const double side = std::asin(std::clamp(r / dist, -1.0, 1.0));
            if (wrap(towards + tangent - c.theta) <= c.span) lo = std::min(lo, -side), hi = std::max(hi, -side),
                                                             lo = std::min(lo, side), hi = std::max(hi, side);
            if (wrap(towards - tangent - c.theta) <= c.span) lo = std::min(lo, -side), hi = std::max(hi, -side),
                                                             lo = std::min(lo, side), hi = std::max(hi, side);
            if (lo > hi) lo = -std::numbers::pi / 2, hi = std::numbers::pi / 2;
            edges_in_window(b, base + lo, hi - lo, edge);
        }
        std::sort(cuts.begin(), cuts.end());
        for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
            const double u0 = cuts[k], u1 = cuts[k + 1];
            if (!(u1 > u0)) continue;
            const auto at = [&](double w) { return polar(r, c.theta + u0 + w * (u1 - u0)) - ab; };
            const auto tangent = [&](double w) {
                const double th = c.theta + u0 + w * (u1 - u0);
                return c.sign * point{-std::sin(th), std::cos(th)};
            };
            if (!belongs(b, at, tangent, first, tol)) continue;
            total += c.sign * arc_integral(oa, r, c.theta + u0, c.theta + u1);
        }
    }
    return total;
}

} // namespace floor_overlap_impl

/// area(V(p) ∩ V(q)), exact up to rounding; boundaries within `tol` metres
/// of each other count as shared (a wall both see is one boundary piece).
inline double floor_overlap(const floor_region& p, const floor_region& q, double tol) {
    if (p.empty() || q.empty()) return 0;
    const point d = q.centre - p.centre;
    if (p.hi.x < q.lo.x + d.x - tol || p.lo.x > q.hi.x + d.x + tol || p.hi.y < q.lo.y + d.y - tol ||
        p.lo.y > q.hi.y + d.y + tol)
        return 0;
    std::vector<double> cuts;
    const double a = floor_overlap_impl::half_boundary(p, q, {0, 0}, d, true, tol, cuts) +
                     floor_overlap_impl::half_boundary(q, p, d, {0, 0}, false, tol, cuts);
    return std::max(0.0, a);
}

} // namespace scanplan::geometry::detail
