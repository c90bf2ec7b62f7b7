// Tests of scan/planner.hpp (TwoStep, OneStep, LocalSearch, auto) on hand-built scene
// geometry, checked against brute force: fewest standpoints, connectivity, redundancy, tour.
#include <doctest/doctest.h>

#include "../support/grid_scene.hpp"
#include "../support/independent_checks.hpp"

#include <scanplan/scan/detail/count_fixing.hpp>
#include <scanplan/scan/planner.hpp>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <map>
#include <numeric>
#include <random>
#include <string>
#include <string_view>

using namespace scanplan;

namespace {

using scanplan::test::grid_scene;

/// Random covering rows over grid_scene's 12 candidates: base + rng() % spread rows, each
/// candidate in a row with probability 1 / one_in (a row left empty gets one random candidate).
std::vector<std::vector<int>> random_rows(std::mt19937& rng, int base, unsigned spread, unsigned one_in) {
    std::vector<std::vector<int>> rows;
    const int num_rows = base + static_cast<int>(rng() % spread);
    for (int r = 0; r < num_rows; ++r) {
        std::vector<int> row;
        for (int v = 0; v < 12; ++v)
            if (rng() % one_in == 0) row.push_back(v);
        if (row.empty()) row.push_back(static_cast<int>(rng() % 12));
        rows.push_back(row);
    }
    return rows;
}

bool connected(const geometry::scene_geometry& g, const std::vector<int>& chosen) {
    if (chosen.size() <= 1) return true;
    std::vector<char> on(g.candidates.size(), 0), seen(g.candidates.size(), 0);
    for (int v : chosen) on[v] = 1;
    std::vector<int> stack{chosen[0]};
    seen[chosen[0]] = 1;
    std::size_t count = 1;
    while (!stack.empty()) {
        const int v = stack.back();
        stack.pop_back();
        for (const auto& e : g.registrability) {
            const int w = e.p == v ? e.q : e.q == v ? e.p : -1;
            if (w >= 0 && on[w] && !seen[w]) {
                seen[w] = 1;
                ++count;
                stack.push_back(w);
            }
        }
    }
    return count == chosen.size();
}

bool covers(const geometry::scene_geometry& g, const std::vector<int>& chosen) {
    for (const auto& s : g.segments)
        if (std::none_of(s.observers.begin(), s.observers.end(),
                         [&](int v) { return std::find(chosen.begin(), chosen.end(), v) != chosen.end(); }))
            return false;
    return true;
}

/// What every plan must be on a grid scene: each standpoint once, covering,
/// connected, and its tour length the sum of its legs.
void check_valid_plan(const geometry::scene_geometry& g, const scan::plan& p, bool closed = true) {
    std::vector<int> chosen = p.standpoints;
    std::sort(chosen.begin(), chosen.end());
    CHECK(std::adjacent_find(chosen.begin(), chosen.end()) == chosen.end());
    CHECK(covers(g, chosen));
    CHECK(connected(g, chosen));
    double len = 0;
    for (std::size_t s = 0; s + 1 < p.standpoints.size(); ++s) len += g.routes(p.standpoints[s], p.standpoints[s + 1]);
    if (closed && p.standpoints.size() > 1) len += g.routes(p.standpoints.back(), p.standpoints.front());
    CHECK(p.tour_length == doctest::Approx(len));
}

/// Definition 1 of the paper, by enumeration: the standpoints of degree >= 2
/// in the induced registration network induce a k-edge-connected graph
/// (every node set of it, split from the rest, is crossed by >= k links).
bool after_pruning_k_edge_connected(const geometry::scene_geometry& g, const std::vector<int>& chosen, int k) {
    const int n = static_cast<int>(g.candidates.size());
    std::vector<char> on(n, 0);
    for (int v : chosen) on[v] = 1;
    std::vector<int> degree(n, 0);
    for (const auto& e : g.registrability)
        if (on[e.p] && on[e.q]) ++degree[e.p], ++degree[e.q];
    std::vector<int> core, index(n, -1);
    for (int v : chosen)
        if (degree[v] >= 2) index[v] = static_cast<int>(core.size()), core.push_back(v);
    const int c = static_cast<int>(core.size());
    if (c <= 1) return true;
    std::vector<std::pair<int, int>> links;
    for (const auto& e : g.registrability)
        if (index[e.p] >= 0 && index[e.q] >= 0) links.emplace_back(index[e.p], index[e.q]);
    for (int S = 1; S < (1 << c) - 1; S += 2) { // node 0 of the core on the S side
        int crossing = 0;
        for (auto [a, b] : links) crossing += ((S >> a & 1) != (S >> b & 1)) ? 1 : 0;
        if (crossing < k) return false;
    }
    return true;
}

/// Brute force: the fewest covering, connected (and, with redundancy k >= 2,
/// after-pruning-k-edge-connected) standpoints and the shortest closed tour
/// among such sets; {0, 0} when there is none.
std::pair<int, double> brute_force(const geometry::scene_geometry& g, int k = 1) {
    const int n = static_cast<int>(g.candidates.size());
    for (int count = 1; count <= n; ++count) {
        double best = 1e18;
        for (int mask = 1; mask < (1 << n); ++mask) {
            if (std::popcount(static_cast<unsigned>(mask)) != count) continue;
            std::vector<int> chosen;
            for (int v = 0; v < n; ++v)
                if (mask >> v & 1) chosen.push_back(v);
            if (!covers(g, chosen) || !connected(g, chosen) || !after_pruning_k_edge_connected(g, chosen, k)) continue;
            // Held-Karp: at[S][j] = shortest path from chosen[0] through the set S of the others, ending at j.
            const int m = count - 1;
            if (m == 0) best = 0.0;
            std::vector<double> at(static_cast<std::size_t>(1 << m) * std::max(m, 1), 1e18);
            for (int j = 0; j < m; ++j) at[(std::size_t(1) << j) * m + j] = g.routes(chosen[0], chosen[j + 1]);
            for (int S = 1; S < (1 << m); ++S)
                for (int j = 0; j < m; ++j) {
                    const double here = at[static_cast<std::size_t>(S) * m + j];
                    if (!(S >> j & 1) || here >= 1e17) continue;
                    if (S == (1 << m) - 1) best = std::min(best, here + g.routes(chosen[j + 1], chosen[0]));
                    for (int t = 0; t < m; ++t)
                        if (!(S >> t & 1)) {
                            double& next = at[static_cast<std::size_t>(S | 1 << t) * m + t];
                            next = std::min(next, here + g.routes(chosen[j + 1], chosen[t + 1]));
                        }
                }
        }
        if (best < 1e17) return {count, best};
    }
    return {0, 0.0};
}

/// The optimum of the plan hierarchy by enumeration, for any route and fixed
/// standpoints: the fewest standpoints (every fixed one among them) that
/// cover, are connected and (k >= 2) after-pruning-k-edge-connected, then
/// the shortest closed tour or open path through them (Held-Karp from every
/// start for a path); {0, 0} when there is none.
std::pair<int, double> brute_force_plan(const geometry::scene_geometry& g, int k, bool closed) {
    const int n = static_cast<int>(g.candidates.size());
    unsigned fixed_mask = 0;
    for (int f : g.fixed) fixed_mask |= 1u << f;
    for (int count = 1; count <= n; ++count) {
        double best = 1e18;
        for (unsigned mask = 1; mask < (1u << n); ++mask) {
            if (std::popcount(mask) != count || (mask & fixed_mask) != fixed_mask) continue;
            std::vector<int> chosen;
            for (int v = 0; v < n; ++v)
                if (mask >> v & 1) chosen.push_back(v);
            if (!covers(g, chosen) || !connected(g, chosen) || !after_pruning_k_edge_connected(g, chosen, k)) continue;
            if (count == 1) {
                best = 0.0;
                continue;
            }
            // at[S][j]: shortest path over the set S of chosen indices, ending at j (S holds j).
            const int m = count;
            std::vector<double> at(static_cast<std::size_t>(1u << m) * m, 1e18);
            const int starts = closed ? 1 : m; // a closed tour may start anywhere: at chosen[0]
            for (int j = 0; j < starts; ++j) at[(std::size_t(1) << j) * m + j] = 0.0;
            for (unsigned S = 1; S < (1u << m); ++S)
                for (int j = 0; j < m; ++j) {
                    const double here = at[static_cast<std::size_t>(S) * m + j];
                    if (!(S >> j & 1) || here >= 1e17) continue;
                    if (S == (1u << m) - 1) best = std::min(best, here + (closed ? g.routes(chosen[j], chosen[0]) : 0.0));
                    for (int t = 0; t < m; ++t)
                        if (!(S >> t & 1)) {
                            double& next = at[static_cast<std::size_t>(S | 1u << t) * m + t];
                            next = std::min(next, here + g.routes(chosen[j], chosen[t]));
                        }
                }
        }
        if (best < 1e17) return {count, best};
    }
    return {0, 0.0};
}

/// The tour level over every candidate pair of a scene, plus the depot's steps for an open
/// route; `step_upper` is each step's largest multiplicity (2 lets a closed tour of two use one).
scan::detail::tour_problem every_pair_tour_problem(const geometry::scene_geometry& g, bool closed, int max_chosen,
                                                   double step_upper) {
    scan::detail::tour_problem tp;
    const int n = static_cast<int>(g.candidates.size());
    tp.in_tour.assign(n, 1);
    tp.depot = !closed;
    tp.max_chosen = max_chosen;
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) tp.edges.push_back({a, b, g.routes(a, b), 0.0, step_upper});
    if (tp.depot)
        for (int a = 0; a < n; ++a) tp.edges.push_back({a, n, 0.0, 0.0, 1.0});
    return tp;
}

