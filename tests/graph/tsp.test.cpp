// Tests of graph/tsp.hpp and graph/tour_heuristics.hpp: TSPLIB instances to
// their published optimal lengths with a valid tour, and hand-checked heuristics.
#include <doctest/doctest.h>

#include <scanplan/graph/tsp.hpp>
#include <scanplan/io/tsplib.hpp>

#include "../support/known_answers.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

using namespace scanplan;

namespace {

void check_tsplib(const std::string& name) {
    const auto optima = test::known_optima("tsplib/");
    const std::string file = "tsplib/" + name + ".tsp";
    REQUIRE(optima.count(file) == 1);
    const io::tsp_instance inst = io::read_tsplib(test::data_path(file));
    const auto d = [&inst](int i, int j) { return static_cast<double>(inst.distance(i, j)); };
    const graph::tsp_result r = graph::solve_tsp(inst.dimension, d);
    REQUIRE(r.status == termination::optimal);
    // A valid tour: a permutation of all cities (tour_length throws otherwise).
    REQUIRE(static_cast<int>(r.tour.size()) == inst.dimension);
    std::vector<int> sorted = r.tour;
    std::sort(sorted.begin(), sorted.end());
    for (int k = 0; k < inst.dimension; ++k) CHECK(sorted[k] == k);
    CHECK(inst.tour_length(r.tour) == static_cast<long long>(optima.at(file)));
    CHECK(r.length == doctest::Approx(optima.at(file)));
    CHECK(r.bound == doctest::Approx(optima.at(file)));
    CHECK(r.root_bound <= optima.at(file) + 1e-6);
}

} // namespace

TEST_CASE("TSPLIB ulysses16 (GEO)") { check_tsplib("ulysses16"); }
TEST_CASE("TSPLIB att48 (ATT)") { check_tsplib("att48"); }
TEST_CASE("TSPLIB berlin52") { check_tsplib("berlin52"); }
TEST_CASE("TSPLIB st70") { check_tsplib("st70"); }
TEST_CASE("TSPLIB eil76") { check_tsplib("eil76"); }
TEST_CASE("TSPLIB kroA100") { check_tsplib("kroA100"); }
TEST_CASE("TSPLIB ch130") { check_tsplib("ch130"); }
TEST_SUITE("long") {
    TEST_CASE("TSPLIB kroA200") { check_tsplib("kroA200"); }
    // The larger TSPLIB instances (bench/tsp times them): those proven within
    // 120 s in a probe here (gil262 89 s, a280 13 s, pr264 5 s). No test for
    // lin318, rd400, pcb442, d493: not proven within 120 s in that probe
    // (lin318 in 27 s in bench/tsp's run, so not reliably); bench/README.md.
    TEST_CASE("TSPLIB gil262") { check_tsplib("gil262"); }
    TEST_CASE("TSPLIB pr264") { check_tsplib("pr264"); }
    TEST_CASE("TSPLIB a280") { check_tsplib("a280"); }
}

TEST_CASE("2-opt removes a crossing and Or-opt moves a stray city") {
    // Unit square visited 0,2,1,3 crosses itself (length 2 + 2 sqrt 2); optimum 4.
    const double px[] = {0, 1, 1, 0}, py[] = {0, 0, 1, 1};
    const auto d = [&](int i, int j) { return std::hypot(px[i] - px[j], py[i] - py[j]); };
    std::vector<int> tour = {0, 2, 1, 3};
    CHECK(graph::tour_length(tour, d) == doctest::Approx(2 + 2 * std::sqrt(2.0)));
    CHECK(graph::improve_tour(tour, d) == doctest::Approx(4.0));
    // Cities on a line 0..5 with city 5 visited between 1 and 2: optimum is 2 * 5 = 10.
    const auto line = [](int i, int j) { return std::abs(double(i - j)); };
    std::vector<int> t2 = {0, 1, 5, 2, 3, 4};
    CHECK(graph::tour_length(t2, line) == doctest::Approx(1 + 4 + 3 + 1 + 1 + 4));
    CHECK(graph::improve_tour(t2, line) == doctest::Approx(10.0));
}

