// Tests of the exact floor overlap A_pq = area(V(p) ∩ V(q)) against known
// answers: lens formulas, hand-computed rooms, CGAL exact Boolean intersection, fine band integration.
#include <scanplan/geometry.hpp>
#include <scanplan/survey_io/scene.hpp>

#include <doctest/doctest.h>

#include "../support/shipped_scenes.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace g = scanplan::geometry;

namespace {

constexpr double pi = std::numbers::pi;

g::ring box(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

/// Area of the intersection of the disks of radii a and b whose centres are d apart (the lens formula).
double lens(double a, double b, double d) {
    if (a <= 0 || b <= 0) return 0;
    if (d >= a + b) return 0;
    if (d <= std::abs(a - b)) return pi * std::min(a, b) * std::min(a, b);
    const double ca = (d * d + a * a - b * b) / (2 * d * a), cb = (d * d + b * b - a * a) / (2 * d * b);
    return a * a * std::acos(ca) + b * b * std::acos(cb) - 0.5 * std::sqrt((-d + a + b) * (d + a - b) * (d - a + b) * (d + a + b));
}

/// Area of the intersection of the annuli [r, R] round two centres d apart (inclusion-exclusion of lenses).
double annuli(double r, double R, double d) { return lens(R, R, d) - lens(R, r, d) - lens(r, R, d) + lens(r, r, d); }

struct scene_views {
    g::scene_region region;
    std::unique_ptr<g::visibility_engine> engine;
    explicit scene_views(const g::scene_description& s) : region(g::build_scene_region(s)) {
        engine = std::make_unique<g::visibility_engine>(region.walls, 1.0);
    }
    g::ring vis(g::point p) const {
        g::ring r;
        std::vector<g::wall_part> parts;
        engine->compute(p, {}, r, parts);
        return r;
    }
    g::detail::floor_region region_of(g::point p, double dmin, double dmax) const {
        return g::detail::make_floor_region(p, vis(p), dmin, dmax);
    }
};

g::scene_description room(const g::ring& outer, const std::vector<g::ring>& columns = {}) {
    g::scene_description s;
    s.boundary = {g::polygon{outer, {}}, true, 0};
    for (const auto& c : columns) s.obstacles.push_back({g::polygon{c, {}}, true, static_cast<int>(s.obstacles.size()) + 1});
    return s;
}

constexpr double tol = 1e-7;

double overlap(const scene_views& v, g::point p, g::point q, double dmin, double dmax) {
    return g::detail::floor_overlap(v.region_of(p, dmin, dmax), v.region_of(q, dmin, dmax), tol);
}

// --- an independent estimate: horizontal bands, exact spans on the centre lines ---

/// x-spans of {x in ring, dmin <= |x - c| <= dmax} on the line y = yc (even-odd
/// crossings of the ring: the floor raster's row rule, a method unlike Green's).
void line_spans(const g::ring& r, g::point c, double dmin, double dmax, double yc, std::vector<double>& out) {
    out.clear();
    const double dy = yc - c.y;
    if (std::abs(dy) > dmax) return;
    std::vector<double> xs;
    for (std::size_t i = 0, n = r.size(); i < n; ++i) {
        const g::point a = r[i], b = r[(i + 1) % n];
        if ((a.y <= yc) != (b.y <= yc)) xs.push_back(a.x + (yc - a.y) * (b.x - a.x) / (b.y - a.y));
    }
    std::sort(xs.begin(), xs.end());
    const double hw = std::sqrt(dmax * dmax - dy * dy);
    const double hole = std::abs(dy) < dmin ? std::sqrt(dmin * dmin - dy * dy) : -1;
    auto put = [&](double s0, double s1) {
        if (s0 < s1) out.push_back(s0), out.push_back(s1);
    };
    for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
        const double s0 = std::max(xs[k], c.x - hw), s1 = std::min(xs[k + 1], c.x + hw);
        if (hole < 0) {
            put(s0, s1);
        } else {
            put(s0, std::min(s1, c.x - hole));
            put(std::max(s0, c.x + hole), s1);
        }
    }
}

double common_length(const std::vector<double>& a, const std::vector<double>& b) {
    double len = 0;
    std::size_t i = 0, j = 0;
    while (i < a.size() && j < b.size()) {
        const double lo = std::max(a[i], b[j]), hi = std::min(a[i + 1], b[j + 1]);
        if (lo < hi) len += hi - lo;
        if (a[i + 1] < b[j + 1]) i += 2;
        else j += 2;
    }
    return len;
}

/// Midpoint rule over bands at most h high, cut at every vertex y, every
/// centre row and the circles' top and bottom rows.
double band_estimate(const g::ring& vp, g::point p, const g::ring& vq, g::point q, double dmin, double dmax, double h) {
    double y0 = std::max(p.y, q.y) - dmax, y1 = std::min(p.y, q.y) + dmax;
    std::vector<double> cuts;
    for (const auto* r : {&vp, &vq})
        for (const auto& v : *r) cuts.push_back(v.y);
    for (const auto c : {p, q})
        for (double s : {-dmax, -dmin, 0.0, dmin, dmax}) cuts.push_back(c.y + s);
    for (double y = y0; y < y1; y += h) cuts.push_back(y);
    cuts.push_back(y1);
    std::sort(cuts.begin(), cuts.end());
    double total = 0;
    std::vector<double> sp, sq;
    double last = y0;
    for (double y : cuts) {
        if (y <= last || y > y1) continue;
        const double yc = 0.5 * (last + y);
        line_spans(vp, p, dmin, dmax, yc, sp);
        line_spans(vq, q, dmin, dmax, yc, sq);
        total += common_length(sp, sq) * (y - last);
        last = y;
    }
    return total;
}

/// The former A_pq: one global set of bands (0.1 m, cut at every vertex y of P
/// and every candidate row), midpoint rule per pair.
struct former_midpoint {
    std::vector<double> cut;
    std::vector<std::vector<std::vector<double>>> spans; // per candidate, per band
    std::vector<long> first;
    former_midpoint(const g::scene_geometry& geo, double band) {
        double miny = geo.region.outer[0].y, maxy = miny;
        std::vector<double> breaks;
        for (const auto& v : geo.region.outer) miny = std::min(miny, v.y), maxy = std::max(maxy, v.y), breaks.push_back(v.y);
        for (const auto& hole : geo.region.holes)
            for (const auto& v : hole) breaks.push_back(v.y);
        for (const auto& c : geo.candidates) breaks.push_back(c.y);
        for (double y = miny; y < maxy; y += band) breaks.push_back(y);
        breaks.push_back(miny), breaks.push_back(maxy);
        std::sort(breaks.begin(), breaks.end());
        for (double y : breaks)
            if (y >= miny && y <= maxy && (cut.empty() || y > cut.back())) cut.push_back(y);
        const auto& par = geo.parameters;
        for (std::size_t k = 0; k < geo.candidates.size(); ++k) {
            const auto c = geo.candidates[k];
            const long b0 = std::max<long>(0, static_cast<long>(std::upper_bound(cut.begin(), cut.end(), c.y - par.max_range) - cut.begin()) - 1);
            const long b1 = std::min<long>(static_cast<long>(cut.size()) - 2,
                                           static_cast<long>(std::lower_bound(cut.begin(), cut.end(), c.y + par.max_range) - cut.begin()));
            first.push_back(b0);
            spans.emplace_back();
            for (long b = b0; b <= b1; ++b) {
                spans.back().emplace_back();
                line_spans(geo.visibility[k], c, par.min_range, par.max_range, 0.5 * (cut[b] + cut[b + 1]), spans.back().back());
            }
        }
    }
    double area(int p, int q) const {
        const long r0 = std::max(first[p], first[q]);
        const long r1 = std::min(first[p] + static_cast<long>(spans[p].size()), first[q] + static_cast<long>(spans[q].size()));
        double total = 0;
        for (long r = r0; r < r1; ++r) total += common_length(spans[p][r - first[p]], spans[q][r - first[q]]) * (cut[r + 1] - cut[r]);
        return total;
    }
};

/// Former midpoint numbers against the exact ones on every pair of a shipped scene.
void compare_with_former(const std::string& name, double bound) {
    const auto geo = scanplan::test::shipped_geometry(name);
    const former_midpoint old(geo, 0.1);
    double worst = 0;
    long flips = 0;
    const double amin = geo.parameters.min_floor_overlap;
    for (const auto& o : geo.overlaps) {
        const double a = old.area(o.p, o.q);
        worst = std::max(worst, std::abs(a - o.floor));
        flips += (a >= amin) != (o.floor >= amin);
    }
    MESSAGE(name << ": " << geo.overlaps.size() << " pairs, max |exact - former midpoint| = " << worst << " m^2, " << flips
                 << " pairs flip against A_min = " << amin << " m^2");
    CHECK(worst <= bound); // the former rule's own error (confirmed by 0.005 m bands on the worst pairs)
}

/// area(a ∩ b) by CGAL's exact Boolean intersection (Epeck), the independent answer.
double exact_intersection_area(const g::exact_polygon& a, const g::exact_polygon& b) {
    std::vector<g::exact_polygon_with_holes> parts;
    CGAL::intersection(a, b, std::back_inserter(parts));
    g::exact_number exact = 0;
    for (const auto& part : parts) {
        exact += part.outer_boundary().area();
        for (auto h = part.holes_begin(); h != part.holes_end(); ++h) exact -= CGAL::abs(h->area());
    }
    return CGAL::to_double(exact);
}

} // namespace