/// A random point of the tour level: each y_e nonzero with probability `density` (uniform
/// in [0, 1)), and x from the degree rows y(delta(v)) = 2 x_v, where the tour cuts' inside
/// form and their delta form agree.
std::vector<double> random_degree_point(const scan::detail::tour_model& tm, std::mt19937& rng, double density) {
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    std::vector<double> x(static_cast<std::size_t>(tm.m.num_vars()), 0.0);
    for (std::size_t e = 0; e < tm.y.size(); ++e) {
        const double ye = unit(rng) < density ? unit(rng) : 0.0;
        x[tm.y[e].index()] = ye;
        x[tm.tour_var[tm.local_edges[e].first].index()] += ye / 2;
        x[tm.tour_var[tm.local_edges[e].second].index()] += ye / 2;
    }
    return x;
}

/// Calls f(g, k, closed) on `instances` random grid scenes (a fixed standpoint in two of
/// three), for k = 1 and 2 and closed and open routes, with the case captured.
template <class F>
void for_each_random_grid_case(std::mt19937& rng, int instances, F&& f) {
    for (int instance = 0; instance < instances; ++instance) {
        auto g = grid_scene(random_rows(rng, 3, 4, 3 + instance % 3), instance % 2 == 0);
        if (instance % 3 != 2) g.fixed = {static_cast<int>(rng() % 12)};
        for (int k : {1, 2})
            for (bool closed : {true, false}) {
                CAPTURE(instance);
                CAPTURE(k);
                CAPTURE(closed);
                f(g, k, closed);
            }
    }
}

} // namespace

TEST_CASE("TwoStep picks the fewest connected standpoints and their shortest tour") {
    // Walls seen only from the corners 0, 3, 8, 11 and one from 5 or 6.
    const auto g = grid_scene({{0}, {3}, {8}, {11}, {5, 6}}, false);
    scan::plan_options opt;
    const scan::plan p = scan::solve_plan(g, opt);
    REQUIRE(p.status == termination::optimal);
    CHECK(p.optimal);
    check_valid_plan(g, p); // the reported length is the geodesic length of the returned order
    std::vector<int> chosen = p.standpoints;
    std::sort(chosen.begin(), chosen.end());
    // TwoStep's tour is the best for its own standpoints; brute force gives the count.
    const auto [k, tour] = brute_force(g);
    CHECK(static_cast<int>(chosen.size()) == k);
    CHECK(p.tour_length >= tour - 1e-9);
    // The registration network is the induced subgraph on the standpoints.
    for (const auto& link : p.registration) {
        CHECK(std::binary_search(chosen.begin(), chosen.end(), link.a));
        CHECK(std::binary_search(chosen.begin(), chosen.end(), link.b));
    }
}

TEST_CASE("TwoStep with redundancy 2 leaves no bridge between non-pendant parts") {
    const auto g = grid_scene({{0}, {3}, {8}, {11}}, true);
    scan::plan_options opt;
    opt.redundancy = 2;
    const scan::plan p = scan::solve_plan(g, opt);
    REQUIRE(p.status == termination::optimal);
    // Prune degree-1 nodes once, then no bridge may remain (Definition 1).
    const int n = static_cast<int>(g.candidates.size());
    std::vector<int> degree(n, 0);
    for (const auto& l : p.registration) ++degree[l.a], ++degree[l.b];
    std::vector<std::pair<int, int>> kept;
    for (const auto& l : p.registration)
        if (degree[l.a] >= 2 && degree[l.b] >= 2) kept.emplace_back(l.a, l.b);
    const auto bridges = graph::bridges(n, kept);
    CHECK(bridges.empty());
    // Redundancy costs standpoints: more than the connected optimum here.
    scan::plan_options one;
    const scan::plan p1 = scan::solve_plan(g, one);
    CHECK(p.standpoints.size() >= p1.standpoints.size());
}

TEST_CASE("redundancy 2 and 3 give the brute-force optimum of Definition 1 (TwoStep, OneStep, both formulations)") {
    // Corner walls on the 4 x 3 grid with diagonal links: corners have 3 links, inner nodes up to 8.
    const auto g = grid_scene({{0}, {3}, {8}, {11}}, true);
    int previous = 0;
    for (int k : {2, 3}) {
        CAPTURE(k);
        const auto [count, tour] = brute_force(g, k);
        REQUIRE(count > 0);
        CHECK(count > previous); // brute force: 7 standpoints for k = 2, 9 for k = 3, so the k = 3 cuts bind
        previous = count;
        for (const char* formulation : {"default", "paper"})
            for (const char* method : {"twostep", "onestep"}) {
                CAPTURE(formulation);
                CAPTURE(method);
                scan::plan_options opt;
                opt.redundancy = k;
                opt.method = scan::parse_method(method);
                opt.formulation = scan::parse_formulation(formulation);
                const scan::plan p = scan::solve_plan(g, opt);
                REQUIRE(p.status == termination::optimal);
                CHECK(p.redundancy == k);
                check_valid_plan(g, p);
                CHECK(static_cast<int>(p.standpoints.size()) == count);
                CHECK(after_pruning_k_edge_connected(g, p.standpoints, k));
                if (std::string(method) == "onestep") CHECK(p.tour_length == doctest::Approx(tour));
            }
    }
}

