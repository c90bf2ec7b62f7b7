// Tests of gallery/art_gallery.hpp: hand-proved guard numbers, range limits,
// the AGPLIB polygons checked by exact union, ray sampling and brute force.
#include <scanplan/gallery.hpp>
#include <scanplan/survey_io/agplib.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <doctest/doctest.h>

#include <cmath>
#include <iterator>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace g = scanplan::geometry;
namespace ag = scanplan::gallery;

namespace {

std::string agp(const std::string& name) { return std::string(SCANPLAN_TEST_DATA) + "/agp/" + name; }

g::ring box(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

/// Area of P not seen by `chosen`, by our own exact union (Polygon_set_2).
double unseen_area(const g::polygon& P, const std::vector<std::vector<g::exact_polygon_with_holes>>& vis,
                   const std::vector<int>& chosen) {
    g::exact_polygon_set rest(g::to_exact(P)), seen;
    for (int k : chosen)
        for (const auto& r : vis[k]) seen.join(r);
    rest.difference(seen);
    std::vector<g::exact_polygon_with_holes> parts;
    rest.polygons_with_holes(std::back_inserter(parts));
    g::exact_number a = 0;
    for (const auto& p : parts) {
        a += p.outer_boundary().area();
        for (auto h = p.holes_begin(); h != p.holes_end(); ++h) a += h->area();
    }
    return CGAL::to_double(a);
}

/// Independent of the visibility polygons: does guard q see point p in P?
/// Exact predicates on the segment qp against every edge. Returns -1 when a
/// vertex lies inside the open segment (undecided by this simple test).
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
int segment_sees(const std::vector<std::pair<K::Point_2, K::Point_2>>& edges, K::Point_2 q, K::Point_2 p) {
    for (const auto& [a, b] : edges) {
        if (a != q && CGAL::collinear(q, a, p) && CGAL::collinear_are_strictly_ordered_along_line(q, a, p)) return -1;
        const auto o1 = CGAL::orientation(q, p, a), o2 = CGAL::orientation(q, p, b);
        const auto o3 = CGAL::orientation(a, b, q), o4 = CGAL::orientation(a, b, p);
        if (o1 != CGAL::COLLINEAR && o2 != CGAL::COLLINEAR && o1 != o2 && o3 != CGAL::COLLINEAR &&
            o4 != CGAL::COLLINEAR && o3 != o4)
            return 0;
    }
    return 1;
}

/// Random points strictly inside P: how many no chosen guard sees (by segment_sees).
int unseen_samples(const g::polygon& P, const std::vector<g::point>& guards, int samples, unsigned seed = 7) {
    std::vector<std::pair<K::Point_2, K::Point_2>> edges;
    auto add = [&](const g::ring& r) {
        for (std::size_t k = 0; k < r.size(); ++k) {
            const auto a = r[k], b = r[(k + 1) % r.size()];
            edges.emplace_back(K::Point_2(a.x, a.y), K::Point_2(b.x, b.y));
        }
    };
    add(P.outer);
    for (const auto& h : P.holes) add(h);
    double minx = P.outer[0].x, maxx = minx, miny = P.outer[0].y, maxy = miny;
    for (const auto& q : P.outer) {
        minx = std::min(minx, q.x), maxx = std::max(maxx, q.x);
        miny = std::min(miny, q.y), maxy = std::max(maxy, q.y);
    }
    const auto EP = g::to_exact(P);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> ux(minx, maxx), uy(miny, maxy);
    int unseen = 0;
    for (int s = 0; s < samples;) {
        const g::point p{ux(rng), uy(rng)};
        if (g::detail::locate(p, EP) != CGAL::ON_BOUNDED_SIDE) continue;
        ++s;
        bool seen = false;
        for (const auto& q : guards)
            if (segment_sees(edges, {q.x, q.y}, {p.x, p.y}) != 0) seen = true; // undecided counts as seen
        if (!seen) ++unseen;
    }
    return unseen;
}

/// A comb: base [0, 2k+1] x [0, 1], teeth [2i+1, 2i+2] x [1, H], counter-clockwise.
g::polygon comb(int k, double H) {
    g::polygon P;
    P.outer = {{0, 0}, {2.0 * k + 1, 0}, {2.0 * k + 1, 1}};
    for (int i = k - 1; i >= 0; --i) {
        const double l = 2.0 * i + 1, r = l + 1;
        P.outer.insert(P.outer.end(), {{r, 1}, {r, H}, {l, H}, {l, 1}});
    }
    P.outer.push_back({0, 1});
    return P;
}

/// The result is optimal, its guards see P by our own exact union and by
/// sampling, and dropping any guard leaves part of P unseen.
void check_verified(const g::polygon& P, const ag::art_gallery_result& r, const ag::art_gallery_options& opt,
                    int samples = 2000) {
    REQUIRE(r.status == scanplan::termination::optimal);
    const auto vis = ag::art_gallery_visibility(P, r.candidates, opt);
    CHECK(unseen_area(P, vis, r.guards) == 0.0);
    std::vector<g::point> pts;
    for (int k : r.guards) pts.push_back(r.candidates[k]);
    if (!std::isfinite(opt.max_range)) CHECK(unseen_samples(P, pts, samples) == 0);
    for (std::size_t drop = 0; drop < r.guards.size(); ++drop) {
        std::vector<int> fewer = r.guards;
        fewer.erase(fewer.begin() + static_cast<long>(drop));
        CHECK(unseen_area(P, vis, fewer) > 0.0);
    }
    CHECK(r.bound == doctest::Approx(static_cast<double>(r.guards.size())));
}

} // namespace

TEST_CASE("a convex polygon needs one guard") {
    g::polygon P;
    P.outer = {{0, 0}, {4, 0}, {5, 3}, {2, 5}, {-1, 3}};
    ag::art_gallery_options opt;
    const auto r = ag::solve_art_gallery(P, opt);
    CHECK(r.guards.size() == 1);
    check_verified(P, r, opt);
    // Grid candidates only (no vertices): still one.
    opt.vertex_candidates = false;
    opt.grid_spacing = 1;
    const auto s = ag::solve_art_gallery(P, opt);
    CHECK(s.candidates.size() > 5);
    CHECK(s.guards.size() == 1);
    check_verified(P, s, opt);
}

TEST_CASE("a comb with k teeth needs k guards") {
    // Lower bound by hand (H = 10): a point sees the top midpoint (2i+1.5, 10)
    // of tooth i only from inside tooth i or from the cone through its
    // opening, which meets the base within x in [2i+0.94, 2i+2.06]; these
    // sets are disjoint for different teeth, so the k midpoints need k
    // guards. Upper bound: vertex (2i+1, 1) sees the convex tooth i and the
    // convex base. Hence exactly k.
    for (int k : {1, 3, 5}) {
        const g::polygon P = comb(k, 10);
        ag::art_gallery_options opt;
        const auto r = ag::solve_art_gallery(P, opt);
        CHECK(r.guards.size() == static_cast<std::size_t>(k));
        check_verified(P, r, opt);
    }
}

TEST_CASE("a square with a square hole needs two guards") {
    // One point never suffices: the hole's shadow from any point of P has area.
    // Two suffice: from (0,0) the shadow lies in {x>2 or y>2} beyond the hole,
    // from (3,3) in {x<1 or y<1}; the two shadows are disjoint.
    g::polygon P;
    P.outer = box(0, 0, 3, 3);
    P.holes = {box(1, 1, 2, 2)};
    ag::art_gallery_options opt;
    const auto r = ag::solve_art_gallery(P, opt);
    CHECK(r.candidates.size() == 8);
    CHECK(r.guards.size() == 2);
    check_verified(P, r, opt);
    const auto vis = ag::art_gallery_visibility(P, r.candidates, opt);
    CHECK(unseen_area(P, vis, {0, 2}) == 0.0); // (0,0) and (3,3)
    CHECK(unseen_area(P, vis, {0, 1}) > 0.0);  // (0,0) and (3,0): the region beyond the hole's top left
    // The same polygon through the AGPLIB reader (hole listed counter-clockwise: reversed).
    const auto a = scanplan::io::parse_agplib("4 0/1 0/1 3/1 0/1 3/1 3/1 0/1 3/1\n1\n4 1 1 2 1 2 2 1 2\n");
    CHECK(a.reversed_rings == 1);
    CHECK(ag::solve_art_gallery(a.polygon).guards.size() == 2);
}

TEST_CASE("scanner range limits the guards' regions") {
    g::polygon P;
    P.outer = box(0, 0, 4, 4);
    ag::art_gallery_options opt;
    // Range 6 > diagonal 5.66 (the inscribed 64-gon reaches 6 cos(pi/64) = 5.993): one corner.
    opt.max_range = 6;
    const auto one = ag::solve_art_gallery(P, opt);
    CHECK(one.guards.size() == 1);
    check_verified(P, one, opt);
    // Range 3: each corner is 4 from the two adjacent corners and 5.66 from the
    // opposite one, so every corner must be a guard; the four together reach
    // the centre (2.83 < 3 cos(pi/64)). Exactly 4.
    opt.max_range = 3;
    const auto four = ag::solve_art_gallery(P, opt);
    CHECK(four.guards.size() == 4);
    check_verified(P, four, opt);
    // One candidate in the middle with range 1 cannot see P: infeasible, and
    // the unseen area is 100 minus the 64-gon's area 32 sin(2 pi / 64).
    g::polygon Q;
    Q.outer = box(0, 0, 10, 10);
    ag::art_gallery_options mid;
    mid.vertex_candidates = false;
    mid.extra_candidates = {{5, 5}};
    mid.max_range = 1;
    const auto none = ag::solve_art_gallery(Q, mid);
    CHECK(none.status == scanplan::termination::infeasible);
    CHECK(none.guards.empty());
    const double r = 1 - 1e-12;
    CHECK(none.uncovered_area == doctest::Approx(100 - 32 * std::sin(2 * std::numbers::pi / 64) * r * r).epsilon(1e-12));
}

TEST_CASE("bad polygons are refused with ids") {
    g::polygon bow;
    bow.outer = {{0, 0}, {2, 2}, {2, 0}, {0, 2}};
    try {
        (void)ag::solve_art_gallery(bow);
        FAIL("no exception");
    } catch (const scanplan::invalid_argument& e) {
        CHECK(e.id() == "scanplan.invalid_argument.gallery.bad_polygon");
    }
    g::polygon P;
    P.outer = box(0, 0, 1, 1);
    ag::art_gallery_options opt;
    opt.max_range = 0;
    CHECK_THROWS_AS((void)ag::solve_art_gallery(P, opt), scanplan::invalid_argument);
}

TEST_CASE("AGPLIB rand-20-1: vertex guards equal brute force") {
    const auto a = scanplan::io::read_agplib(agp("agplib_rand-20-1.pol"));
    const g::polygon& P = a.polygon;
    REQUIRE(P.outer.size() == 20);
    ag::art_gallery_options opt;
    const auto r = ag::solve_art_gallery(P, opt);
    check_verified(P, r, opt, 5000);
    // Brute force over vertex subsets by size, with our own exact union.
    const auto vis = ag::art_gallery_visibility(P, r.candidates, opt);
    const int n = static_cast<int>(r.candidates.size());
    int best = -1;
    for (int size = 1; size <= n && best < 0; ++size) {
        std::vector<int> pick(static_cast<std::size_t>(size));
        for (int k = 0; k < size; ++k) pick[k] = k;
        for (;;) {
            if (unseen_area(P, vis, pick) == 0.0) {
                best = size;
                break;
            }
            int k = size - 1;
            while (k >= 0 && pick[k] == n - size + k) --k;
            if (k < 0) break;
            ++pick[k];
            for (int m = k + 1; m < size; ++m) pick[m] = pick[m - 1] + 1;
        }
    }
    CHECK(best == 3);
    CHECK(r.guards.size() == static_cast<std::size_t>(best));
    // Without the greedy start the model starts from one witness: more lazy
    // iterations, the same optimum.
    opt.greedy_start = false;
    const auto lazy = ag::solve_art_gallery(P, opt);
    CHECK(lazy.greedy_guards == 0);
    CHECK(lazy.iterations > r.iterations);
    CHECK(lazy.guards.size() == 3);
    check_verified(P, lazy, opt);
}

TEST_CASE("AGPLIB rand-100-8 and rand-200-66: verified vertex guards") {
    struct known {
        const char* file;
        std::size_t n, guards;
    };
    for (const known& k : {known{"agplib_rand-100-8.pol", 100, 18}, known{"agplib_rand-200-66.pol", 200, 33}}) {
        CAPTURE(k.file);
        const auto a = scanplan::io::read_agplib(agp(k.file));
        REQUIRE(a.polygon.outer.size() == k.n);
        ag::art_gallery_options opt;
        const auto r = ag::solve_art_gallery(a.polygon, opt);
        check_verified(a.polygon, r, opt);
        // Regression figure (first found by this solver, proven optimal over
        // the vertex candidates by its bound; no published vertex-guard value).
        CHECK(r.guards.size() == k.guards);
    }
}
