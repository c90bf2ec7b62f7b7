// Tests of graph/connectivity_separator.hpp: connectivity cuts on small points,
// and connected-cover (k = 1) and covering-tour (k = 2) models against brute force.
#include <doctest/doctest.h>

#include <scanplan/graph/connectivity_separator.hpp>
#include <scanplan/mip/branch_and_cut.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

using namespace scanplan;

namespace {

/// Columns: y_0..y_{n-1}, then z_0..z_{m-1}.
struct layout {
    int n;
    std::vector<std::pair<int, int>> edges;
    std::vector<int> node_cols() const {
        std::vector<int> c(static_cast<std::size_t>(n));
        std::iota(c.begin(), c.end(), 0);
        return c;
    }
    std::vector<int> edge_cols() const {
        std::vector<int> c(edges.size());
        std::iota(c.begin(), c.end(), n);
        return c;
    }
    std::vector<double> point(const std::vector<double>& y, const std::vector<double>& z) const {
        std::vector<double> x = y;
        x.insert(x.end(), z.begin(), z.end());
        return x;
    }
};

/// Is the subgraph induced by the nodes in `mask` connected (plain BFS)?
bool induced_connected(int n, const std::vector<std::pair<int, int>>& edges, unsigned mask) {
    int first = -1, count = 0;
    for (int i = 0; i < n; ++i)
        if (mask >> i & 1u) {
            ++count;
            if (first < 0) first = i;
        }
    if (count <= 1) return true;
    std::vector<char> seen(static_cast<std::size_t>(n), 0);
    std::vector<int> q{first};
    seen[first] = 1;
    for (std::size_t h = 0; h < q.size(); ++h)
        for (const auto& [u, v] : edges) {
            if (!(mask >> u & 1u) || !(mask >> v & 1u)) continue;
            const int w = u == q[h] ? v : v == q[h] ? u : -1;
            if (w >= 0 && !seen[w]) {
                seen[w] = 1;
                q.push_back(w);
            }
        }
    return static_cast<int>(q.size()) == count;
}

struct lcg {
    unsigned s;
    int operator()(int m) {
        s = s * 1103515245u + 12345u;
        return static_cast<int>((s >> 16) % static_cast<unsigned>(m));
    }
};

} // namespace

static_assert(mip::separator<graph::connectivity_separator>);

TEST_CASE("connectivity separator cuts a disconnected chosen set") {
    // Path 0-1-2-3-4 plus a chord 0-4; chosen {0,1,3,4} with edges 01 and 34 only.
    const layout L{5, {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {0, 4}}};
    graph::connectivity_separator sep(L.n, L.edges, L.node_cols(), L.edge_cols());
    CHECK(sep.name() == "connectivity");
    const auto x = L.point({1, 1, 0, 1, 1}, {1, 0, 0, 1, 0});
    CHECK_FALSE(sep.check(x));
    mip::cut_sink sink;
    sep.enforce({x, true, 0}, sink);
    REQUIRE(sink.size() == 2);
    // S = {0,1}, i = 0, j = 3: z_12 + z_04 - y_0 - y_3 >= -1.
    const mip::cut& c = sink.cuts()[0];
    CHECK(c.index == std::vector<int>{0, 3, 6, 9});
    CHECK(c.value == std::vector<double>{-1, -1, 1, 1});
    CHECK(c.lower == -1.0);
    for (const mip::cut& k : sink.cuts()) CHECK(k.violation(x) == doctest::Approx(1.0));
    // Choosing the chord connects them.
    const auto ok = L.point({1, 1, 0, 1, 1}, {1, 0, 0, 1, 1});
    CHECK(sep.check(ok));
    // One chosen node, or none, is always connected.
    CHECK(sep.check(L.point({0, 0, 1, 0, 0}, {0, 0, 0, 0, 0})));
    CHECK(sep.check(L.point({0, 0, 0, 0, 0}, {0, 0, 0, 0, 0})));
}