TEST_CASE("the two measures of Definition 1 agree: cut enumeration and counting edge-disjoint paths") {
    // Every standpoint set of the diagonal grid; the path count is what the scene tests use.
    const auto g = grid_scene({}, true);
    const int n = static_cast<int>(g.candidates.size());
    int deficient[5] = {0, 0, 0, 0, 0};
    for (int mask = 1; mask < (1 << n); ++mask) {
        std::vector<int> chosen;
        for (int v = 0; v < n; ++v)
            if (mask >> v & 1) chosen.push_back(v);
        std::vector<std::pair<int, int>> links;
        for (const auto& e : g.registrability)
            if ((mask >> e.p & 1) && (mask >> e.q & 1)) links.emplace_back(e.p, e.q);
        const int measured = test_support::pruned_edge_connectivity(n, links);
        for (int k = 1; k <= 4; ++k) {
            CAPTURE(mask);
            CAPTURE(k);
            const bool enumerated = after_pruning_k_edge_connected(g, chosen, k);
            CHECK(enumerated == (measured >= k));
            deficient[k] += enumerated ? 0 : 1;
        }
    }
    CHECK(deficient[1] > 0); // every level is met by some sets and missed by others
    CHECK(deficient[4] > deficient[3]);
    CHECK(deficient[3] > deficient[2]);
}

TEST_CASE("a redundancy no set of standpoints reaches is reported infeasible, with the k in the reason") {
    // The corners (3 links each) would have to hang on one neighbour each, and then no
    // 4-edge-connected core joins them (brute force).
    const auto g = grid_scene({{0}, {3}, {8}, {11}}, true);
    CHECK(brute_force(g, 4).first == 0);
    for (const char* formulation : {"default", "paper"}) {
        CAPTURE(formulation);
        scan::plan_options opt;
        opt.redundancy = 4;
        opt.formulation = scan::parse_formulation(formulation);
        const scan::plan p = scan::solve_plan(g, opt);
        CHECK(p.status == termination::infeasible);
        CHECK(p.standpoints.empty());
        CHECK(p.reason.find("after-pruning-4-edge-connected") != std::string::npos);
    }
    // A k beyond any node's links (8 here) allows the same networks as 9: none; no huge coefficients either.
    for (int huge : {9, 1000000}) {
        CAPTURE(huge);
        scan::plan_options opt;
        opt.redundancy = huge;
        const scan::plan p = scan::solve_plan(g, opt);
        CHECK(p.status == termination::infeasible);
        CHECK(p.redundancy == huge);
        CHECK(p.reason.find("after-pruning-" + std::to_string(huge) + "-edge-connected") != std::string::npos);
    }
    scan::plan_options opt;
    opt.redundancy = 0;
    CHECK_THROWS_AS(scan::solve_plan(g, opt), scanplan::invalid_argument);
}

TEST_CASE("an open tour is a path, and an impossible scene is infeasible with a reason") {
    const auto g = grid_scene({{0}, {11}}, false);
    scan::plan_options opt;
    opt.closed_tour = false;
    const scan::plan p = scan::solve_plan(g, opt);
    REQUIRE(p.status == termination::optimal);
    double len = 0;
    for (std::size_t s = 0; s + 1 < p.standpoints.size(); ++s) len += g.routes(p.standpoints[s], p.standpoints[s + 1]);
    CHECK(p.tour_length == doctest::Approx(len));
    CHECK(p.standpoints.size() == 6); // a shortest grid path from corner 0 to corner 11
    CHECK(p.tour_length == doctest::Approx(5.0));

    auto split = grid_scene({{0}, {11}}, false);
    split.registrability.clear(); // nothing can be registered to anything
    const scan::plan q = scan::solve_plan(split, scan::plan_options{});
    CHECK(q.status == termination::infeasible);
    CHECK_FALSE(q.reason.empty());
    CHECK(q.standpoints.empty());
}

TEST_CASE("methods and formulations: parsed once from their names, written back the same") {
    for (const char* name : {"auto", "onestep", "twostep", "localsearch", "ls+onestep"}) {
        CAPTURE(std::string(name));
        CHECK(scan::to_string(scan::parse_method(name)) == name);
    }
    CHECK(scan::parse_method("ls+onestep") == scan::plan_method::ls_onestep);
    CHECK(scan::parse_method("auto") == scan::plan_method::automatic);
    CHECK(scan::to_string(scan::parse_formulation("default")) == "default");
    CHECK(scan::parse_formulation("paper") == scan::plan_formulation::paper);
    for (const char* bad : {"anneal", "", "Auto", "two step"}) CHECK_THROWS_AS(scan::parse_method(bad), scanplan::invalid_argument);
    CHECK_THROWS_AS(scan::parse_formulation("flow"), scanplan::invalid_argument);
}

TEST_CASE("OneStep gives the brute-force optimum: fewest standpoints, then the shortest tour") {
    for (const auto& rows : std::vector<std::vector<std::vector<int>>>{{{0}, {3}, {8}, {11}, {5, 6}},
                                                                        {{0, 4}, {3, 7}, {9, 10}, {1, 2, 6}},
                                                                        {{0}, {11}},
                                                                        {{0}, {3}}}) { // the last: every candidate off the bottom row is only in longer tours
        const auto g = grid_scene(rows, true);
        scan::plan_options one;
        one.method = scan::plan_method::onestep;
        const scan::plan p = scan::solve_plan(g, one);
        REQUIRE(p.status == termination::optimal);
        const auto [k, tour] = brute_force(g);
        CHECK(static_cast<int>(p.standpoints.size()) == k);
        CHECK(p.tour_length == doctest::Approx(tour));
        check_valid_plan(g, p);
        // Never worse than TwoStep.
        const scan::plan two = scan::solve_plan(g, scan::plan_options{});
        CHECK(p.standpoints.size() <= two.standpoints.size());
        CHECK(p.tour_length <= two.tour_length + 1e-9);
    }
}

TEST_CASE("the paper formulation (flow connectivity, lazy subtours) gives the same optima") {
    for (const auto& rows : std::vector<std::vector<std::vector<int>>>{{{0}, {3}, {8}, {11}, {5, 6}},
                                                                        {{0, 4}, {3, 7}, {9, 10}, {1, 2, 6}}}) {
        const auto g = grid_scene(rows, true);
        const auto [k, tour] = brute_force(g);
        for (const char* method : {"twostep", "onestep"}) {
            scan::plan_options paper;
            paper.method = scan::parse_method(method);
            paper.formulation = scan::plan_formulation::paper;
            const scan::plan p = scan::solve_plan(g, paper);
            REQUIRE(p.status == termination::optimal);
            CHECK(static_cast<int>(p.standpoints.size()) == k);
            check_valid_plan(g, p);
            if (std::string(method) == "onestep") CHECK(p.tour_length == doctest::Approx(tour));
        }
    }
}

TEST_CASE("LocalSearch: a valid plan, never longer than TwoStep's, LS+OneStep reaches OneStep's optimum") {
    for (bool closed : {true, false}) {
        const auto g = grid_scene({{0}, {3}, {8}, {11}, {5, 6}}, true);
        scan::plan_options two;
        two.closed_tour = closed;
        const scan::plan t = scan::solve_plan(g, two);
        scan::plan_options ls = two;
        ls.method = scan::plan_method::localsearch;
        ls.seed = 7;
        const scan::plan l = scan::solve_plan(g, ls);
        CHECK(l.status == termination::feasible);
        CHECK_FALSE(l.optimal);
        check_valid_plan(g, l, closed);
        CHECK(l.standpoints.size() <= t.standpoints.size());
        CHECK(l.tour_length <= t.tour_length + 1e-9);
        scan::plan_options both = two;
        both.method = scan::plan_method::ls_onestep;
        const scan::plan o = scan::solve_plan(g, both);
        scan::plan_options one = two;
        one.method = scan::plan_method::onestep;
        const scan::plan p = scan::solve_plan(g, one);
        REQUIRE(o.status == termination::optimal);
        CHECK(o.optimal);
        CHECK(o.standpoints.size() == p.standpoints.size());
        CHECK(o.tour_length == doctest::Approx(p.tour_length));
        CHECK(o.tour_length <= l.tour_length + 1e-9);
    }
}

