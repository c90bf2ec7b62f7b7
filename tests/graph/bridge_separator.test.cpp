// Tests of graph/bridge_separator.hpp: the paper's eq. (15) cuts on chain
// networks and Fig. 11 shapes, and a survivable cover against brute force.
#include <doctest/doctest.h>

#include <scanplan/graph/bridge_separator.hpp>
#include <scanplan/graph/connectivity_separator.hpp>
#include <scanplan/mip/branch_and_cut.hpp>

#include <algorithm>
#include <numeric>
#include <utility>
#include <vector>

using namespace scanplan;

namespace {

std::vector<int> iota_cols(std::size_t m, int first = 0) {
    std::vector<int> c(m);
    std::iota(c.begin(), c.end(), first);
    return c;
}

/// z = 1 on the listed edges of `edges`, 0 elsewhere.
std::vector<double> chosen(const std::vector<std::pair<int, int>>& edges, const std::vector<std::pair<int, int>>& on) {
    std::vector<double> z(edges.size(), 0.0);
    for (const auto& e : on) z[std::find(edges.begin(), edges.end(), e) - edges.begin()] = 1.0;
    return z;
}

std::vector<std::pair<int, int>> complete_graph(int n) {
    std::vector<std::pair<int, int>> e;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) e.emplace_back(i, j);
    return e;
}

bool connected(int n, const std::vector<std::pair<int, int>>& e, const std::vector<char>& in, int skip = -1) {
    int first = -1, count = 0;
    for (int i = 0; i < n; ++i)
        if (in[i]) {
            ++count;
            if (first < 0) first = i;
        }
    if (count <= 1) return true;
    std::vector<char> seen(static_cast<std::size_t>(n), 0);
    std::vector<int> q{first};
    seen[first] = 1;
    for (std::size_t h = 0; h < q.size(); ++h)
        for (std::size_t k = 0; k < e.size(); ++k) {
            if (static_cast<int>(k) == skip || !in[e[k].first] || !in[e[k].second]) continue;
            const int w = e[k].first == q[h] ? e[k].second : e[k].second == q[h] ? e[k].first : -1;
            if (w >= 0 && !seen[w]) {
                seen[w] = 1;
                q.push_back(w);
            }
        }
    return static_cast<int>(q.size()) == count;
}

/// Definition 1 of the paper, directly: prune the nodes of degree < 2 in the subgraph
/// induced by `in`; what remains must be 2-edge-connected (connected after removing any one edge).
bool after_pruning_2_edge_connected(int n, const std::vector<std::pair<int, int>>& e, std::vector<char> in) {
    std::vector<int> deg(static_cast<std::size_t>(n), 0);
    for (const auto& [u, v] : e)
        if (in[u] && in[v]) ++deg[u], ++deg[v];
    for (int i = 0; i < n; ++i)
        if (deg[i] < 2) in[i] = 0;
    if (!connected(n, e, in)) return false;
    for (std::size_t k = 0; k < e.size(); ++k)
        if (in[e[k].first] && in[e[k].second] && !connected(n, e, in, static_cast<int>(k))) return false;
    return true;
}

} // namespace

static_assert(mip::separator<graph::bridge_separator>);

TEST_CASE("bridge separator on a chain network adds the paper's two cuts for the inner bridge") {
    // Registrability edges; the network H is the chain 0-1-2-3, node 4 (the paper's w) is unused.
    const std::vector<std::pair<int, int>> e = {{0, 1}, {1, 2}, {2, 3}, {1, 4}, {2, 4}};
    graph::bridge_separator sep(5, e, iota_cols(e.size()));
    const auto z = chosen(e, {{0, 1}, {1, 2}, {2, 3}});
    CHECK_FALSE(sep.check(z));
    mip::cut_sink sink;
    sep.enforce({z, true, 0}, sink);
    REQUIRE(sink.size() == 2);
    // A = {0,1}, a = {0,1}, b = {2,3}:  z_12 + z_14 - 2 z_01 - 2 z_23 >= -2.
    CHECK(sink.cuts()[0].index == std::vector<int>{0, 1, 2, 3});
    CHECK(sink.cuts()[0].value == std::vector<double>{-2, 1, -2, 1});
    // B = {2,3}:  z_12 + z_24 - 2 z_01 - 2 z_23 >= -2.
    CHECK(sink.cuts()[1].index == std::vector<int>{0, 1, 2, 4});
    CHECK(sink.cuts()[1].value == std::vector<double>{-2, 1, -2, 1});
    for (const mip::cut& c : sink.cuts()) {
        CHECK(c.lower == -2.0);
        CHECK(c.activity(z) == doctest::Approx(-3.0));
    }
    // Adding w and its two edges removes the inner bridge: only pendant bridges remain.
    const auto fixed = chosen(e, {{0, 1}, {1, 2}, {2, 3}, {1, 4}, {2, 4}});
    CHECK(sep.check(fixed));
    for (const mip::cut& c : sink.cuts()) CHECK(c.violation(fixed) == 0.0);
}