TEST_CASE("connectivity separator separates fractional points by max-flow and by components") {
    const layout L{3, {{0, 1}, {1, 2}}};
    graph::connectivity_separator sep(L.n, L.edges, L.node_cols(), L.edge_cols());
    // Connected support, but z_01 = 0.3 < y_0 + y_1 - 1 = 1.
    const auto x = L.point({1, 1, 1}, {0.3, 1});
    mip::cut_sink sink;
    sep.separate({x, false, 0}, sink);
    REQUIRE(sink.size() == 1);
    CHECK(sink.cuts()[0].violation(x) == doctest::Approx(0.7));
    CHECK(sink.cuts()[0].index == std::vector<int>{0, 1, 3}); // S = {0}: z_01 - y_0 - y_1 >= -1
    // Disconnected support: the component cut, weighted by the y values.
    const auto d = L.point({0.9, 0.1, 0.8}, {0, 0});
    mip::cut_sink s2;
    sep.separate({d, false, 0}, s2);
    REQUIRE(s2.size() == 1);
    CHECK(s2.cuts()[0].violation(d) == doctest::Approx(0.7));
    // Nothing to cut when y_r + y_j <= 1.
    const auto weak = L.point({0.5, 0.2, 0.5}, {0, 0});
    mip::cut_sink s3;
    sep.separate({weak, false, 0}, s3);
    CHECK(s3.empty());
}

TEST_CASE("connectivity separator with k = 2 rejects a bridge between chosen nodes") {
    const layout L{4, {{0, 1}, {1, 2}, {2, 3}, {3, 0}}};
    graph::connectivity_separator sep(L.n, L.edges, L.node_cols(), L.edge_cols(), 2);
    CHECK(sep.name() == "connectivity_k2");
    const auto path = L.point({1, 1, 1, 1}, {1, 1, 1, 0});
    CHECK_FALSE(sep.check(path));
    mip::cut_sink sink;
    sep.enforce({path, true, 0}, sink);
    REQUIRE(!sink.empty());
    for (const mip::cut& c : sink.cuts()) CHECK(c.violation(path) == doctest::Approx(1.0));
    CHECK(sep.check(L.point({1, 1, 1, 1}, {1, 1, 1, 1})));
    // Only nodes 0 and 1 chosen, joined by a doubled edge variable (z = 2): two edge-disjoint paths.
    CHECK(sep.check(L.point({1, 1, 0, 0}, {2, 0, 0, 0})));
    CHECK_FALSE(sep.check(L.point({1, 1, 0, 0}, {1, 0, 0, 0})));
}

TEST_CASE("connectivity separator: argument checks") {
    CHECK_THROWS_AS(graph::connectivity_separator(2, {{0, 1}}, {0}, {1}), scanplan::invalid_argument);
    CHECK_THROWS_AS(graph::connectivity_separator(2, {{0, 1}}, {0, 1}, {2}, 0), scanplan::invalid_argument);
    graph::connectivity_separator sep(2, {{0, 1}}, {0, 1}, {2});
    std::vector<double> small(2, 0.0);
    CHECK_THROWS_AS(sep.check(small), scanplan::invalid_argument);
    const int S[] = {0};
    CHECK_THROWS_AS(sep.cut_for(S, 1, 0), scanplan::invalid_argument);
}

TEST_CASE("connectivity separator in branch_and_cut: cheapest connected cover equals brute force") {
    // A 3 x 4 grid; demands are sets of nodes of which one must be chosen, spread so
    // that the cheapest cover is disconnected and connectivity cuts matter.
    const int rows = 3, cols = 4, n = rows * cols;
    std::vector<std::pair<int, int>> edges;
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
            if (c + 1 < cols) edges.emplace_back(r * cols + c, r * cols + c + 1);
            if (r + 1 < rows) edges.emplace_back(r * cols + c, (r + 1) * cols + c);
        }
    const layout L{n, edges};
    int binding = 0; // instances where connectivity changes the optimum
    for (unsigned seed : {1u, 7u, 42u, 2024u, 99u}) {
        lcg rnd{seed};
        std::vector<double> cost(static_cast<std::size_t>(n));
        for (double& c : cost) c = 1 + rnd(9);
        std::vector<std::vector<int>> demands = {{0, 1, 4}, {3, 7, 2}, {8, 9}, {11, 10, 7}};
        demands.push_back({rnd(n), rnd(n)});

        double best = 1e300, free_best = 1e300;
        for (unsigned mask = 0; mask < (1u << n); ++mask) {
            bool covers = true;
            for (const auto& d : demands)
                covers = covers && std::any_of(d.begin(), d.end(), [&](int i) { return mask >> i & 1u; });
            if (!covers) continue;
            double c = 0;
            for (int i = 0; i < n; ++i)
                if (mask >> i & 1u) c += cost[i];
            free_best = std::min(free_best, c);
            if (induced_connected(n, edges, mask)) best = std::min(best, c);
        }
        if (best > free_best) ++binding;

        lp::lp_problem p;
        for (int i = 0; i < n; ++i) p.add_column(cost[i], 0, 1, {}, {}, {}, lp::var_kind::integer);
        for (std::size_t e = 0; e < edges.size(); ++e) p.add_column(0, 0, 1, {}, {}, {}, lp::var_kind::integer);
        for (const auto& d : demands) {
            std::vector<int> idx = d;
            std::sort(idx.begin(), idx.end());
            idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
            const std::vector<double> ones(idx.size(), 1.0);
            p.add_row(1, lp::inf, idx, ones);
        }
        for (std::size_t e = 0; e < edges.size(); ++e)
            for (int end : {edges[e].first, edges[e].second}) { // z_e <= y_end
                const int idx[] = {end, n + static_cast<int>(e)};
                const double val[] = {-1, 1};
                p.add_row(-lp::inf, 0, idx, val);
            }
        graph::connectivity_separator sep(n, edges, L.node_cols(), L.edge_cols());
        mip::branch_and_cut<> bc(p);
        bc.add_separator(sep);
        REQUIRE(bc.solve() == termination::optimal);
        CAPTURE(seed);
        CHECK(bc.objective() == doctest::Approx(best));
        CHECK(sep.check(bc.solution()));
        if (best > free_best) CHECK(bc.separator_stats().at(0).cuts > 0);
    }
    CHECK(binding >= 3);
}