TEST_CASE("LocalSearch restarts: each run valid, the best one kept, never worse than the first run") {
    // ls_restarts = 0 is the paper's single run; with restarts the same first run comes
    // first (same seed, same shuffles), so the kept plan is never worse than it. The start
    // is every candidate of a jittered 7 x 5 grid in a random order: far from a local
    // optimum, so runs in different orders end in different plans.
    std::mt19937 rng(4242);
    std::uniform_real_distribution<double> jitter(-0.3, 0.3);
    int better = 0;
    for (int instance = 0; instance < 12; ++instance) {
        const bool closed = instance % 2 == 0;
        std::vector<std::vector<int>> rows;
        for (int r = 0; r < 14; ++r) {
            const int cx = static_cast<int>(rng() % 7), cy = static_cast<int>(rng() % 5);
            std::vector<int> row{cx + 7 * cy};
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int x = cx + dx, y = cy + dy;
                    if ((dx != 0 || dy != 0) && x >= 0 && x < 7 && y >= 0 && y < 5 && rng() % 2 == 0) row.push_back(x + 7 * y);
                }
            rows.push_back(row);
        }
        auto g = scanplan::test::grid_scene_of_size(7, 5, rows, true);
        for (auto& c : g.candidates) c.x += jitter(rng), c.y += jitter(rng);
        const int n = static_cast<int>(g.candidates.size());
        g.routes.candidates = g.candidates;
        for (int a = 0; a < n; ++a)
            for (int b = 0; b < n; ++b)
                g.routes.distance[static_cast<std::size_t>(a) * n + b] =
                    std::hypot(g.candidates[a].x - g.candidates[b].x, g.candidates[a].y - g.candidates[b].y);
        scan::plan start;
        start.status = termination::feasible;
        start.closed_tour = closed;
        start.standpoints.resize(static_cast<std::size_t>(n));
        std::iota(start.standpoints.begin(), start.standpoints.end(), 0);
        std::shuffle(start.standpoints.begin(), start.standpoints.end(), rng);
        scan::plan_options o;
        o.closed_tour = closed;
        o.ls_neighbours = 2;
        o.ls_candidates = 6;
        o.seed = 11u + static_cast<unsigned>(instance);
        o.ls_restarts = 0;
        const scan::plan one_run = scan::solve_local_search(g, o, &start);
        o.ls_restarts = 6;
        const scan::plan restarted = scan::solve_local_search(g, o, &start);
        check_valid_plan(g, one_run, closed);
        check_valid_plan(g, restarted, closed);
        CHECK(restarted.standpoints.size() <= one_run.standpoints.size());
        if (restarted.standpoints.size() == one_run.standpoints.size())
            CHECK(restarted.tour_length <= one_run.tour_length + 1e-9);
        if (restarted.standpoints.size() < one_run.standpoints.size() || restarted.tour_length < one_run.tour_length - 1e-9)
            ++better;
    }
    CHECK(better > 0); // the restarts found plans the first run did not
    scan::plan_options bad;
    bad.method = scan::plan_method::localsearch;
    bad.ls_restarts = -1;
    CHECK_THROWS_AS(scan::solve_plan(grid_scene({{0}, {3}}, true), bad), scanplan::invalid_argument);
}

TEST_CASE("dominance presolve keeps the optimum: a candidate that sees less than a neighbour") {
    // Rows seen by 1 alone and by {1, 2}: 2 is dominated by 1 only if N[2] is within N[1].
    const auto g = grid_scene({{1}, {1, 2}, {10}}, false);
    const auto [k, tour] = brute_force(g);
    const scan::plan p = scan::solve_plan(g, scan::plan_options{});
    REQUIRE(p.status == termination::optimal);
    CHECK(static_cast<int>(p.standpoints.size()) == k);
    check_valid_plan(g, p);
    scan::plan_options paper;
    paper.formulation = scan::plan_formulation::paper;
    CHECK(scan::solve_plan(g, paper).standpoints.size() == p.standpoints.size());
}

TEST_CASE("a plan through dominated candidates, each replaced by its kept dominator, stays feasible and no larger") {
    // Brute force over every subset of 12 candidates on random instances: what TwoStep does to a
    // start plan (LocalSearch's, say) that uses candidates the presolve dropped.
    std::mt19937 rng(777);
    int replaced_plans = 0;
    for (int instance = 0; instance < 20; ++instance) {
        const auto g = grid_scene(random_rows(rng, 3, 6, 3), instance % 2 == 0);
        std::vector<int> dominator;
        const std::vector<char> dropped = scan::detail::dominated_candidates(
            12, scan::detail::reduced_coverage(g), scan::detail::registration_pairs(g), g.fixed, &dominator);
        for (int v = 0; v < 12; ++v) CHECK((dominator[v] >= 0) == (dropped[v] != 0));
        for (unsigned mask = 1; mask < (1u << 12); ++mask) {
            std::vector<int> plan;
            for (int v = 0; v < 12; ++v)
                if (mask >> v & 1u) plan.push_back(v);
            if (!covers(g, plan) || !connected(g, plan)) continue;
            std::vector<int> mapped;
            for (int v : plan) {
                const int w = scan::detail::kept_replacement(v, dominator);
                CHECK_FALSE(dropped[w]);
                if (std::find(mapped.begin(), mapped.end(), w) == mapped.end()) mapped.push_back(w);
            }
            if (mapped != plan) ++replaced_plans;
            CHECK(mapped.size() <= plan.size());
            CHECK(covers(g, mapped));
            CHECK(connected(g, mapped));
        }
    }
    CHECK(replaced_plans > 0); // the instances do exercise the replacement
}

TEST_CASE("TwoStep's count equals brute force on random covering instances (dominance presolve, vertex cuts)") {
    std::mt19937 rng(12345);
    for (int instance = 0; instance < 25; ++instance) {
        const auto g = grid_scene(random_rows(rng, 3, 5, 4), instance % 2 == 0);
        const auto [k, tour] = brute_force(g);
        for (const char* formulation : {"default", "paper"}) {
            scan::plan_options opt;
            opt.formulation = scan::parse_formulation(formulation);
            const scan::plan p = scan::solve_plan(g, opt);
            REQUIRE(p.status == termination::optimal);
            CHECK(static_cast<int>(p.standpoints.size()) == k);
            check_valid_plan(g, p);
        }
    }
}

namespace {

/// The `auto` plan's stage reports: TwoStep, LocalSearch, then (while the
/// count is unproven) TwoStep again and, when it found fewer standpoints,
/// LocalSearch, then OneStep; exactly one of them (named by plan::stage)
/// produced the plan.
void check_stages(const scan::plan& p) {
    CHECK(p.method == scan::plan_method::automatic);
    REQUIRE(p.stages.size() >= 3);
    REQUIRE(p.stages.size() <= 5);
    CHECK(p.stages[0].name == "twostep");
    CHECK(p.stages[1].name == "localsearch");
    CHECK(p.stages.back().name == "onestep");
    if (p.stages.size() >= 4) CHECK(p.stages[2].name == "twostep");
    if (p.stages.size() == 5) CHECK(p.stages[3].name == "localsearch");
    int produced = 0;
    for (const auto& st : p.stages) {
        if (!st.produced) continue;
        ++produced;
        CHECK(st.name == p.stage);
        CHECK(st.ran);
        CHECK(st.standpoints == static_cast<int>(p.standpoints.size()));
        CHECK(st.tour_length == doctest::Approx(p.tour_length));
    }
    CHECK(produced == 1);
    for (const auto& st : p.stages) {
        CHECK(st.seconds >= 0.0);
        CHECK(st.seconds <= p.time_s + 1e-6);
        if (!st.ran) CHECK_FALSE(st.note.empty());
        // Keep the best: no stage's plan beats the returned one.
        if (st.ran && st.standpoints > 0) {
            CHECK(st.standpoints >= static_cast<int>(p.standpoints.size()));
            if (st.standpoints == static_cast<int>(p.standpoints.size())) CHECK(st.tour_length >= p.tour_length - 1e-9);
        }
    }
}

} // namespace

