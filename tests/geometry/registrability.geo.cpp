// Tests of the registrability metrics: pair observations (shared walls), the
// overlap rule, the wall-normal scatter rule on hand-computed scenes.
#include <scanplan/geometry.hpp>

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace g = scanplan::geometry;

namespace {

g::ring box(double x0, double y0, double x1, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }

/// A w x h room whose only candidates are the fixed points (the grid's only
/// point, the corner (0, 0), lies on the boundary).
g::scene_description room_with(double w, double h, std::vector<g::point> fixed) {
    g::scene_description s;
    s.boundary = {g::polygon{box(0, 0, w, h), {}}, true, 0};
    s.parameters.grid_size = 1000;
    for (std::size_t k = 0; k < fixed.size(); ++k) s.fixed_features.push_back(static_cast<int>(k) + 1);
    s.fixed = std::move(fixed);
    return s;
}

/// Records what the metric was shown, accepts everything.
struct probe {
    struct seen {
        g::pair_overlap overlap;
        g::point p, q;
        std::vector<g::shared_wall> shared;
    };
    std::vector<seen>* log;
    bool registrable(const g::pair_observations& o) const {
        const auto s = o.shared_walls();
        log->push_back({o.overlap, o.p_position, o.q_position, {s.begin(), s.end()}});
        return true;
    }
    double weight(const g::pair_observations&) const { return 1; }
};
static_assert(g::registrability_metric<probe>);

} // namespace

TEST_CASE("pair observations: the shared pieces of every pair match L_pq and the coverage rows") {
    auto s = room_with(20, 10, {});
    s.obstacles.push_back({g::polygon{box(9, 4, 11, 6), {}}, true, 1});
    s.parameters.grid_size = 3;
    std::vector<probe::seen> log;
    const auto geo = g::compute_scene_geometry(s, {}, probe{&log});
    REQUIRE(geo.candidates.size() > 10);
    REQUIRE(log.size() == geo.overlaps.size());
    std::size_t nonempty = 0, merged = 0;
    for (const auto& v : log) {
        const int p = v.overlap.p, q = v.overlap.q;
        CHECK(v.p == geo.candidates[p]);
        CHECK(v.q == geo.candidates[q]);
        // Brute force: the segments whose coverage row holds both.
        std::vector<int> want;
        for (std::size_t k = 0; k < geo.segments.size(); ++k) {
            const auto& o = geo.segments[k].observers;
            if (std::binary_search(o.begin(), o.end(), p) && std::binary_search(o.begin(), o.end(), q))
                want.push_back(static_cast<int>(k));
        }
        std::vector<int> got;
        double length = 0;
        for (const auto& w : v.shared) {
            REQUIRE(w.first_segment <= w.last_segment);
            CHECK(w.t0 == geo.segments[w.first_segment].t0);
            CHECK(w.t1 == geo.segments[w.last_segment].t1);
            CHECK(w.length == doctest::Approx(w.t1 - w.t0));
            double pieces = 0;
            for (int k = w.first_segment; k <= w.last_segment; ++k) {
                got.push_back(k);
                pieces += geo.segments[k].length;
                CHECK(geo.segments[k].wall == w.wall);
                if (k > w.first_segment) CHECK(geo.segments[k].t0 == geo.segments[k - 1].t1); // end to end
            }
            CHECK(w.length == doctest::Approx(pieces));
            length += w.length;
            const auto& wl = geo.walls[w.wall];
            CHECK(g::norm(w.normal) == doctest::Approx(1));
            CHECK(g::dot(w.normal, wl.b - wl.a) == doctest::Approx(0).epsilon(1e-12));
            CHECK(g::cross(wl.b - wl.a, w.normal) > 0); // into P: to the left of a -> b
        }
        CHECK(got == want);
        CHECK(length == doctest::Approx(v.overlap.wall));
        // Maximal pieces: two pieces never continue each other.
        for (std::size_t k = 1; k < v.shared.size(); ++k) {
            const auto &x = v.shared[k - 1], &y = v.shared[k];
            CHECK_FALSE((x.last_segment + 1 == y.first_segment && x.wall == y.wall && x.t1 == y.t0));
        }
        nonempty += !got.empty();
        merged += v.shared.size() < got.size();
    }
    CHECK(nonempty > 0);
    CHECK(merged > 0); // some pieces span several coverage segments
}