TEST_CASE("connectivity separator with k = 2 in branch_and_cut: shortest covering tour equals brute force") {
    // 8 sites on K8; node 0 (the depot) is always visited; demands must each be met by a
    // visited site; the tour through the visited sites is as short as possible.
    struct site {
        double x, y;
    };
    const std::vector<site> s = {{0, 0}, {4, 1}, {8, 0}, {9, 5}, {5, 9}, {1, 8}, {3, 4}, {7, 4}};
    const int n = static_cast<int>(s.size());
    std::vector<std::pair<int, int>> edges;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) edges.emplace_back(i, j);
    auto d = [&](int a, int b) { return std::hypot(s[a].x - s[b].x, s[a].y - s[b].y); };
    const std::vector<std::vector<int>> demands = {{2, 3}, {4, 5}, {3, 7}, {1, 6}};

    double best = 1e300;
    for (unsigned mask = 1; mask < (1u << n); mask += 2) { // node 0 always in
        bool covers = true;
        for (const auto& dm : demands)
            covers = covers && std::any_of(dm.begin(), dm.end(), [&](int i) { return mask >> i & 1u; });
        std::vector<int> v;
        for (int i = 1; i < n; ++i)
            if (mask >> i & 1u) v.push_back(i);
        if (!covers || v.size() < 2) continue; // a tour needs three sites with 0/1 edges
        do {
            double len = d(0, v.front()) + d(v.back(), 0);
            for (std::size_t k = 0; k + 1 < v.size(); ++k) len += d(v[k], v[k + 1]);
            best = std::min(best, len);
        } while (std::next_permutation(v.begin(), v.end()));
    }

    const layout L{n, edges};
    lp::lp_problem p;
    for (int i = 0; i < n; ++i) p.add_column(0, i == 0 ? 1 : 0, 1, {}, {}, {}, lp::var_kind::integer);
    for (const auto& [u, v] : edges) p.add_column(d(u, v), 0, 1, {}, {}, {}, lp::var_kind::integer);
    for (const auto& dm : demands) {
        const std::vector<double> ones(dm.size(), 1.0);
        p.add_row(1, lp::inf, dm, ones);
    }
    for (int i = 0; i < n; ++i) { // z(delta(i)) = 2 y_i
        std::vector<int> idx{i};
        std::vector<double> val{-2};
        for (std::size_t e = 0; e < edges.size(); ++e)
            if (edges[e].first == i || edges[e].second == i) {
                idx.push_back(n + static_cast<int>(e));
                val.push_back(1);
            }
        p.add_row(0, 0, idx, val);
    }
    for (std::size_t e = 0; e < edges.size(); ++e)
        for (int end : {edges[e].first, edges[e].second}) {
            const int idx[] = {end, n + static_cast<int>(e)};
            const double val[] = {-1, 1};
            p.add_row(-lp::inf, 0, idx, val);
        }
    graph::connectivity_separator sep(n, edges, L.node_cols(), L.edge_cols(), 2);
    mip::branch_and_cut<> bc(p);
    bc.add_separator(sep);
    REQUIRE(bc.solve() == termination::optimal);
    CHECK(bc.objective() == doctest::Approx(best).epsilon(1e-9));
    CHECK(sep.check(bc.solution()));
    CHECK(bc.separator_stats().at(0).cuts > 0);
}