TEST_CASE("floor overlap: two full disks in an empty room (lens formula)") {
    const scene_views v(room(box(0, 0, 1000, 1000)));
    const g::point p{500, 500};
    for (double d : {0.0, 1e-9, 0.5, 7.0, 19.999, 20.0, 33.3, 39.9, 40.0, 41.0}) {
        CAPTURE(d);
        const g::point q{500 + d * 0.6, 500 + d * 0.8};
        const double want = lens(20, 20, d);
        CHECK(overlap(v, p, q, 0, 20) == doctest::Approx(want).epsilon(1e-9).scale(1));
        CHECK(overlap(v, q, p, 0, 20) == doctest::Approx(want).epsilon(1e-9).scale(1));
    }
    const auto rp = v.region_of(p, 0, 20);
    CHECK(rp.area == doctest::Approx(400 * pi).epsilon(1e-12));
}

TEST_CASE("floor overlap: annulus with annulus (d_min > 0)") {
    const scene_views v(room(box(0, 0, 1000, 1000)));
    const g::point p{500, 500};
    for (double d : {0.0, 0.3, 1.0, 2.0, 3.0, 5.5, 17.0, 23.0, 37.0, 39.99, 40.0}) {
        CAPTURE(d);
        const g::point q{500 - d, 500};
        CHECK(overlap(v, p, q, 3, 20) == doctest::Approx(annuli(3, 20, d)).epsilon(1e-9).scale(1));
        const g::point s{500 + d / std::sqrt(2.0), 500 + d / std::sqrt(2.0)};
        CHECK(overlap(v, p, s, 1, 20) == doctest::Approx(annuli(1, 20, d)).epsilon(1e-9).scale(1));
    }
}

