// Tests of graph/comb_separator.hpp: hand-built points with known violated combs (a blossom and a
// comb with a 3-node tooth that no blossom handle finds), and every comb found at random degree-2
// points checked against all tours (brute force, n <= 8) and violated where found.

#include <doctest/doctest.h>

#include <scanplan/graph/blossom_separator.hpp>
#include <scanplan/graph/comb_separator.hpp>

#include "../support/complete_graph.hpp"

#include <algorithm>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

using namespace scanplan;

namespace {

using test::add_cycle;
using test::all_edges;
using test::index_of;
using test::random_order;

/// x(delta(S)) at x over all edges of K_n.
double cut_value(int n, const std::vector<int>& S, const std::vector<double>& x) {
    std::vector<char> in(n, 0);
    for (int v : S) in[v] = 1;
    double s = 0.0;
    for (int u = 0; u < n; ++u)
        for (int v = u + 1; v < n; ++v)
            if (in[u] != in[v]) s += x[index_of(n, u, v)];
    return s;
}

/// Every tour of K_n (through node 0, each direction) as an edge vector: f(tour) for each.
template <class F>
void for_each_tour(int n, F f) {
    std::vector<int> perm(n - 1);
    std::iota(perm.begin(), perm.end(), 1);
    std::vector<double> tour(all_edges(n).size());
    do {
        std::fill(tour.begin(), tour.end(), 0.0);
        tour[index_of(n, 0, perm.front())] = tour[index_of(n, 0, perm.back())] = 1.0;
        for (int k = 0; k + 1 < n - 1; ++k) tour[index_of(n, perm[k], perm[k + 1])] = 1.0;
        f(tour);
    } while (std::next_permutation(perm.begin(), perm.end()));
}

/// The comb's >= form at x, from scratch: x(delta(H)) + sum x(delta(T_i)) - (3t + 1).
double comb_slack(int n, const graph::comb& c, const std::vector<double>& x) {
    double s = cut_value(n, c.handle, x);
    for (const auto& T : c.teeth) s += cut_value(n, T, x);
    return s - (3.0 * static_cast<double>(c.teeth.size()) + 1.0);
}

} // namespace

TEST_CASE("comb separator: two half triangles joined by three paths at 1 give the blossom comb") {
    // Triangles {0,1,2} and {3,4,5} at 1/2, paths 0-6-3, 1-7-4, 2-5 at 1 (n = 8): H = {0,1,2},
    // x(delta(H)) = 3, each tooth x(delta(T)) = 2: 3 + 6 = 9 < 10.
    const int n = 8;
    std::vector<double> x(all_edges(n).size(), 0.0);
    for (auto [u, v] : {std::pair{0, 1}, {1, 2}, {0, 2}, {3, 4}, {4, 5}, {3, 5}}) x[index_of(n, u, v)] = 0.5;
    for (auto [u, v] : {std::pair{0, 6}, {6, 3}, {1, 7}, {7, 4}, {2, 5}}) x[index_of(n, u, v)] = 1.0;
    graph::comb_separator sep(n, all_edges(n));
    mip::cut_sink sink;
    sep.separate({x, false, 0}, sink);
    REQUIRE(sink.size() >= 1);
    REQUIRE(sep.last_combs().size() == sink.size());
    bool triangle = false;
    for (std::size_t k = 0; k < sink.size(); ++k) {
        const graph::comb& c = sep.last_combs()[k];
        CHECK(graph::is_comb(n, c));
        CHECK(comb_slack(n, c, x) == doctest::Approx(-1.0));
        CHECK(sink.cuts()[k].activity(x) - sink.cuts()[k].upper == doctest::Approx(0.5)); // <= form: half of it
        if (c.handle == std::vector<int>{0, 1, 2} || c.handle == std::vector<int>{3, 4, 5}) triangle = true;
    }
    CHECK(triangle);
    CHECK(sep.stats().combs == static_cast<long long>(sink.size()));
}