TEST_CASE("scatter matrix of explicit observations: eigenvalues by hand") {
    // Normals (1, 0) over 3 m and (1, 1)/sqrt 2 over 4 m:
    // S = 3 [1 0; 0 0] + 4 [.5 .5; .5 .5] = [5 2; 2 2], trace 7, det 6: lambda = 1 and 6.
    const double r = 1 / std::sqrt(2.0);
    const std::vector<g::shared_wall> shared{{0, 0, 0, 0, 3, 3, {1, 0}}, {1, 1, 1, 0, 4, 4, {r, r}}};
    const auto sc = g::scatter_of(shared);
    CHECK(sc.matrix(0, 0) == doctest::Approx(5));
    CHECK(sc.matrix(0, 1) == doctest::Approx(2));
    CHECK(sc.matrix(1, 0) == doctest::Approx(2));
    CHECK(sc.matrix(1, 1) == doctest::Approx(2));
    CHECK(sc.min_eigenvalue == doctest::Approx(1));
    CHECK(sc.max_eigenvalue == doctest::Approx(6));
    const g::pair_observations obs({0, 1, 7, 30, 5}, {0, 0}, {5, 0}, shared);
    CHECK(obs.shared_walls().size() == 2);
    g::normal_distribution_metric m{5, 20, 0.99};
    CHECK(m.registrable(obs));                     // lambda_min = 1 >= 0.99
    CHECK(m.weight(obs) == doctest::Approx(1));
    m.min_eigenvalue = 1.01;
    CHECK_FALSE(m.registrable(obs));               // 1 < 1.01
    m.min_eigenvalue = 0;
    m.min_wall_overlap = 7.5;
    CHECK_FALSE(m.registrable(obs));               // the overlap minima still apply: 7 < 7.5
    // The overlap rule ignores the walls: it accepts the same pair at L_min = 7.
    CHECK(g::overlap_threshold_metric{7, 30}.registrable(obs));
    CHECK_FALSE(g::overlap_threshold_metric{7, 30.5}.registrable(obs));
    CHECK(g::overlap_threshold_metric{7, 30}.weight(obs) == 7);
    // Defaults from the parameters: lambda_min >= 0.1 L_min.
    g::scene_parameters par;
    par.min_wall_overlap = 15, par.min_floor_overlap = 12;
    const auto d = g::normal_distribution_metric::from(par);
    CHECK(d.min_wall_overlap == 15);
    CHECK(d.min_floor_overlap == 12);
    CHECK(d.min_eigenvalue == doctest::Approx(1.5));
    CHECK(g::normal_distribution_metric::from(par, 4).min_eigenvalue == 4);
}

TEST_CASE("normals metric: a corridor pair seeing only the two long parallel walls is rejected") {
    // Corridor 100 x 4, standpoints (45, 2) and (55, 2), max_range 20 (the end
    // walls are 45 m away), incidence up to 89 deg: on each long wall (d = 2)
    // p sees x in 45 -+ sqrt(400 - 4) and q 55 -+ sqrt(396); shared per wall
    // 2 sqrt(396) - 10. Normals (0, 1) and (0, -1): S = diag(0, L), lambda_min = 0.
    auto s = room_with(100, 4, {{45, 2}, {55, 2}});
    s.parameters.max_range = 20;
    s.parameters.max_incidence_deg = 89;
    std::vector<probe::seen> log;
    const auto geo = g::compute_scene_geometry(s, {}, probe{&log});
    REQUIRE(geo.candidates.size() == 2);
    REQUIRE(log.size() == 1);
    const double per_wall = 2 * std::sqrt(396.0) - 10;
    CHECK(log[0].overlap.wall == doctest::Approx(2 * per_wall));
    CHECK(log[0].overlap.floor > 100); // large floor overlap too
    double parallel = 0;
    for (const auto& w : log[0].shared) {
        CHECK(w.normal.x == doctest::Approx(0));
        parallel += w.length;
    }
    CHECK(parallel == doctest::Approx(2 * per_wall));
    const auto sc = g::scatter_of(log[0].shared);
    CHECK(sc.min_eigenvalue == doctest::Approx(0).epsilon(1e-12));
    CHECK(sc.max_eigenvalue == doctest::Approx(2 * per_wall));

    // The spec's rule registers them (L = 59.6 >= 20, A >= 20), weight L_pq ...
    const auto by_overlap = g::compute_scene_geometry(s);
    REQUIRE(by_overlap.registrability.size() == 1);
    CHECK(by_overlap.registrability[0].weight == doctest::Approx(2 * per_wall));
    CHECK(by_overlap.registrability[0].wall_overlap == doctest::Approx(2 * per_wall));
    // ... the normals rule does not: nothing pins the translation along the corridor.
    const auto by_normals = g::compute_scene_geometry(s, {}, g::normal_distribution_metric::from(s.parameters));
    CHECK(by_normals.registrability.empty());
    CHECK(g::registrability_graph(by_overlap, g::normal_distribution_metric::from(s.parameters, 0)).size() == 1);
}

