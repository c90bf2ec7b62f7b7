// Tests of graph/lin_kernighan.hpp: Chained LK gives a permutation whose length is recomputed
// exactly, never longer than its start and never below the optimum (TSPLIB optima, Held-Karp);
// solve_tsp with it (and with block combs) proves TSPLIB optima.
#include <doctest/doctest.h>

#include <scanplan/graph/lin_kernighan.hpp>
#include <scanplan/graph/tsp.hpp>
#include <scanplan/io/tsplib.hpp>

#include "../support/known_answers.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

using namespace scanplan;

namespace {

bool is_permutation_of_n(std::vector<int> t, int n) {
    if (static_cast<int>(t.size()) != n) return false;
    std::sort(t.begin(), t.end());
    for (int k = 0; k < n; ++k)
        if (t[k] != k) return false;
    return true;
}

/// Held-Karp dynamic programme: the optimal closed tour length over n <= 12 cities.
template <class Distance>
double held_karp(int n, const Distance& d) {
    const int full = 1 << (n - 1); // subsets of cities 1..n-1
    std::vector<double> f(static_cast<std::size_t>(full) * n, std::numeric_limits<double>::infinity());
    for (int j = 1; j < n; ++j) f[(1u << (j - 1)) * n + j] = d(0, j);
    for (int S = 1; S < full; ++S)
        for (int j = 1; j < n; ++j) {
            if (!(S & (1 << (j - 1)))) continue;
            const double base = f[static_cast<std::size_t>(S) * n + j];
            if (!std::isfinite(base)) continue;
            for (int k = 1; k < n; ++k) {
                if (S & (1 << (k - 1))) continue;
                const int T = S | (1 << (k - 1));
                double& to = f[static_cast<std::size_t>(T) * n + k];
                to = std::min(to, base + d(j, k));
            }
        }
    double best = std::numeric_limits<double>::infinity();
    for (int j = 1; j < n; ++j) best = std::min(best, f[static_cast<std::size_t>(full - 1) * n + j] + d(j, 0));
    return best;
}

void check_tsplib_reaches_optimum(const std::string& name, int kicks) {
    const auto optima = test::known_optima("tsplib/");
    const std::string file = "tsplib/" + name + ".tsp";
    REQUIRE(optima.count(file) == 1);
    const double optimum = optima.at(file);
    const io::tsp_instance inst = io::read_tsplib(test::data_path(file));
    const int n = inst.dimension;
    const auto d = [&inst](int i, int j) { return static_cast<double>(inst.distance(i, j)); };
    std::vector<int> tour(n);
    std::iota(tour.begin(), tour.end(), 0); // the file order: a poor start
    const double start = graph::tour_length(tour, d);
    int good_tours = 0;
    const double len = graph::chained_lin_kernighan(tour, d, kicks, 7u, {}, 0.0,
                                                    [&](const std::vector<int>& t) {
                                                        CHECK(is_permutation_of_n(t, n));
                                                        ++good_tours;
                                                    });
    REQUIRE(is_permutation_of_n(tour, n));
    CHECK(static_cast<double>(inst.tour_length(tour)) == len); // the returned length is the tour's
    CHECK(len <= start);
    CHECK(len >= optimum); // below the optimum would be a length bug
    CHECK(len == optimum); // reached within the kicks for this seed
    CHECK(good_tours >= 1);
}

} // namespace

TEST_CASE("Chained LK reaches the optimum of ulysses16 (GEO)") { check_tsplib_reaches_optimum("ulysses16", 50); }
TEST_CASE("Chained LK reaches the optimum of berlin52") { check_tsplib_reaches_optimum("berlin52", 200); }
TEST_CASE("Chained LK reaches the optimum of st70") { check_tsplib_reaches_optimum("st70", 500); }
TEST_CASE("Chained LK reaches the optimum of kroA100") { check_tsplib_reaches_optimum("kroA100", 2000); }