TEST_CASE("comb separator: a tooth of three nodes with no edge at 1 leaving the handle (no blossom finds it)") {
    // Handle {0,1,2} at 1/2. Tooth {0, a=6, b=7}: 0-6, 0-7 at 1/2, 6-7 at 1, 6-3 and 7-3 at 1/2;
    // teeth {1,4}, {2,5} at 1; the triangle {3,4,5} at 1/2. Every degree is 2. The edges with
    // 0 < x < 1 form one component, so the blossom separator has no handle; the block {0,1,2}
    // with teeth {0,6,7}, {1,4}, {2,5}: x(delta(H)) = 3, cuts 2, 2, 2: 9 < 10.
    const int n = 8;
    std::vector<double> x(all_edges(n).size(), 0.0);
    for (auto [u, v] : {std::pair{0, 1}, {1, 2}, {0, 2}, {3, 4}, {4, 5}, {3, 5}, {0, 6}, {0, 7}, {6, 3}, {7, 3}})
        x[index_of(n, u, v)] = 0.5;
    for (auto [u, v] : {std::pair{6, 7}, {1, 4}, {2, 5}}) x[index_of(n, u, v)] = 1.0;
    for (int v = 0; v < n; ++v) {
        double deg = 0.0;
        for (int w = 0; w < n; ++w)
            if (w != v) deg += x[index_of(n, v, w)];
        REQUIRE(deg == doctest::Approx(2.0));
    }
    {
        graph::blossom_separator blossoms(n, all_edges(n));
        mip::cut_sink sink;
        blossoms.separate({x, false, 0}, sink);
        CHECK(sink.empty());
    }
    graph::comb_separator sep(n, all_edges(n));
    mip::cut_sink sink;
    sep.separate({x, false, 0}, sink);
    REQUIRE(!sink.empty());
    bool found = false;
    for (std::size_t k = 0; k < sink.size(); ++k) {
        const graph::comb& c = sep.last_combs()[k];
        CHECK(graph::is_comb(n, c));
        CHECK(comb_slack(n, c, x) < -0.5);
        if (c.handle == std::vector<int>{0, 1, 2}) {
            found = true;
            std::vector<std::vector<int>> teeth;
            for (auto T : c.teeth) {
                std::sort(T.begin(), T.end());
                teeth.push_back(T);
            }
            std::sort(teeth.begin(), teeth.end());
            CHECK(teeth == std::vector<std::vector<int>>{{0, 6, 7}, {1, 4}, {2, 5}});
            CHECK(comb_slack(n, c, x) == doctest::Approx(-1.0));
        }
    }
    CHECK(found);
    CHECK(sep.stats().grown_combs >= 1);
}

TEST_CASE("comb validity: is_comb rejects overlapping teeth, even counts, teeth inside or outside the handle") {
    const int n = 9;
    const graph::comb good{{0, 1, 2}, {{0, 3}, {1, 4}, {2, 5}}};
    CHECK(graph::is_comb(n, good));
    CHECK(!graph::is_comb(n, {{0, 1, 2}, {{0, 3}, {1, 3}, {2, 5}}}));          // overlap outside H
    CHECK(!graph::is_comb(n, {{0, 1, 2}, {{0, 3}, {0, 4}, {2, 5}}}));          // overlap inside H
    CHECK(!graph::is_comb(n, {{0, 1, 2, 6}, {{0, 3}, {1, 4}, {2, 5}, {6, 7}}})); // even
    CHECK(!graph::is_comb(n, {{0, 1, 2}, {{0, 3}, {1, 4}}}));                   // fewer than 3
    CHECK(!graph::is_comb(n, {{0, 1, 2}, {{0, 3}, {1, 4}, {5, 6}}}));          // a tooth misses H
    CHECK(!graph::is_comb(n, {{0, 1, 2, 3}, {{0, 3}, {1, 4}, {2, 5}}}));        // a tooth inside H
}