TEST_CASE("floor overlap: a wall tangent to one range circle, the midpoint of the other's wall piece on the tangent point") {
    // q's disk touches the wall y = 0 at (100, 0); p's wall piece is symmetric about x = 100.
    const scene_views v(room(box(0, 0, 200, 200)));
    const g::point p{100, 35}, q{100, 60};
    CHECK(overlap(v, p, q, 0, 60) == doctest::Approx(lens(60, 60, 25)).epsilon(1e-9));
    CHECK(overlap(v, q, p, 1, 60) == doctest::Approx(annuli(1, 60, 25)).epsilon(1e-9));
    // Both circles tangent to both walls of a corridor 20 m wide: the full lens.
    const scene_views c(room(box(0, 0, 100, 20)));
    CHECK(overlap(c, {30, 10}, {45, 10}, 0, 10) == doctest::Approx(lens(10, 10, 15)).epsilon(1e-9));
    CHECK(overlap(c, {30, 10}, {45, 10}, 2, 10) == doctest::Approx(annuli(2, 10, 15)).epsilon(1e-9));
}

TEST_CASE("floor overlap: a square room smaller than the range") {
    const scene_views v(room(box(0, 0, 10, 10)));
    CHECK(overlap(v, {2.5, 5}, {7.5, 5}, 0, 60) == doctest::Approx(100).epsilon(1e-12));
    CHECK(overlap(v, {1, 1}, {9, 9}, 0, 60) == doctest::Approx(100).epsilon(1e-12));
    // Holes of 1 m round each: disjoint, and overlapping (their lens counted once).
    CHECK(overlap(v, {2.5, 5}, {7.5, 5}, 1, 60) == doctest::Approx(100 - 2 * pi).epsilon(1e-12));
    CHECK(overlap(v, {4, 5}, {5.5, 5}, 1, 60) == doctest::Approx(100 - (2 * pi - lens(1, 1, 1.5))).epsilon(1e-12));
    CHECK(overlap(v, {4, 5}, {4, 5}, 1, 60) == doctest::Approx(100 - pi).epsilon(1e-12));
    // A standpoint on the wall (a fixed point may lie on the boundary): a half disk of range 3.
    const auto wall = v.region_of({5, 0}, 0, 3);
    CHECK(wall.area == doctest::Approx(4.5 * pi).epsilon(1e-9));
    CHECK(g::detail::floor_overlap(wall, v.region_of({5, 5}, 0, 60), tol) == doctest::Approx(4.5 * pi).epsilon(1e-9));
}