TEST_CASE("LK alone: a local optimum no longer than its start, a permutation") {
    const io::tsp_instance inst = io::read_tsplib(test::data_path("tsplib/kroA100.tsp"));
    const int n = inst.dimension;
    const auto d = [&inst](int i, int j) { return static_cast<double>(inst.distance(i, j)); };
    std::mt19937 rng(3);
    const auto near = graph::nearest_cities(n, d, 8);
    std::vector<int> all(n);
    std::iota(all.begin(), all.end(), 0);
    for (int trial = 0; trial < 10; ++trial) {
        std::vector<int> tour(n);
        std::iota(tour.begin(), tour.end(), 0);
        std::shuffle(tour.begin(), tour.end(), rng);
        const double start = graph::tour_length(tour, d);
        graph::lin_kernighan_around(tour, d, near, all);
        REQUIRE(is_permutation_of_n(tour, n));
        const double len = graph::tour_length(tour, d);
        CHECK(len < start);
        CHECK(len >= 21282.0);
        // LK from a random tour lands within a few per cent of the optimum (2-opt alone: ~5-10 %).
        CHECK(len <= 1.06 * 21282.0);
        // Again from every city: don't-look bits only approximate a local optimum (a move elsewhere
        // can open one at a city already looked at), so it may gain more, never lose.
        std::vector<int> again = tour;
        graph::lin_kernighan_around(again, d, near, all);
        REQUIRE(is_permutation_of_n(again, n));
        CHECK(graph::tour_length(again, d) <= len);
    }
}

TEST_CASE("Chained LK on random Euclidean instances of 8-10 cities: never below the Held-Karp optimum") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> coord(0.0, 100.0);
    int reached = 0, total = 0;
    for (int n = 8; n <= 10; ++n)
        for (int rep = 0; rep < 20; ++rep) {
            std::vector<double> xs(n), ys(n);
            for (int i = 0; i < n; ++i) xs[i] = coord(rng), ys[i] = coord(rng);
            // Rounded Euclidean distances (TSPLIB EUC_2D), so lengths compare exactly.
            const auto d = [&](int i, int j) { return std::round(std::hypot(xs[i] - xs[j], ys[i] - ys[j])); };
            const double opt = held_karp(n, d);
            std::vector<int> tour(n);
            std::iota(tour.begin(), tour.end(), 0);
            std::shuffle(tour.begin(), tour.end(), rng);
            const double start = graph::tour_length(tour, d);
            const double len = graph::chained_lin_kernighan(tour, d, 30, static_cast<std::uint32_t>(rep), {}, 0.0, {}, {}, n - 1);
            REQUIRE(is_permutation_of_n(tour, n));
            CHECK(graph::tour_length(tour, d) == len);
            CHECK(len <= start);
            CHECK(len >= opt);
            ++total;
            if (len == opt) ++reached;
        }
    // Thirty kicks on at most ten cities find the optimum nearly always.
    CHECK(reached >= total - 2);
}

TEST_CASE("solve_tsp with the Chained LK start tour (and with block combs) proves the TSPLIB optima") {
    const auto optima = test::known_optima("tsplib/");
    for (const std::string name : {"berlin52", "kroA100", "ch130"})
        for (int combs = 0; combs < 2; ++combs) {
            CAPTURE(name);
            CAPTURE(combs);
            const std::string file = "tsplib/" + name + ".tsp";
            const io::tsp_instance inst = io::read_tsplib(test::data_path(file));
            const auto d = [&inst](int i, int j) { return static_cast<double>(inst.distance(i, j)); };
            graph::tsp_options opt;
            opt.lin_kernighan = true;
            opt.combs = combs == 1;
            const graph::tsp_result r = graph::solve_tsp(inst.dimension, d, opt);
            REQUIRE(r.status == termination::optimal);
            REQUIRE(is_permutation_of_n(r.tour, inst.dimension));
            CHECK(inst.tour_length(r.tour) == static_cast<long long>(optima.at(file)));
            CHECK(r.bound == doctest::Approx(optima.at(file)));
            CHECK(r.start_length >= optima.at(file));
            CHECK(r.cut_root_bound <= optima.at(file) + 1e-6);
            if (!opt.combs) CHECK(r.combs == 0);
        }
}