TEST_CASE("every comb found at random degree-2 points holds for every tour (brute force, n = 6..8)") {
    // Points: the two-triangle point with teeth of 1-paths, or with a tooth split into a 3-node
    // tooth (as in the test above), labels shuffled, mixed with a random tour (weight 0 to 0.3),
    // or mixtures of random 2-factors and tours. Every comb must hold at every tour, be a comb
    // (is_comb) and be violated at x (its >= form recomputed from scratch).
    std::mt19937 rng(5);
    int cuts = 0, grown = 0;
    for (int trial = 0; trial < 900; ++trial) {
        const int kind = trial % 3;
        const int n = kind == 1 ? 8 : 6 + static_cast<int>(rng() % 3);
        const auto e = all_edges(n);
        const std::vector<int> label = random_order(n, rng);
        std::vector<double> x(e.size(), 0.0);
        const double mix = 0.05 * static_cast<double>(rng() % 7); // 0 .. 0.3
        auto put = [&](int u, int v, double w) { x[index_of(n, label[u], label[v])] += w * (1.0 - mix); };
        if (kind == 0) {
            for (auto [u, v] : {std::pair{0, 1}, {1, 2}, {0, 2}, {3, 4}, {4, 5}, {3, 5}}) put(u, v, 0.5);
            std::vector<std::vector<int>> teeth = {{0}, {1}, {2}};
            for (int k = 6; k < n; ++k) teeth[rng() % 3].push_back(k);
            for (int t = 0; t < 3; ++t) {
                teeth[t].push_back(3 + t);
                for (std::size_t k = 0; k + 1 < teeth[t].size(); ++k) put(teeth[t][k], teeth[t][k + 1], 1.0);
            }
        } else if (kind == 1) {
            for (auto [u, v] : {std::pair{0, 1}, {1, 2}, {0, 2}, {3, 4}, {4, 5}, {3, 5}, {0, 6}, {0, 7}, {6, 3}, {7, 3}})
                put(u, v, 0.5);
            for (auto [u, v] : {std::pair{6, 7}, {1, 4}, {2, 5}}) put(u, v, 1.0);
        }
        if (kind != 2) {
            const std::vector<int> perm = random_order(n, rng);
            add_cycle(n, perm, mix, x);
        } else {
            const int parts = 2 + static_cast<int>(rng() % 3);
            for (int f = 0; f < parts; ++f) {
                const std::vector<int> perm = random_order(n, rng);
                if (rng() % 2 == 0) add_cycle(n, perm, 1.0 / parts, x);
                else {
                    add_cycle(n, std::vector<int>(perm.begin(), perm.begin() + 3), 1.0 / parts, x);
                    add_cycle(n, std::vector<int>(perm.begin() + 3, perm.end()), 1.0 / parts, x);
                }
            }
        }
        graph::comb_separator sep(n, e);
        mip::cut_sink sink;
        sep.separate({x, false, 0}, sink);
        REQUIRE(sep.last_combs().size() == sink.size());
        if (sink.empty()) continue;
        for_each_tour(n, [&](const std::vector<double>& tour) {
            for (const mip::cut& c : sink.cuts()) REQUIRE(c.activity(tour) <= c.upper + 1e-9);
            for (const graph::comb& c : sep.last_combs()) REQUIRE(comb_slack(n, c, tour) >= -1e-9);
        });
        for (std::size_t k = 0; k < sink.size(); ++k) {
            const graph::comb& c = sep.last_combs()[k];
            ++cuts;
            CHECK(graph::is_comb(n, c));
            CHECK(comb_slack(n, c, x) < -1e-6); // violated where found (>= form)
            CHECK(sink.cuts()[k].activity(x) > sink.cuts()[k].upper + tolerances{}.cut_violation);
            if (std::any_of(c.teeth.begin(), c.teeth.end(), [](const auto& T) { return T.size() > 2; })) ++grown;
        }
    }
    CHECK(cuts > 300);
    CHECK(grown > 50);
}

TEST_CASE("comb separator: set_max_depth(0) separates at the root only") {
    const int n = 8;
    std::vector<double> x(all_edges(n).size(), 0.0);
    for (auto [u, v] : {std::pair{0, 1}, {1, 2}, {0, 2}, {3, 4}, {4, 5}, {3, 5}}) x[index_of(n, u, v)] = 0.5;
    for (auto [u, v] : {std::pair{0, 6}, {6, 3}, {1, 7}, {7, 4}, {2, 5}}) x[index_of(n, u, v)] = 1.0;
    graph::comb_separator sep(n, all_edges(n));
    sep.set_max_depth(0);
    mip::cut_sink deep, root;
    sep.separate({x, false, 1}, deep);
    CHECK(deep.empty());
    sep.separate({x, false, 0}, root);
    CHECK(!root.empty());
    CHECK(sep.stats().calls == 1);
}