TEST_CASE("bridge separator accepts the after-pruning-2-edge-connected shapes of the paper's Fig. 11") {
    const auto e = complete_graph(7);
    graph::bridge_separator sep(7, e, iota_cols(e.size()));
    CHECK(sep.check(chosen(e, {})));                                     // nothing
    CHECK(sep.check(chosen(e, {{0, 1}})));                               // one edge
    CHECK(sep.check(chosen(e, {{0, 1}, {1, 2}})));                       // path of three
    CHECK(sep.check(chosen(e, {{0, 1}, {0, 2}, {0, 3}, {0, 4}})));       // a star (g)
    CHECK(sep.check(chosen(e, {{0, 1}, {1, 2}, {2, 3}, {0, 3}})));       // a cycle (d)
    CHECK(sep.check(chosen(e, {{0, 1}, {1, 2}, {0, 2}, {2, 3}})));       // triangle + pendant edge (e)
    CHECK(sep.check(chosen(e, {{0, 1}, {1, 2}, {0, 2}, {2, 3}, {0, 4}, {1, 5}}))); // several pendants
    // Not: a path of four (h), a cycle with a pendant path of two, two triangles with a bridge, two pieces.
    CHECK_FALSE(sep.check(chosen(e, {{0, 1}, {1, 2}, {2, 3}})));
    CHECK_FALSE(sep.check(chosen(e, {{0, 1}, {1, 2}, {0, 2}, {2, 3}, {3, 4}})));
    CHECK_FALSE(sep.check(chosen(e, {{0, 1}, {1, 2}, {0, 2}, {2, 3}, {3, 4}, {4, 5}, {3, 5}})));
    CHECK_FALSE(sep.check(chosen(e, {{0, 1}, {2, 3}})));
}

TEST_CASE("bridge separator: two separate pieces give one cut per piece") {
    const auto e = complete_graph(5);
    graph::bridge_separator sep(5, e, iota_cols(e.size()));
    const auto z = chosen(e, {{0, 1}, {2, 3}});
    mip::cut_sink sink;
    sep.enforce({z, true, 0}, sink);
    REQUIRE(sink.size() == 2);
    for (const mip::cut& c : sink.cuts()) CHECK(c.activity(z) == doctest::Approx(-4.0));
    // Every enforce row on random bad networks is violated and every check agrees with Definition 1.
    unsigned s = 3;
    const auto k6 = complete_graph(6);
    graph::bridge_separator sep6(6, k6, iota_cols(k6.size()));
    for (int trial = 0; trial < 300; ++trial) {
        std::vector<std::pair<int, int>> on;
        std::vector<char> node(6, 0);
        for (const auto& edge : k6) {
            s = s * 1103515245u + 12345u;
            if ((s >> 16) % 4 == 0) {
                on.push_back(edge);
                node[edge.first] = node[edge.second] = 1;
            }
        }
        const auto zz = chosen(k6, on);
        // H's edges in one piece and Definition 1 <=> the family holds.
        std::vector<char> has_edge = node;
        const bool one_piece = connected(6, on, has_edge);
        const bool expected = on.size() < 2 || (one_piece && after_pruning_2_edge_connected(6, on, has_edge));
        CAPTURE(trial);
        CHECK(sep6.check(zz) == expected);
        if (!expected) {
            mip::cut_sink k;
            sep6.enforce({zz, true, 0}, k);
            REQUIRE(!k.empty());
            for (const mip::cut& c : k.cuts()) CHECK(c.violation(zz) >= 1.0);
        }
    }
}

