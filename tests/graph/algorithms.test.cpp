// Tests of graph/algorithms.hpp: components, Stoer-Wagner global minimum cut,
// s-t minimum cut and bridges on small graphs with hand-computed answers.
#include <doctest/doctest.h>

#include <scanplan/graph/algorithms.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

using namespace scanplan;
using graph::weighted_edge;

namespace {

/// A small linear congruential generator: rnd(m) in 0..m-1, the same sequence everywhere.
struct lcg {
    unsigned s;
    int operator()(int m) {
        s = s * 1103515245u + 12345u;
        return static_cast<int>((s >> 16) % static_cast<unsigned>(m));
    }
};

/// Does a path join 0 and t in the graph without the nodes of mask `blocked`?
bool joined_without(int n, const std::vector<std::pair<int, int>>& e, unsigned blocked, int t) {
    std::vector<char> seen(static_cast<std::size_t>(n), 0);
    std::vector<int> queue{0};
    seen[0] = 1;
    for (std::size_t h = 0; h < queue.size(); ++h)
        for (const auto& [a, b] : e) {
            const int o = a == queue[h] ? b : b == queue[h] ? a : -1;
            if (o >= 0 && !seen[o] && !(blocked >> o & 1u)) seen[o] = 1, queue.push_back(o);
        }
    return seen[t] != 0;
}

} // namespace

TEST_CASE("graph components of a known graph, by threshold") {
    const std::vector<weighted_edge> e = {{0, 1, 1.0}, {1, 2, 1.0}, {3, 4, 1.0}, {4, 5, 0.2}, {6, 6, 1.0}};
    const auto c = graph::components(7, e, 0.5);
    REQUIRE(c.size() == 4);
    CHECK(c[0] == std::vector<int>{0, 1, 2});
    CHECK(c[1] == std::vector<int>{3, 4});
    CHECK(c[2] == std::vector<int>{5});
    CHECK(c[3] == std::vector<int>{6});
    const auto c2 = graph::components(7, e, 0.1);
    REQUIRE(c2.size() == 3);
    CHECK(c2[1] == std::vector<int>{3, 4, 5});
    CHECK(graph::components(3, {}, 0.0).size() == 3);
    CHECK(graph::components(0, {}, 0.0).empty());
    const std::vector<weighted_edge> bad = {{0, 3, 1.0}};
    CHECK_THROWS_AS(graph::components(3, bad, 0.0), scanplan::invalid_argument);
}

TEST_CASE("graph global minimum cut: two triangles joined by an edge of weight 0.5") {
    const std::vector<weighted_edge> e = {{0, 1, 1}, {1, 2, 1}, {0, 2, 1}, {3, 4, 1}, {4, 5, 1}, {3, 5, 1}, {2, 3, 0.5}};
    const auto c = graph::global_min_cut(6, e);
    CHECK(c.value == doctest::Approx(0.5));
    CHECK(c.side == std::vector<int>{3, 4, 5});
}

TEST_CASE("graph global minimum cut: weighted cycle, parallel edges, disconnected graph") {
    // Cycle 0-1-2-3-0 with weights 1, 2, 3, 4: the lightest pair of edges at one node is {1} (1 + 2).
    const std::vector<weighted_edge> cyc = {{0, 1, 1}, {1, 2, 2}, {2, 3, 3}, {3, 0, 4}};
    const auto c = graph::global_min_cut(4, cyc);
    CHECK(c.value == doctest::Approx(3.0));
    CHECK(c.side == std::vector<int>{1});
    // Parallel edges add up.
    const std::vector<weighted_edge> par = {{0, 1, 1}, {0, 1, 1}};
    CHECK(graph::global_min_cut(2, par).value == doctest::Approx(2.0));
    // Disconnected: value 0, the side is everything outside node 0's component.
    const std::vector<weighted_edge> dis = {{0, 1, 1}, {2, 3, 1}};
    const auto d = graph::global_min_cut(5, dis);
    CHECK(d.value == 0.0);
    CHECK(d.side == std::vector<int>{2, 3, 4});
    CHECK_THROWS_AS(graph::global_min_cut(1, {}), scanplan::invalid_argument);
    const std::vector<weighted_edge> neg = {{0, 1, -1}};
    CHECK_THROWS_AS(graph::global_min_cut(2, neg), scanplan::invalid_argument);
}

