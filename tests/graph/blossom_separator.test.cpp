// Tests of graph/blossom_separator.hpp: the classic violated 2-matching point by hand, and
// every cut found at random degree-2 points checked against all tours (brute force).

#include <doctest/doctest.h>

#include <scanplan/graph/blossom_separator.hpp>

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

} // namespace

TEST_CASE("blossom separator: two half triangles joined by three edges at 1 give the blossom with |H| = 3") {
    // Handle {0,1,2} with its edges at 1/2, teeth 03, 14, 25 at 1, and the other triangle at 1/2:
    // x(E(H)) + x(T) = 1.5 + 3 = 4.5 > |H| + 1 = 4 (every subtour cut holds: the support is 2-connected).
    const int n = 6;
    std::vector<double> x(all_edges(n).size(), 0.0);
    for (auto [u, v] : {std::pair{0, 1}, {1, 2}, {0, 2}, {3, 4}, {4, 5}, {3, 5}}) x[index_of(n, u, v)] = 0.5;
    for (auto [u, v] : {std::pair{0, 3}, {1, 4}, {2, 5}}) x[index_of(n, u, v)] = 1.0;
    graph::blossom_separator sep(n, all_edges(n));
    mip::cut_sink sink;
    sep.separate({x, false, 0}, sink);
    REQUIRE(sink.size() == 2); // one handle each triangle
    for (const mip::cut& c : sink.cuts()) {
        CHECK(c.upper == doctest::Approx(4.0));
        CHECK(c.activity(x) == doctest::Approx(4.5));
        CHECK(c.index.size() == 6);
    }
}

TEST_CASE("blossom separator: teeth below 1 (x = 0.9) are found through the handles of edges strictly inside (0.1, 0.9)") {
    // The triangles at 1/2, the teeth 03, 14, 25 at 0.9 and the cross edges 04, 15, 23 at 0.1 (every
    // degree 2): every edge is fractional, so the components of 0 < x < 1 are all six nodes and
    // give no blossom; those of 0.1 < x < 0.9 are the triangles, and x(E(H)) + x(T) =
    // 1.5 + 2.7 = 4.2 > |H| + 1 = 4.
    const int n = 6;
    std::vector<double> x(all_edges(n).size(), 0.0);
    for (auto [u, v] : {std::pair{0, 1}, {1, 2}, {0, 2}, {3, 4}, {4, 5}, {3, 5}}) x[index_of(n, u, v)] = 0.5;
    for (auto [u, v] : {std::pair{0, 3}, {1, 4}, {2, 5}}) x[index_of(n, u, v)] = 0.9;
    for (auto [u, v] : {std::pair{0, 4}, {1, 5}, {2, 3}}) x[index_of(n, u, v)] = 0.1;
    graph::blossom_separator sep(n, all_edges(n));
    mip::cut_sink sink;
    sep.separate({x, false, 0}, sink);
    REQUIRE(sink.size() == 2);
    for (const mip::cut& c : sink.cuts()) {
        CHECK(c.upper == doctest::Approx(4.0));
        CHECK(c.activity(x) == doctest::Approx(4.2));
    }
}

TEST_CASE("blossom separator: four teeth are made odd, never used as they are") {
    // Handle 0-1-2-3 (a cycle at 1/2), teeth 04, 15, 26, 37 at 1, the outer cycle 4-5-6-7 at 1/2.
    // With all four teeth, 2 + 4 = 6 > 4 + 3/2, but that inequality is not valid (the tour
    // 0-4-5-1-2-6-7-3 has 6 on it); three teeth give 2 + 3 = 5 <= 4 + 1, no cut; nor does any
    // other handle here.
    const int n = 8;
    std::vector<double> x(all_edges(n).size(), 0.0);
    for (auto [u, v] : {std::pair{0, 1}, {1, 2}, {2, 3}, {0, 3}, {4, 5}, {5, 6}, {6, 7}, {4, 7}}) x[index_of(n, u, v)] = 0.5;
    for (auto [u, v] : {std::pair{0, 4}, {1, 5}, {2, 6}, {3, 7}}) x[index_of(n, u, v)] = 1.0;
    graph::blossom_separator sep(n, all_edges(n));
    mip::cut_sink sink;
    sep.separate({x, false, 0}, sink);
    CHECK(sink.empty());
}