TEST_CASE("solve_tsp with a one-neighbour core prices edges in and proves the brute-force optimum") {
    // Random 9-city instances, integral (rounded) and fractional Euclidean costs. With
    // core_neighbours = 1 the core is each city's nearest neighbour plus the heuristic
    // tour, so the root LP must price edges in (new variables in the degree and cut
    // rows) and the final reduced-cost check must hold against every edge left out.
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> coord(0, 100);
    int priced = 0;
    for (int seed = 0; seed < 12; ++seed) {
        CAPTURE(seed);
        const int n = 9;
        std::vector<double> px(n), py(n);
        for (int i = 0; i < n; ++i) px[i] = coord(rng), py[i] = coord(rng);
        const bool integral = seed % 2 == 0;
        const auto d = [&](int i, int j) {
            const double e = std::hypot(px[i] - px[j], py[i] - py[j]);
            return integral ? std::round(e) : e;
        };
        std::vector<int> perm(n - 1);
        std::iota(perm.begin(), perm.end(), 1);
        double best = 1e300;
        do {
            double len = d(0, perm.front()) + d(perm.back(), 0);
            for (int k = 0; k + 1 < n - 1; ++k) len += d(perm[k], perm[k + 1]);
            best = std::min(best, len);
        } while (std::next_permutation(perm.begin(), perm.end()));
        // With the early join (edges that could improve the start tour join before the
        // search) and without it (then only the final check brings them in), and from a
        // start tour without iterated local search (a poorer start, more edges to check).
        for (const bool early : {true, false})
            for (const int kicks : {20, 0}) {
                CAPTURE(early);
                CAPTURE(kicks);
                graph::tsp_options opt;
                opt.core_neighbours = 1;
                opt.early_join_share = early ? 1e9 : 0.0;
                opt.kicks_per_city = kicks;
                const graph::tsp_result r = graph::solve_tsp(n, d, opt);
                REQUIRE(r.status == termination::optimal);
                REQUIRE(static_cast<int>(r.tour.size()) == n);
                CHECK(r.length == doctest::Approx(best));
                CHECK(graph::tour_length(r.tour, d) == doctest::Approx(best));
                CHECK(r.bound == doctest::Approx(best));
                CHECK(r.root_bound <= best + 1e-6);
                CHECK(r.core_edges >= n);
                CHECK(r.core_edges <= n * (n - 1) / 2);
                CHECK(r.priced_edges <= r.core_edges);
                CHECK(r.nodes >= 1);
                if (!early) CHECK(r.early_edges == 0);
                priced += r.priced_edges;
            }
    }
    CHECK(priced > 0);
}

TEST_CASE("solve_tsp proves kroA100 with the early join of edges and with the final check growing the core") {
    // From a plain start tour (no kicks) the root's reduced costs name edges that could
    // improve it: with the early join they enter before the search, without it the first
    // search's optimum fails the check and the core grows. Both must prove 21282.
    const auto optima = test::known_optima("tsplib/");
    const io::tsp_instance inst = io::read_tsplib(test::data_path("tsplib/kroA100.tsp"));
    const auto d = [&inst](int i, int j) { return static_cast<double>(inst.distance(i, j)); };
    for (const bool early : {true, false}) {
        CAPTURE(early);
        graph::tsp_options opt;
        opt.kicks_per_city = 0;
        opt.early_join_share = early ? 1e9 : 0.0;
        const graph::tsp_result r = graph::solve_tsp(inst.dimension, d, opt);
        REQUIRE(r.status == termination::optimal);
        CHECK(inst.tour_length(r.tour) == static_cast<long long>(optima.at("tsplib/kroA100.tsp")));
        CHECK(r.bound == doctest::Approx(optima.at("tsplib/kroA100.tsp")));
        if (early) {
            CHECK(r.early_edges > 0);
        } else {
            CHECK(r.early_edges == 0);
            CHECK(r.passes > 1);
        }
    }
}

TEST_CASE("iterated local search: a permutation never longer than its start, the known optimum of st70 and eil76") {
    for (const char* name : {"st70", "eil76"}) {
        CAPTURE(name);
        const auto optima = test::known_optima("tsplib/");
        const std::string file = std::string("tsplib/") + name + ".tsp";
        const io::tsp_instance inst = io::read_tsplib(test::data_path(file));
        const auto d = [&inst](int i, int j) { return static_cast<double>(inst.distance(i, j)); };
        const int n = inst.dimension;
        std::vector<int> tour = graph::nearest_neighbour_tour(n, d, 0);
        const double start = graph::tour_length(tour, d);
        int good = 0;
        const double len = graph::iterated_local_search(tour, d, 50 * n, 1u, {}, 0.01, [&](const std::vector<int>& t) {
            ++good;
            CHECK(static_cast<int>(t.size()) == n);
        });
        std::vector<int> sorted = tour;
        std::sort(sorted.begin(), sorted.end());
        for (int k = 0; k < n; ++k) REQUIRE(sorted[k] == k);
        CHECK(len == doctest::Approx(graph::tour_length(tour, d)));
        CHECK(len <= start);
        CHECK(good > 0);
        CHECK(len == doctest::Approx(optima.at(file))); // reached within 50 n kicks (seed 1)
    }
}

TEST_CASE("solve_tsp stopped early reports a bound below the known optimum (kroA100, 3 nodes)") {
    // Stopped by a node limit, the branch-and-cut's bound holds only for tours inside
    // the core; the bound reported is the smaller of it and the root bound plus the
    // least reduced cost of an edge left out, and must not pass the optimum 21282.
    const auto optima = test::known_optima("tsplib/");
    const io::tsp_instance inst = io::read_tsplib(test::data_path("tsplib/kroA100.tsp"));
    const auto d = [&inst](int i, int j) { return static_cast<double>(inst.distance(i, j)); };
    graph::tsp_options opt;
    opt.lim.node_limit = 3;
    opt.combs = false; // with the root's block combs kroA100 is proven within 3 nodes
    const graph::tsp_result r = graph::solve_tsp(inst.dimension, d, opt);
    REQUIRE(r.status == termination::node_limit);
    CHECK(r.bound <= optima.at("tsplib/kroA100.tsp") + 1e-6);
    CHECK(r.bound >= r.root_bound - 1e-6 * r.root_bound);
    CHECK(r.length >= optima.at("tsplib/kroA100.tsp") - 1e-6);
}