TEST_CASE("graph s-t minimum cut values and shores") {
    // Cuts between 0 and 3: {0}: 4, {0,1}: 3, {0,2}: 7, {0,1,2}: 4.
    const std::vector<weighted_edge> e = {{0, 1, 3}, {0, 2, 1}, {1, 2, 1}, {1, 3, 1}, {2, 3, 3}};
    const auto c = graph::min_st_cut(4, e, 0, 3);
    CHECK(c.value == doctest::Approx(3.0));
    CHECK(c.side == std::vector<int>{0, 1});
    // Undirected: the same cut seen from the other end.
    const auto r = graph::min_st_cut(4, e, 3, 0);
    CHECK(r.value == doctest::Approx(3.0));
    CHECK(r.side == std::vector<int>{2, 3});
    // Between 1 and 2: {1}: 5, {0,1}: 1 + 1 + 1 = 3, {1,3}: 3 + 1 + 3 = 7, {0,1,3}: 1 + 1 + 3 = 5.
    const auto m = graph::min_st_cut(4, e, 1, 2);
    CHECK(m.value == doctest::Approx(3.0));
    CHECK(m.side == std::vector<int>{0, 1});
    // Disconnected terminals: value 0, the shore is s's component.
    const std::vector<weighted_edge> dis = {{0, 1, 2}, {2, 3, 2}};
    const auto d = graph::min_st_cut(4, dis, 0, 3);
    CHECK(d.value == 0.0);
    CHECK(d.side == std::vector<int>{0, 1});
    // Only zero-weight edges (no arc at all in the flow network): value 0, the
    // shore is s alone. Boost's push-relabel asserts on such networks.
    const std::vector<weighted_edge> zero = {{0, 2, 0.0}, {1, 2, 0.0}};
    const auto z = graph::min_st_cut(3, zero, 0, 2);
    CHECK(z.value == 0.0);
    CHECK(z.side == std::vector<int>{0});
    // A path: the weakest link.
    const std::vector<weighted_edge> path = {{0, 1, 0.7}, {1, 2, 0.2}, {2, 3, 0.9}};
    const auto p = graph::min_st_cut(4, path, 0, 3);
    CHECK(p.value == doctest::Approx(0.2));
    CHECK(p.side == std::vector<int>{0, 1});
    CHECK_THROWS_AS(graph::min_st_cut(4, e, 2, 2), scanplan::invalid_argument);
}

TEST_CASE("graph bridges of a path, a cycle, a doubled edge and two joined triangles") {
    const std::vector<std::pair<int, int>> path = {{0, 1}, {1, 2}, {2, 3}};
    CHECK(graph::bridges(4, path) == std::vector<int>{0, 1, 2});
    const std::vector<std::pair<int, int>> cycle = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
    CHECK(graph::bridges(4, cycle).empty());
    const std::vector<std::pair<int, int>> doubled = {{0, 1}, {1, 0}, {1, 2}};
    CHECK(graph::bridges(3, doubled) == std::vector<int>{2});
    const std::vector<std::pair<int, int>> joined = {{0, 1}, {1, 2}, {2, 0}, {2, 3}, {3, 4}, {4, 5}, {5, 3}};
    CHECK(graph::bridges(6, joined) == std::vector<int>{3});
    // Self-loops are never bridges; two components each with a bridge.
    const std::vector<std::pair<int, int>> mixed = {{0, 0}, {0, 1}, {2, 3}, {3, 4}, {4, 2}, {4, 5}};
    CHECK(graph::bridges(6, mixed) == std::vector<int>{1, 5});
    CHECK(graph::bridges(3, {}).empty());
    const std::vector<std::pair<int, int>> bad = {{0, 7}};
    CHECK_THROWS_AS(graph::bridges(3, bad), scanplan::invalid_argument);
}

TEST_CASE("graph bridges on a long path need no recursion") {
    const int n = 200000;
    std::vector<std::pair<int, int>> path;
    for (int i = 0; i + 1 < n; ++i) path.emplace_back(i, i + 1);
    CHECK(graph::bridges(n, path).size() == static_cast<std::size_t>(n - 1));
    path.emplace_back(n - 1, 0);
    CHECK(graph::bridges(n, path).empty());
}