TEST_CASE("auto gives the brute-force optimum on the grid scenes, proven, never worse than TwoStep or LocalSearch") {
    std::vector<std::vector<std::vector<int>>> scenes{{{0}, {3}, {8}, {11}, {5, 6}},
                                                      {{0, 4}, {3, 7}, {9, 10}, {1, 2, 6}},
                                                      {{0}, {11}},
                                                      {{0}, {3}},
                                                      {{5}}}; // one standpoint: proven after TwoStep
    std::mt19937 rng(2026);
    for (int instance = 0; instance < 8; ++instance) { // random covering rows, as for TwoStep's count above
        scenes.push_back(random_rows(rng, 3, 4, 4));
    }
    for (std::size_t i = 0; i < scenes.size(); ++i) {
        CAPTURE(i);
        for (bool diagonals : {false, true}) {
            CAPTURE(diagonals);
            const auto g = grid_scene(scenes[i], diagonals);
            const auto [k, tour] = brute_force(g);
            REQUIRE(k > 0);
            scan::plan_options opt;
            opt.method = scan::plan_method::automatic;
            const scan::plan p = scan::solve_plan(g, opt);
            REQUIRE(p.status == termination::optimal);
            CHECK(p.optimal);
            CHECK(p.gap == doctest::Approx(0.0));
            check_valid_plan(g, p);
            check_stages(p);
            CHECK(static_cast<int>(p.standpoints.size()) == k);
            CHECK(p.tour_length == doctest::Approx(tour));
            CHECK(p.bound_standpoints >= k - 0.5);
            CHECK(p.bound_tour_length <= tour + 1e-9); // a lower bound
            if (k >= 2) { // proven by OneStep, which ran
                CHECK(p.stages.back().ran);
                CHECK(p.bound_tour_length == doctest::Approx(tour));
            } else { // a single standpoint: nothing left to prove after TwoStep
                CHECK(p.stage == "twostep");
                CHECK_FALSE(p.stages[1].ran);
                CHECK_FALSE(p.stages.back().ran);
            }
            for (const char* alone : {"twostep", "localsearch"}) {
                CAPTURE(alone);
                scan::plan_options o;
                o.method = scan::parse_method(alone);
                const scan::plan q = scan::solve_plan(g, o);
                CHECK(p.standpoints.size() <= q.standpoints.size());
                CHECK(p.tour_length <= q.tour_length + 1e-9);
            }
        }
    }
}

TEST_CASE("auto with a limit too short for the later stages returns TwoStep's plan, marked as such") {
    const auto g = grid_scene({{0}, {3}, {8}, {11}, {5, 6}}, false);
    scan::plan_options opt;
    opt.method = scan::plan_method::automatic;
    opt.lim.time = budget::after_seconds(0.0);
    const scan::plan p = scan::solve_plan(g, opt);
    REQUIRE_FALSE(p.standpoints.empty());
    check_valid_plan(g, p);
    check_stages(p);
    CHECK(p.stage == "twostep");
    CHECK(p.stages[0].produced);
    for (std::size_t k = 1; k < p.stages.size(); ++k) CHECK(p.stages[k].note == "no time left");
    CHECK(p.status == termination::time_limit);
    CHECK_FALSE(p.optimal);
    CHECK(p.bound_tour_length == 0.0); // TwoStep's tour bounds only its own standpoints' tours
}

TEST_CASE("auto searches the count again, from the best plan so far, while TwoStep's count is unproven") {
    // One branch-and-cut node per search (limits::node_limit holds in every stage): find a random
    // instance whose count one node does not prove, so that auto must run its second count search.
    std::mt19937 rng(4242);
    for (int instance = 0; instance < 200; ++instance) {
        const auto g = grid_scene(random_rows(rng, 6, 6, 4), instance % 2 == 0);
        scan::plan_options two;
        two.lim.node_limit = 1;
        const scan::plan first = scan::solve_plan(g, two);
        if (first.standpoints.empty() || first.bound_standpoints >= first.standpoints.size() - 0.5) continue;
        CAPTURE(instance);
        scan::plan_options opt = two;
        opt.method = scan::plan_method::automatic;
        std::vector<std::string> log;
        opt.log.sink = [&](std::string_view line) { log.emplace_back(line); };
        const scan::plan p = scan::solve_plan(g, opt);
        REQUIRE_FALSE(p.standpoints.empty());
        check_valid_plan(g, p);
        check_stages(p);
        // LocalSearch may already reach the node's bound (how strong one node's bound is
        // depends on the LP's path to its optimum): then the count is proven and auto must
        // skip the second search, and the instance shows nothing more here.
        REQUIRE(p.stages.size() >= 3);
        if (p.stages[1].ran && first.bound_standpoints >= p.stages[1].standpoints - 0.5) {
            CHECK(p.stages.size() == 3);
            continue;
        }
        REQUIRE(p.stages.size() >= 4);
        CHECK(p.stages[2].name == "twostep");
        CHECK(p.stages[2].ran);
        CHECK(std::any_of(log.begin(), log.end(), [](const std::string& l) {
            return l.rfind("auto: stage twostep started from ", 0) == 0; // the second search names its start
        }));
        CHECK(p.standpoints.size() <= first.standpoints.size());
        const auto [k, tour] = brute_force(g);
        CHECK(static_cast<int>(p.standpoints.size()) >= k);
        CHECK(p.bound_standpoints <= k + 1e-6); // a bound, never above the optimum
        if (p.stages.size() == 5) { // LocalSearch again only after the count search found fewer standpoints
            int before = p.stages[0].standpoints;
            if (p.stages[1].ran) before = std::min(before, p.stages[1].standpoints);
            CHECK(p.stages[2].standpoints < before);
        }
        return;
    }
    FAIL("no instance left TwoStep's count unproven after one node");
}

TEST_CASE("auto stopped (the stop flag) in any stage returns the best plan so far") {
    const auto g = grid_scene({{0}, {3}, {8}, {11}, {5, 6}}, true);
    scan::plan_options two;
    two.method = scan::plan_method::twostep;
    const scan::plan reference = scan::solve_plan(g, two);
    for (const char* stage : {"twostep", "localsearch", "onestep"}) {
        CAPTURE(stage);
        std::atomic<bool> stop{false};
        scan::plan_options opt;
        opt.method = scan::plan_method::automatic;
        opt.lim.time = budget::until_stopped(&stop);
        const std::string ready = std::string("auto: stage ") + stage + " started";
        opt.log.sink = [&](std::string_view line) { // what the CLI's SIGINT handler does, as the stage starts
            if (line.rfind(ready, 0) == 0) stop = true;
        };
        const scan::plan p = scan::solve_plan(g, opt);
        REQUIRE_FALSE(p.standpoints.empty());
        check_valid_plan(g, p);
        check_stages(p);
        CHECK(p.status == termination::interrupted);
        CHECK_FALSE(p.optimal);
        const std::size_t at = std::string(stage) == "twostep" ? 0 : std::string(stage) == "localsearch" ? 1 : p.stages.size() - 1;
        if (at > 0) CHECK(p.standpoints.size() == reference.standpoints.size()); // TwoStep finished: its proven count
        CHECK(p.stages[at].name == stage);
        CHECK(p.stages[at].ran);
        CHECK(p.stages[at].status == termination::interrupted);
        for (std::size_t later = at + 1; later < p.stages.size(); ++later) {
            CHECK_FALSE(p.stages[later].ran);
            CHECK(p.stages[later].note.find("stopped") != std::string::npos);
            CHECK_FALSE(p.stages[later].produced); // the plan is this or an earlier stage's
        }
        // Never worse than TwoStep's when TwoStep finished.
        if (at > 0) CHECK(p.tour_length <= reference.tour_length + 1e-9);
    }
}