TEST_CASE("every blossom cut at random degree-2 points holds for every tour (brute force, n = 6..9)") {
    // Points: the two-triangle blossom point with 0..3 extra nodes on its teeth (paths of edges at
    // 1), labels shuffled, mixed with a random tour (weight 0 to 0.3, so that teeth fall below 1),
    // or mixtures of random 2-factors. Every cut found must hold at every tour and be violated.
    std::mt19937 rng(99);
    int cuts = 0, teeth_below_one = 0;
    for (int trial = 0; trial < 1200; ++trial) {
        const int extra = static_cast<int>(rng() % 4), n = 6 + extra;
        const auto e = all_edges(n);
        const std::vector<int> label = random_order(n, rng);
        std::vector<double> x(e.size(), 0.0);
        if (trial % 4 != 3) {
            const double mix = 0.05 * static_cast<double>(rng() % 7); // 0 .. 0.3
            for (auto [u, v] : {std::pair{0, 1}, {1, 2}, {0, 2}, {3, 4}, {4, 5}, {3, 5}})
                x[index_of(n, label[u], label[v])] += 0.5 * (1.0 - mix);
            std::vector<std::vector<int>> teeth = {{0}, {1}, {2}};
            for (int k = 0; k < extra; ++k) teeth[rng() % 3].push_back(6 + k);
            for (int t = 0; t < 3; ++t) {
                teeth[t].push_back(3 + t);
                for (std::size_t k = 0; k + 1 < teeth[t].size(); ++k)
                    x[index_of(n, label[teeth[t][k]], label[teeth[t][k + 1]])] += 1.0 - mix;
            }
            const std::vector<int> perm = random_order(n, rng);
            add_cycle(n, perm, mix, x);
        } else {
            const int parts = 2 + static_cast<int>(rng() % 3);
            for (int f = 0; f < parts; ++f) { // a tour or two cycles of >= 3 nodes
                const std::vector<int> perm = random_order(n, rng);
                if (n < 6 || rng() % 2 == 0) {
                    add_cycle(n, perm, 1.0 / parts, x);
                } else {
                    const int split = 3 + static_cast<int>(rng() % static_cast<unsigned>(n - 5));
                    add_cycle(n, std::vector<int>(perm.begin(), perm.begin() + split), 1.0 / parts, x);
                    add_cycle(n, std::vector<int>(perm.begin() + split, perm.end()), 1.0 / parts, x);
                }
            }
        }
        graph::blossom_separator sep(n, e);
        mip::cut_sink sink;
        sep.separate({x, false, 0}, sink);
        if (sink.empty()) continue;
        std::vector<int> perm(n - 1);
        std::iota(perm.begin(), perm.end(), 1);
        std::vector<double> tour(e.size());
        do { // every tour through node 0 (each direction: harmless)
            std::fill(tour.begin(), tour.end(), 0.0);
            tour[index_of(n, 0, perm.front())] = tour[index_of(n, 0, perm.back())] = 1.0;
            for (int k = 0; k + 1 < n - 1; ++k) tour[index_of(n, perm[k], perm[k + 1])] = 1.0;
            for (const mip::cut& c : sink.cuts()) REQUIRE(c.activity(tour) <= c.upper + 1e-9);
        } while (std::next_permutation(perm.begin(), perm.end()));
        for (const mip::cut& c : sink.cuts()) {
            ++cuts;
            CHECK(c.activity(x) > c.upper + tolerances{}.cut_violation); // violated where found
            if (std::any_of(c.index.begin(), c.index.end(), [&](int k) { return x[k] > 0.6 && x[k] < 1.0 - 1e-9; }))
                ++teeth_below_one;
        }
    }
    CHECK(cuts > 500);
    CHECK(teeth_below_one > 100);
}