TEST_CASE("graph minimum cuts agree with enumeration of all shores on random graphs") {
    lcg rnd{77};
    for (int trial = 0; trial < 60; ++trial) {
        const int n = 2 + rnd(6);
        std::vector<weighted_edge> e;
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j)
                if (rnd(3) != 0) e.push_back({i, j, rnd(5) * 0.25});
        auto weight = [&](unsigned mask) {
            double w = 0;
            for (const weighted_edge& x : e)
                if ((mask >> x.u & 1u) != (mask >> x.v & 1u)) w += x.w;
            return w;
        };
        double global = 1e300, st = 1e300;
        const int t = n - 1;
        for (unsigned mask = 1; mask + 1 < (1u << n); ++mask) {
            global = std::min(global, weight(mask));
            if ((mask & 1u) && !(mask >> t & 1u)) st = std::min(st, weight(mask));
        }
        CAPTURE(trial);
        const auto g = graph::global_min_cut(n, e);
        CHECK(g.value == doctest::Approx(global));
        CHECK(!g.side.empty());
        CHECK(g.side.size() < static_cast<std::size_t>(n));
        const auto c = graph::min_st_cut(n, e, 0, t);
        CHECK(c.value == doctest::Approx(st));
        REQUIRE(!c.side.empty());
        CHECK(c.side.front() == 0);
        CHECK(std::find(c.side.begin(), c.side.end(), t) == c.side.end());
    }
}

TEST_CASE("graph minimum vertex cut: a diamond and a ladder, by hand") {
    // Diamond 0-1-3, 0-2-3: separating 0 from 3 needs both 1 and 2.
    const std::vector<std::pair<int, int>> diamond = {{0, 1}, {0, 2}, {1, 3}, {2, 3}};
    const std::vector<double> w1 = {5.0, 0.3, 0.4, 5.0};
    const auto c1 = graph::min_vertex_cut(4, diamond, w1, 0, 3);
    CHECK(c1.value == doctest::Approx(0.7));
    CHECK(c1.nodes == std::vector<int>{1, 2});
    // Adjacent terminals cannot be separated.
    const auto c2 = graph::min_vertex_cut(4, diamond, w1, 0, 1);
    CHECK(c2.value == std::numeric_limits<double>::infinity());
    CHECK(c2.nodes.empty());
    // Path 0-1-2-3-4 with a bypass 1-3: the cheapest separator is {1} or {3}, never {2}.
    const std::vector<std::pair<int, int>> path = {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {1, 3}};
    const std::vector<double> w2 = {0.0, 0.9, 0.1, 0.6, 0.0};
    const auto c3 = graph::min_vertex_cut(5, path, w2, 0, 4);
    CHECK(c3.value == doctest::Approx(0.6));
    CHECK(c3.nodes == std::vector<int>{3});
    // Terminal weights do not count and terminals are never cut.
    const std::vector<double> w3 = {0.0, 0.9, 0.1, 0.95, 0.0};
    const auto c4 = graph::min_vertex_cut(5, path, w3, 0, 4);
    CHECK(c4.value == doctest::Approx(0.9));
    CHECK(c4.nodes == std::vector<int>{1});
}

TEST_CASE("graph minimum vertex cuts agree with enumeration of all separators on random graphs") {
    // Sparse graphs with zero weights and disconnected terminals included.
    lcg rnd{4242};
    for (int trial = 0; trial < 300; ++trial) {
        const int n = 2 + rnd(7), t = n - 1, sparsity = 1 + rnd(4);
        std::vector<std::pair<int, int>> e;
        for (int i = 0; i < n; ++i)
            for (int j = i + 1; j < n; ++j)
                if (rnd(sparsity + 1) == 0) e.emplace_back(i, j);
        std::vector<double> w(static_cast<std::size_t>(n));
        for (double& x : w) x = rnd(4) * 0.3;
        double best = std::numeric_limits<double>::infinity();
        for (unsigned cut = 0; cut < (1u << n); ++cut) {
            if ((cut & 1u) || (cut >> t & 1u) || joined_without(n, e, cut, t)) continue;
            double x = 0;
            for (int k = 0; k < n; ++k)
                if (cut >> k & 1u) x += w[k];
            best = std::min(best, x);
        }
        CAPTURE(trial);
        const auto c = graph::min_vertex_cut(n, e, w, 0, t);
        if (std::isinf(best)) {
            CHECK(std::isinf(c.value));
        } else {
            CHECK(c.value == doctest::Approx(best));
            unsigned cut = 0; // the reported separator really separates, at its value
            double sum = 0;
            for (int v : c.nodes) cut |= 1u << v, sum += w[v];
            CHECK(sum == doctest::Approx(c.value));
            CHECK(!(cut & 1u));
            CHECK(!(cut >> t & 1u));
            CHECK(!joined_without(n, e, cut, t));
        }
    }
}