TEST_CASE("auto skips OneStep beyond its 700 candidates and keeps LocalSearch's plan (no error)") {
    // 27 x 26 = 702 candidates; the four rows make a small connected plan near one corner.
    const int w = 27;
    const auto g = scanplan::test::grid_scene_of_size(w, 26, {{0}, {3}, {3 * w}, {3 + 3 * w, 4 + 3 * w}});
    scan::plan_options one;
    one.method = scan::plan_method::onestep;
    CHECK_THROWS_AS(scan::solve_plan(g, one), scanplan::invalid_argument);
    scan::plan_options opt;
    opt.method = scan::plan_method::automatic;
    const scan::plan p = scan::solve_plan(g, opt);
    REQUIRE_FALSE(p.standpoints.empty());
    check_valid_plan(g, p);
    check_stages(p);
    CHECK(p.stages[0].ran);
    CHECK(p.stages[1].ran);
    CHECK_FALSE(p.stages.back().ran);
    CHECK(p.stages.back().note.find("700") != std::string::npos);
    CHECK(p.status == termination::feasible); // LocalSearch finished; no tour proof without OneStep
    CHECK_FALSE(p.optimal);
    CHECK(p.bound_tour_length == 0.0);
    CHECK(p.bound_standpoints >= static_cast<double>(p.standpoints.size()) - 0.5); // the count is proven
    CHECK(p.gap > 0.0);
    scan::plan_options two;
    two.method = scan::plan_method::twostep;
    const scan::plan t = scan::solve_plan(g, two);
    CHECK(p.standpoints.size() == t.standpoints.size());
    CHECK(p.tour_length <= t.tour_length + 1e-9);
}

TEST_CASE("every method against brute force with fixed standpoints, closed and open routes, redundancy 1 and 2") {
    // Random grid scenes with one or two fixed standpoints: the count (fixed ones included) and its
    // bound, the proof flags, and the tour of the exact methods are the enumerated optimum's;
    // LocalSearch's and TwoStep's plans are valid and never better than it.
    std::mt19937 rng(1217);
    int proven_onestep = 0, cases = 0;
    for (int instance = 0; instance < 6; ++instance) {
        auto g = grid_scene(random_rows(rng, 3, 4, 4), instance % 2 == 0);
        g.fixed = {static_cast<int>(rng() % 12)};
        if (instance % 3 == 0) {
            const int second = static_cast<int>(rng() % 12);
            if (second != g.fixed[0]) g.fixed.push_back(second);
        }
        for (int k : {1, 2})
            for (bool closed : {true, false}) {
                CAPTURE(instance);
                CAPTURE(k);
                CAPTURE(closed);
                const auto [count, tour] = brute_force_plan(g, k, closed);
                for (scan::plan_method method : {scan::plan_method::twostep, scan::plan_method::onestep,
                                                 scan::plan_method::localsearch, scan::plan_method::automatic}) {
                    CAPTURE(scan::to_string(method));
                    scan::plan_options opt;
                    opt.method = method;
                    opt.redundancy = k;
                    opt.closed_tour = closed;
                    const scan::plan p = scan::solve_plan(g, opt);
                    if (count == 0) {
                        CHECK(p.status == termination::infeasible);
                        continue;
                    }
                    ++cases;
                    REQUIRE_FALSE(p.standpoints.empty());
                    check_valid_plan(g, p, closed);
                    for (int f : g.fixed) CHECK(std::find(p.standpoints.begin(), p.standpoints.end(), f) != p.standpoints.end());
                    CHECK(after_pruning_k_edge_connected(g, p.standpoints, k));
                    CHECK(static_cast<int>(p.standpoints.size()) == count); // TwoStep's level 1 is exact here
                    CHECK(p.bound_standpoints >= count - 0.5);              // and proven, fixed ones counted
                    CHECK(p.bound_standpoints <= count + 1e-9);
                    CHECK(p.tour_length >= tour - 1e-9);
                    CHECK(p.bound_tour_length <= p.tour_length + 1e-9);
                    if (method == scan::plan_method::twostep) {
                        CHECK(p.optimal); // both levels proven: its tour is the best for its standpoints
                    } else if (method == scan::plan_method::localsearch) {
                        CHECK_FALSE(p.optimal);
                        CHECK(p.status == termination::feasible);
                    } else { // OneStep and auto prove the hierarchy's optimum
                        CHECK(p.optimal);
                        CHECK(p.status == termination::optimal);
                        CHECK(p.gap == doctest::Approx(0.0));
                        CHECK(p.tour_length == doctest::Approx(tour));
                        CHECK(p.bound_tour_length <= tour + 1e-9);
                        proven_onestep += method == scan::plan_method::onestep && p.optimal;
                    }
                }
            }
    }
    CHECK(cases >= 40); // most instances are feasible: the test compares something
    CHECK(proven_onestep >= 10);
}

TEST_CASE("count fixing leaves out no candidate or step of any plan within the count, by brute force") {
    // OneStep's level-1 reduced-cost fixing (scan/detail/count_fixing.hpp) on random grid scenes
    // with fixed standpoints, redundancy 1 and 2, both formulations: every covering, connected
    // (after-pruning-k-edge-connected) set of at most N* standpoints (and of at most N* + 1) holds
    // no excluded candidate and no excluded pair; the rule must exclude something somewhere.
    std::mt19937 rng(4242);
    long excluded_nodes = 0, excluded_pairs = 0, sets_checked = 0, fixings = 0;
    for (int instance = 0; instance < 10; ++instance) {
        auto g = grid_scene(random_rows(rng, 3, 5, 3 + instance % 3), instance % 2 == 0);
        if (instance % 3 != 2) g.fixed = {static_cast<int>(rng() % 12)};
        for (int k : {1, 2}) {
            const int count = brute_force_plan(g, k, true).first;
            if (count == 0) continue;
            for (bool paper : {false, true})
                for (int slack : {0, 1}) {
                    CAPTURE(instance);
                    CAPTURE(k);
                    CAPTURE(paper);
                    CAPTURE(slack);
                    scan::plan_options opt;
                    opt.redundancy = k;
                    opt.formulation = paper ? scan::plan_formulation::paper : scan::plan_formulation::standard;
                    const scan::detail::network_problem np = scan::detail::scene_network(g, opt);
                    const int max_free = count + slack - static_cast<int>(g.fixed.size());
                    const scan::detail::count_fixing fix = scan::detail::count_fixing_of(np, max_free, {});
                    if (!paper) REQUIRE_FALSE(fix.cost.empty()); // the paper's flow columns may leave no finite bound
                    if (fix.cost.empty()) continue;
                    ++fixings;
                    CHECK(fix.lp_bound <= count - static_cast<double>(g.fixed.size()) + 1e-6); // a lower bound
                    for (int v = 0; v < 12; ++v) excluded_nodes += fix.excludes(v);
                    for (int a = 0; a < 12; ++a)
                        for (int b = a + 1; b < 12; ++b) excluded_pairs += !fix.excludes(a) && !fix.excludes(b) && fix.excludes(a, b);
                    unsigned fixed_mask = 0;
                    for (int f : g.fixed) fixed_mask |= 1u << f;
                    for (unsigned mask = 1; mask < (1u << 12); ++mask) {
                        if (std::popcount(mask) > count + slack || (mask & fixed_mask) != fixed_mask) continue;
                        std::vector<int> chosen;
                        for (int v = 0; v < 12; ++v)
                            if (mask >> v & 1) chosen.push_back(v);
                        if (!covers(g, chosen) || !connected(g, chosen) || !after_pruning_k_edge_connected(g, chosen, k)) continue;
                        ++sets_checked;
                        for (int a : chosen) {
                            CHECK_FALSE(fix.excludes(a));
                            for (int b : chosen)
                                if (a < b) CHECK_FALSE(fix.excludes(a, b));
                        }
                    }
                }
        }
    }
    MESSAGE("count fixing: " << fixings << " fixings, " << excluded_nodes << " candidates and " << excluded_pairs << " further pairs excluded; "
                             << sets_checked << " feasible sets checked");
    CHECK(sets_checked > 0);
    CHECK(excluded_nodes > 0);
    CHECK(excluded_pairs > 0);
}