TEST_CASE("normals metric: a pair near a corner seeing two perpendicular walls is accepted") {
    // Room 30 x 30, standpoints (3, 3) and (6, 3), max_range 8, incidence 70 deg.
    // Bottom wall (d = 3 for both): p sees x <= 3 + sqrt(64 - 9), q x <= 6 + sqrt(55):
    // shared 3 + sqrt 55. Left wall: p (d = 3) y <= 3 + sqrt 55, q (d = 6) y <= 3 + sqrt(64 - 36):
    // shared 3 + sqrt 28. Nothing else is in range. S = diag(3 + sqrt 28, 3 + sqrt 55).
    auto s = room_with(30, 30, {{3, 3}, {6, 3}});
    s.parameters.max_range = 8;
    s.parameters.min_wall_overlap = 10;
    s.parameters.min_floor_overlap = 10;
    const double left = 3 + std::sqrt(28.0), bottom = 3 + std::sqrt(55.0);
    std::vector<probe::seen> log;
    const auto geo = g::compute_scene_geometry(s, {}, probe{&log});
    REQUIRE(geo.candidates.size() == 2);
    REQUIRE(log.size() == 1);
    CHECK(log[0].overlap.wall == doctest::Approx(left + bottom));
    const auto sc = g::scatter_of(log[0].shared);
    CHECK(sc.matrix(0, 1) == doctest::Approx(0));
    CHECK(sc.min_eigenvalue == doctest::Approx(left));
    CHECK(sc.max_eigenvalue == doctest::Approx(bottom));

    const auto metric = g::normal_distribution_metric::from(s.parameters); // lambda_min >= 1
    const auto by_normals = g::compute_scene_geometry(s, {}, metric);
    REQUIRE(by_normals.registrability.size() == 1);
    CHECK(by_normals.registrability[0].p == 0);
    CHECK(by_normals.registrability[0].q == 1);
    CHECK(by_normals.registrability[0].weight == doctest::Approx(left));
    CHECK(by_normals.registrability[0].wall_overlap == doctest::Approx(left + bottom));
    // A threshold above lambda_min = 3 + sqrt 28 = 8.29 rejects it.
    CHECK(g::registrability_graph(by_normals, g::normal_distribution_metric::from(s.parameters, left + 0.01)).empty());
    CHECK(g::registrability_graph(by_normals, g::normal_distribution_metric::from(s.parameters, left - 0.01)).size() == 1);
    // The overlap rule: the same edge, weight L_pq; L_min above L_pq rejects it.
    const auto by_overlap = g::compute_scene_geometry(s);
    REQUIRE(by_overlap.registrability.size() == 1);
    CHECK(by_overlap.registrability[0].weight == doctest::Approx(left + bottom));
    s.parameters.min_wall_overlap = left + bottom + 0.01;
    CHECK(g::compute_scene_geometry(s).registrability.empty());
}

TEST_CASE("registrability graph: a pair naming an unknown candidate is an error") {
    const std::vector<g::pair_overlap> pairs{{0, 3, 30, 30, 1}};
    const std::vector<g::point> candidates{{0, 0}, {1, 0}};
    try {
        g::registrability_graph(pairs, candidates, {}, {}, g::overlap_threshold_metric{});
        FAIL("no error");
    } catch (const scanplan::invalid_argument& e) {
        CHECK(e.id() == "scanplan.invalid_argument.geometry.bad_pair");
    }
}