TEST_CASE("bridge separator separates a fractional chain and leaves a cycle alone") {
    const std::vector<std::pair<int, int>> e = {{0, 1}, {1, 2}, {2, 3}, {1, 4}, {2, 4}};
    graph::bridge_separator sep(5, e, iota_cols(e.size()));
    const std::vector<double> z = {1, 0.5, 1, 0, 0};
    mip::cut_sink sink;
    sep.separate({z, false, 0}, sink);
    REQUIRE(sink.size() == 1);
    CHECK(sink.cuts()[0].violation(z) == doctest::Approx(1.5)); // 0.5 >= 2 + 2 - 2 fails by 1.5
    const auto c4 = complete_graph(4);
    graph::bridge_separator cyc(4, c4, iota_cols(c4.size()));
    mip::cut_sink none;
    cyc.separate({chosen(c4, {{0, 1}, {1, 2}, {2, 3}, {0, 3}}), false, 0}, none);
    CHECK(none.empty());
    CHECK_THROWS_AS(graph::bridge_separator(3, {{0, 1}}, {0, 1}), scanplan::invalid_argument);
}

TEST_CASE("bridge and connectivity separators in branch_and_cut: cheapest survivable cover equals brute force") {
    // Registrability graph: a 3 x 4 grid with one diagonal per cell. Chosen standpoints x must meet
    // every demand, be connected, and form an after-pruning-2-edge-connected network, with
    // z_pq = x_p x_q through eq. (14) 2 z <= x_p + x_q and eq. (17) z >= x_p + x_q - 1.
    const int rows = 3, cols = 4, n = rows * cols;
    std::vector<std::pair<int, int>> edges;
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
            const int v = r * cols + c;
            if (c + 1 < cols) edges.emplace_back(v, v + 1);
            if (r + 1 < rows) edges.emplace_back(v, v + cols);
            if (c + 1 < cols && r + 1 < rows) edges.emplace_back(v, v + cols + 1);
        }
    const int m = static_cast<int>(edges.size());
    int binding = 0;
    for (unsigned seed : {5u, 11u, 23u, 77u}) {
        unsigned s = seed;
        auto rnd = [&s](int k) {
            s = s * 1103515245u + 12345u;
            return static_cast<int>((s >> 16) % static_cast<unsigned>(k));
        };
        std::vector<double> cost(static_cast<std::size_t>(n));
        for (double& c : cost) c = 1 + rnd(5);
        const std::vector<std::vector<int>> demands = {{0, 1}, {3, 7}, {8, 9}, {11, 10}, {5, 6}};

        double best = 1e300, connected_best = 1e300;
        for (unsigned mask = 0; mask < (1u << n); ++mask) {
            bool covers = true;
            for (const auto& d : demands)
                covers = covers && std::any_of(d.begin(), d.end(), [&](int i) { return mask >> i & 1u; });
            if (!covers) continue;
            std::vector<char> in(static_cast<std::size_t>(n));
            double c = 0;
            for (int i = 0; i < n; ++i) {
                in[i] = mask >> i & 1u;
                if (in[i]) c += cost[i];
            }
            if (c >= best || !connected(n, edges, in)) continue;
            connected_best = std::min(connected_best, c);
            if (after_pruning_2_edge_connected(n, edges, in)) best = c;
        }
        if (best > connected_best) ++binding;

        lp::lp_problem p;
        for (int i = 0; i < n; ++i) p.add_column(cost[i], 0, 1, {}, {}, {}, lp::var_kind::integer);
        for (int e = 0; e < m; ++e) p.add_column(0, 0, 1, {}, {}, {}, lp::var_kind::integer);
        for (const auto& d : demands) {
            const std::vector<double> ones(d.size(), 1.0);
            p.add_row(1, lp::inf, d, ones);
        }
        for (int e = 0; e < m; ++e) {
            const int idx[] = {edges[e].first, edges[e].second, n + e};
            const double link[] = {-1, -1, 2};  // (14)
            const double force[] = {-1, -1, 1}; // (17)
            p.add_row(-lp::inf, 0, idx, link);
            p.add_row(-1, lp::inf, idx, force);
        }
        graph::connectivity_separator conn(n, edges, iota_cols(n), iota_cols(edges.size(), n));
        graph::bridge_separator bridge(n, edges, iota_cols(edges.size(), n));
        mip::branch_and_cut<> bc(p);
        bc.add_separator(conn);
        bc.add_separator(bridge);
        REQUIRE(bc.solve() == termination::optimal);
        CAPTURE(seed);
        CHECK(bc.objective() == doctest::Approx(best));
        CHECK(conn.check(bc.solution()));
        CHECK(bridge.check(bc.solution()));
        if (best > connected_best) CHECK(bc.separator_stats().at(1).cuts > 0);
    }
    CHECK(binding >= 1);
}