TEST_CASE("tour-level cuts never cut off a covering route, by brute force") {
    // scan::detail::tour_level_cuts (rooted subtour cuts y(delta(S)) >= 2 x_i, covering-tour cuts
    // y(delta(S)) >= 2 for S holding one coverage row and missing another) separated at random
    // fractional points with every source row tried: on random grid scenes, closed and open routes,
    // fixed standpoints in two of three, redundancy 1 and 2, every feasible set of 2 to N* + 1
    // standpoints and every route through it (each cycle, or each path from the depot) satisfies
    // every cut; both kinds occur, each cut off the point it came from.
    std::mt19937 rng(99);
    long rooted = 0, covering = 0, routes = 0;
    for_each_random_grid_case(rng, 8, [&](const geometry::scene_geometry& g, int k, bool closed) {
            const int count = brute_force_plan(g, k, closed).first;
            if (count == 0) return;
            scan::plan_options opt;
            opt.redundancy = k;
            const scan::detail::network_problem np = scan::detail::scene_network(g, opt);
            const int n = np.nodes;
            const scan::detail::tour_problem tp =
                every_pair_tour_problem(g, closed, count + 1 - static_cast<int>(g.fixed.size()), closed ? 2.0 : 1.0);
            const scan::detail::tour_model tm = scan::detail::build_tour_level(np, tp);
            graph::rooted_subtour_cuts sep = scan::detail::tour_level_cuts(np, tp, tm);
            sep.set_row_pair_limits(100000, 100000);
            sep.set_rooted_flows(100000);
            const auto num_vars = static_cast<std::size_t>(tm.m.num_vars());
            auto lhs_of = [](const mip::cut& c, const std::vector<double>& x) {
                double lhs = 0;
                for (std::size_t t = 0; t < c.index.size(); ++t) lhs += c.value[t] * x[c.index[t]];
                return lhs;
            };
            std::vector<mip::cut> cuts;
            for (int point = 0; point < 15; ++point) {
                const std::vector<double> x = random_degree_point(tm, rng, 0.15);
                mip::cut_sink sink;
                sep.separate(mip::separation_point{x, false, 0}, sink);
                for (const mip::cut& c : sink.cuts()) {
                    const double lhs = lhs_of(c, x);
                    CHECK((lhs > c.upper + 1e-9 || lhs < c.lower - 1e-9)); // violated where found
                    (c.upper == -1.0 ? covering : rooted) += 1;
                    cuts.push_back(c);
                }
            }
            // Every route of every feasible set, as an integral point of the tour level.
            std::map<std::pair<int, int>, int> edge_of;
            for (std::size_t e = 0; e < tm.local_edges.size(); ++e) {
                const auto [a, b] = tm.local_edges[e];
                edge_of[{std::min(a, b), std::max(a, b)}] = static_cast<int>(e);
            }
            unsigned fixed_mask = 0;
            for (int f : g.fixed) fixed_mask |= 1u << f;
            for (unsigned mask = 1; mask < (1u << 12); ++mask) {
                const int size = std::popcount(mask);
                if (size < 2 || size > std::min(count + 1, 6) || (mask & fixed_mask) != fixed_mask) continue;
                std::vector<int> chosen;
                for (int v = 0; v < 12; ++v)
                    if (mask >> v & 1) chosen.push_back(v);
                if (!covers(g, chosen) || !connected(g, chosen) || !after_pruning_k_edge_connected(g, chosen, k)) continue;
                std::vector<int> order = chosen; // closed: cycles from chosen[0]; open: every path
                do {
                    if (closed && order.front() != chosen.front()) break;
                    std::vector<double> x(num_vars, 0.0);
                    for (int v : chosen) x[tm.tour_var[tm.tour_id[v]].index()] = 1.0;
                    std::vector<int> cycle(order.begin(), order.end());
                    if (tp.depot) {
                        x[tm.tour_var.back().index()] = 1.0;
                        cycle.insert(cycle.begin(), n);
                    }
                    for (std::size_t s = 0; s < cycle.size(); ++s) {
                        const int a = tm.tour_id[cycle[s]], b = tm.tour_id[cycle[(s + 1) % cycle.size()]];
                        x[tm.y[edge_of.at({std::min(a, b), std::max(a, b)})].index()] += 1.0;
                    }
                    ++routes;
                    for (const mip::cut& c : cuts) {
                        const double lhs = lhs_of(c, x);
                        CHECK(lhs <= c.upper + 1e-9);
                        CHECK(lhs >= c.lower - 1e-9);
                    }
                } while (std::next_permutation(order.begin(), order.end()));
            }
    });
    MESSAGE("tour-level cuts: " << rooted << " rooted and " << covering << " covering-tour cuts checked on " << routes << " routes");
    CHECK(routes > 0);
    CHECK(rooted > 0);
    CHECK(covering > 0);
}