TEST_CASE("floor overlap: p == q is area(V(p)), tangent circles and vertices on the circle") {
    const scene_views v(room(box(0, 0, 20, 20)));
    const g::point c{10, 10};
    const double seg12 = 144 * std::acos(10.0 / 12) - 10 * std::sqrt(144.0 - 100); // circular segment beyond a wall
    struct known {
        double dmin, dmax, area;
    };
    for (const known k : {known{0, 10, 100 * pi}, known{0, 10 * std::sqrt(2.0), 400}, known{0, 12, 144 * pi - 4 * seg12},
                          known{1, 12, 143 * pi - 4 * seg12}, known{2, 10, 96 * pi}, known{0, 30, 400}}) {
        CAPTURE(k.dmax);
        CAPTURE(k.dmin);
        const auto r = v.region_of(c, k.dmin, k.dmax);
        CHECK(r.area == doctest::Approx(k.area).epsilon(1e-10));
        CHECK(g::detail::floor_overlap(r, r, tol) == doctest::Approx(k.area).epsilon(1e-10));
        CHECK(overlap(v, c, c, k.dmin, k.dmax) == doctest::Approx(k.area).epsilon(1e-10));
    }
    // Two standpoints whose range circles touch the same walls, against the fine band estimate.
    const g::point p{10, 10}, q{10, 14};
    const double est = band_estimate(v.vis(p), p, v.vis(q), q, 1, 10, 0.002);
    CHECK(overlap(v, p, q, 1, 10) == doctest::Approx(est).epsilon(1e-5));
}

TEST_CASE("floor overlap: a room with columns against CGAL's exact polygon intersection") {
    const auto s = room({{0, 0}, {30, 0}, {30, 12}, {14, 12}, {14, 20}, {0, 20}}, {box(9, 4, 11, 6), box(20, 5, 23, 7), {{4, 13}, {7, 14}, {5, 16}}});
    const scene_views v(s);
    const std::vector<g::point> at{{5, 4}, {5, 6}, {2, 2}, {15, 4}, {25, 10}, {12, 15}, {3.5, 18}, {28, 1}, {11, 2}, {9, 8}, {17, 6}, {6, 12.5}};
    long checked = 0;
    for (std::size_t i = 0; i < at.size(); ++i)
        for (std::size_t j = i; j < at.size(); ++j) {
            CAPTURE(i);
            CAPTURE(j);
            const g::exact_polygon a = v.engine->compute_exact(g::to_exact(at[i])), b = v.engine->compute_exact(g::to_exact(at[j]));
            const double want = exact_intersection_area(a, b);
            CHECK(overlap(v, at[i], at[j], 0, 1e4) == doctest::Approx(want).epsilon(1e-9).scale(1));
            ++checked;
        }
    CHECK(checked == 78);
}

TEST_CASE("floor overlap: a shipped scene, pipeline A_pq against a fine band estimate and CGAL") {
    const auto geo = scanplan::test::shipped_geometry("mlstruct_302");
    const auto& par = geo.parameters;
    REQUIRE(geo.overlaps.size() > 1000);
    // Every 997th pair with some overlap: the fine band estimate (0.005 m bands).
    long checked = 0;
    double worst = 0;
    for (std::size_t k = 0; k < geo.overlaps.size(); k += 997) {
        const auto& o = geo.overlaps[k];
        const double est = band_estimate(geo.visibility[o.p], geo.candidates[o.p], geo.visibility[o.q], geo.candidates[o.q],
                                         par.min_range, par.max_range, 0.005);
        CAPTURE(o.p);
        CAPTURE(o.q);
        CHECK(o.floor == doctest::Approx(est).epsilon(1e-4).scale(100));
        worst = std::max(worst, std::abs(o.floor - est));
        ++checked;
    }
    CHECK(checked > 100);
    MESSAGE("mlstruct_302: " << checked << " pairs, max |exact - fine bands (0.005 m)| = " << worst << " m^2");
    // With unlimited range the exact polygon intersection (CGAL, Epeck) is the answer.
    g::visibility_engine engine(geo.walls, 1.0);
    for (std::size_t k = 0; k < geo.overlaps.size(); k += 4999) {
        const auto& o = geo.overlaps[k];
        const auto a = engine.compute_exact(g::to_exact(geo.candidates[o.p])), b = engine.compute_exact(g::to_exact(geo.candidates[o.q]));
        const auto rp = g::detail::make_floor_region(geo.candidates[o.p], geo.visibility[o.p], 0, 1e5);
        const auto rq = g::detail::make_floor_region(geo.candidates[o.q], geo.visibility[o.q], 0, 1e5);
        CAPTURE(o.p);
        CAPTURE(o.q);
        CHECK(g::detail::floor_overlap(rp, rq, tol) == doctest::Approx(exact_intersection_area(a, b)).epsilon(1e-9).scale(1));
    }
}

TEST_CASE("floor overlap: the former midpoint numbers stay within 0.5 m^2 (the smaller scenes)") {
    for (std::string name : {"mlstruct_302", "mlstruct_748", "waterloo_a", "waterloo_c", "bavaria_block"}) compare_with_former(name, 0.5);
}

TEST_SUITE("long") {
    TEST_CASE("floor overlap: the former midpoint numbers stay within 1 m^2 (the large scenes)") {
        for (std::string name : {"mlstruct_848", "delft_oldtown"}) compare_with_former(name, 1.0);
    }
}