TEST_CASE("the tour level on a core of its edges reaches the brute-force optimum (pricing, final check, shores)") {
    // scan::detail::solve_tour_level_on_core from TwoStep's plan with one neighbour per node and
    // two edges priced in per round, so that the root prices edges in and the final reduced-cost
    // check has edges to judge: on random grid scenes, closed and open routes, fixed standpoints in two
    // of three, redundancy 1 and 2, its optimum is the brute-force shortest route over plans of
    // the fewest standpoints, and stopped after one node its bound stays below that optimum.
    // Every cut's recorded shore gives the coefficients the row has on the edges it was cut on.
    std::mt19937 rng(1234);
    long priced = 0, passes = 0, shores_checked = 0, stopped = 0, shorter = 0;
    for_each_random_grid_case(rng, 24, [&](const geometry::scene_geometry& g, int k, bool closed) {
            const auto [count, tour] = brute_force_plan(g, k, closed);
            if (count < 2) return;
            scan::plan_options opt;
            opt.redundancy = k;
            const scan::detail::network_problem np = scan::detail::scene_network(g, opt);
            const int n = np.nodes;
            const scan::detail::tour_problem tp = every_pair_tour_problem(
                g, closed, count - static_cast<int>(g.fixed.size()), closed && count == 2 ? 2.0 : 1.0);
            // The start: TwoStep's plan (the fewest standpoints, its own shortest route), as OneStep starts.
            scan::plan_options two;
            two.redundancy = k;
            two.closed_tour = closed;
            const scan::plan start = scan::solve_plan(g, two);
            REQUIRE(static_cast<int>(start.standpoints.size()) == count);
            shorter += start.tour_length > tour + 1e-6; // the core search must find other standpoints
            std::vector<int> cycle = start.standpoints;
            if (tp.depot) cycle.insert(cycle.begin(), n);
            for (int rounds : {0, 60}) { // without cut rounds the root is weak and the final check adds edges
                CAPTURE(rounds);
                scan::detail::tour_core_options co;
                co.neighbours = 1;
                co.price_batch = 2;
                co.root_rounds = rounds;
                scan::detail::tour_core_report rep;
                const scan::detail::level_result r = scan::detail::solve_tour_level_on_core(np, tp, cycle, {}, co, &rep);
                REQUIRE(r.status == termination::optimal);
                CHECK(r.objective == doctest::Approx(tour));
                CHECK(r.bound == doctest::Approx(tour));
                CHECK(r.root_bound <= tour + 1e-6);
                CHECK(static_cast<int>(r.chosen.size()) == count);
                priced += rep.priced;
                passes += rep.passes;
                scan::detail::level_options one_node;
                one_node.lim.node_limit = 1;
                const scan::detail::level_result s = scan::detail::solve_tour_level_on_core(np, tp, cycle, one_node, co);
                CHECK(s.bound <= tour + 1e-6);
                if (s.status != termination::optimal) ++stopped;
            }
            // Shores: at a random fractional point of the full edge set, each cut's
            // coefficient on every edge column is the one its shore gives.
            const scan::detail::tour_model tm = scan::detail::build_tour_level(np, tp);
            graph::rooted_subtour_cuts rooted = scan::detail::tour_level_cuts(np, tp, tm);
            graph::connectivity_separator subtour(static_cast<int>(tm.tour_var.size()), tm.local_edges,
                                                  columns_of(tm.tour_var), columns_of(tm.y), 2);
            std::vector<graph::edge_cut_shore> shores;
            rooted.record_shores(&shores);
            subtour.record_shores(&shores);
            const std::vector<double> x = random_degree_point(tm, rng, 0.2);
            mip::cut_sink sink;
            rooted.separate(mip::separation_point{x, false, 0}, sink);
            subtour.separate(mip::separation_point{x, false, 0}, sink);
            REQUIRE(shores.size() == sink.size());
            for (std::size_t i = 0; i < sink.size(); ++i) {
                std::map<int, double> coef;
                for (std::size_t t = 0; t < sink.cuts()[i].index.size(); ++t) coef[sink.cuts()[i].index[t]] += sink.cuts()[i].value[t];
                for (std::size_t e = 0; e < tm.y.size(); ++e) {
                    const auto [a, b] = tm.local_edges[e];
                    const auto it = coef.find(tm.y[e].index());
                    CHECK((it == coef.end() ? 0.0 : it->second) == shores[i].coefficient(a, b));
                    ++shores_checked;
                }
            }
    });
    MESSAGE("tour core: " << shorter << " optima shorter than the start; " << priced << " edges priced in over " << passes << " passes; " << stopped
                          << " one-node searches stopped; " << shores_checked << " shore coefficients checked");
    CHECK(shorter > 0);
    CHECK(priced > 0);
    CHECK(passes > 0);
    CHECK(shores_checked > 0);
}

TEST_CASE("is_network_plan agrees with the definition on every standpoint set (coverage, fixed, Definition 1)") {
    // Every subset of the 12 grid candidates, random rows, a fixed standpoint, k = 1, 2, 3.
    std::mt19937 rng(2412);
    int accepted[4] = {0, 0, 0, 0};
    for (int instance = 0; instance < 4; ++instance) {
        auto g = grid_scene(random_rows(rng, 2, 3, 4), instance % 2 == 0);
        g.fixed = {static_cast<int>(rng() % 12)};
        const int n = static_cast<int>(g.candidates.size());
        std::vector<std::vector<int>> adj(n);
        for (const auto& e : g.registrability) adj[e.p].push_back(e.q), adj[e.q].push_back(e.p);
        for (int k : {1, 2, 3}) {
            scan::plan_options opt;
            opt.redundancy = k;
            const auto np = scan::detail::scene_network(g, opt);
            for (int mask = 1; mask < (1 << n); ++mask) {
                std::vector<int> chosen;
                std::vector<char> on(n, 0);
                for (int v = 0; v < n; ++v)
                    if (mask >> v & 1) chosen.push_back(v), on[v] = 1;
                const bool expected = on[g.fixed[0]] && covers(g, chosen) && connected(g, chosen) &&
                                      after_pruning_k_edge_connected(g, chosen, np.redundancy);
                CAPTURE(instance);
                CAPTURE(k);
                CAPTURE(mask);
                CHECK(scan::detail::is_network_plan(np, adj, on) == expected);
                accepted[k] += expected ? 1 : 0;
            }
        }
    }
    CHECK(accepted[1] > accepted[2]); // the levels differ, so the check is exercised at each
    CHECK(accepted[2] > accepted[3]);
    CHECK(accepted[3] > 0);
}

TEST_CASE("count-keeping swaps: as many standpoints, still a plan, a route never longer, shorter on some scenes") {
    // From each brute-force plan of the fewest standpoints (as level 1 might return it), in its
    // best route: the swapped set is a plan of the same size, keeps the fixed standpoints, and its
    // exact route (brute force) is no longer; on some starts it is strictly shorter.
    std::mt19937 rng(1224);
    int starts = 0, shortened = 0;
    for_each_random_grid_case(rng, 6, [&](const geometry::scene_geometry& g, int k, bool closed) {
        const auto [count, best] = brute_force_plan(g, k, closed);
        if (count < 2) return;
        const int n = static_cast<int>(g.candidates.size());
        scan::plan_options opt;
        opt.redundancy = k;
        opt.closed_tour = closed;
        const auto np = scan::detail::scene_network(g, opt);
        std::vector<std::vector<int>> adj(n);
        for (auto [a, b] : np.registration) adj[a].push_back(b), adj[b].push_back(a);
        auto fixed_only = g;
        int here = 0; // starts from this case: the first 30 in mask order
        for (unsigned mask = 1; mask < (1u << n) && here < 30; ++mask) {
            if (std::popcount(mask) != count) continue;
            std::vector<int> chosen;
            std::vector<char> on(n, 0);
            for (int v = 0; v < n; ++v)
                if (mask >> v & 1) chosen.push_back(v), on[v] = 1;
            if (!scan::detail::is_network_plan(np, adj, on)) continue;
            // The exact route over exactly these standpoints: every one of them fixed.
            fixed_only.fixed = chosen;
            const double before = brute_force_plan(fixed_only, k, closed).second;
            const auto route = scan::detail::exact_route_over(g, chosen, opt);
            REQUIRE(route.tsp.status == termination::optimal);
            const auto swapped = scan::detail::shorter_route_by_swaps(
                np, route.order, closed, [&](int a, int b) { return g.routes(a, b); }, opt.lim);
            std::vector<int> set = swapped;
            std::sort(set.begin(), set.end());
            CHECK(std::adjacent_find(set.begin(), set.end()) == set.end());
            REQUIRE(static_cast<int>(set.size()) == count);
            for (int f : g.fixed) CHECK(std::binary_search(set.begin(), set.end(), f));
            CHECK(covers(g, set));
            CHECK(connected(g, set));
            CHECK(after_pruning_k_edge_connected(g, set, k));
            fixed_only.fixed = set;
            const double after = brute_force_plan(fixed_only, k, closed).second;
            CHECK(after <= before + 1e-9);
            CHECK(after >= best - 1e-9);
            ++starts, ++here;
            shortened += after < before - 1e-9 ? 1 : 0;
        }
    });
    CHECK(starts >= 50);
    CHECK(shortened > 0);
    MESSAGE(starts << " starts, " << shortened << " shortened");
}
