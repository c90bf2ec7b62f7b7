// Tests of graph/subtour_separator.hpp: lazy and min-cut subtour cuts on small
// points, and symmetric TSPs solved by branch_and_cut against brute force.
#include <doctest/doctest.h>

#include <scanplan/graph/subtour_separator.hpp>
#include <scanplan/mip/branch_and_cut.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <utility>
#include <vector>

using namespace scanplan;

namespace {

std::vector<std::pair<int, int>> complete_graph(int n) {
    std::vector<std::pair<int, int>> e;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) e.emplace_back(i, j);
    return e;
}

int edge_index(const std::vector<std::pair<int, int>>& e, int u, int v) {
    if (u > v) std::swap(u, v);
    return static_cast<int>(std::find(e.begin(), e.end(), std::pair<int, int>{u, v}) - e.begin());
}

std::vector<double> point(const std::vector<std::pair<int, int>>& e,
                          const std::vector<std::pair<std::pair<int, int>, double>>& values) {
    std::vector<double> x(e.size(), 0.0);
    for (const auto& [uv, v] : values) x[edge_index(e, uv.first, uv.second)] = v;
    return x;
}

struct city {
    double x, y;
};

/// Brute force over all (n-1)!/2 tours (node 0 fixed, each direction once).
double brute_force_tour(const std::vector<city>& c) {
    const int n = static_cast<int>(c.size());
    auto d = [&](int a, int b) { return std::hypot(c[a].x - c[b].x, c[a].y - c[b].y); };
    std::vector<int> perm(n - 1);
    std::iota(perm.begin(), perm.end(), 1);
    double best = 1e300;
    do {
        if (perm.front() > perm.back()) continue; // the reverse tour is counted once
        double len = d(0, perm.front()) + d(perm.back(), 0);
        for (int k = 0; k + 1 < n - 1; ++k) len += d(perm[k], perm[k + 1]);
        best = std::min(best, len);
    } while (std::next_permutation(perm.begin(), perm.end()));
    return best;
}

/// Edge columns 0..m-1 (binary, cost = length) and the degree rows x(delta(i)) = 2.
lp::lp_problem tsp_problem(const std::vector<city>& c, const std::vector<std::pair<int, int>>& e) {
    lp::lp_problem p;
    const int n = static_cast<int>(c.size());
    for (int i = 0; i < n; ++i) p.add_row(2.0, 2.0);
    for (const auto& [u, v] : e) {
        const int rows[] = {u, v};
        const double ones[] = {1.0, 1.0};
        p.add_column(std::hypot(c[u].x - c[v].x, c[u].y - c[v].y), 0.0, 1.0, rows, ones, {}, lp::var_kind::integer);
    }
    return p;
}

void solve_and_compare(const std::vector<city>& c, bool gomory, bool expect_cuts) {
    const int n = static_cast<int>(c.size());
    const auto e = complete_graph(n);
    graph::subtour_separator sep(n, e);
    mip::branch_and_cut<> bc(tsp_problem(c, e));
    bc.options().gomory_cuts = gomory;
    bc.add_separator(sep);
    REQUIRE(bc.solve() == termination::optimal);
    REQUIRE(bc.has_solution());
    CHECK(bc.objective() == doctest::Approx(brute_force_tour(c)).epsilon(1e-9));
    const auto& x = bc.solution();
    CHECK(sep.check(x));
    std::vector<double> degree(static_cast<std::size_t>(n), 0.0);
    for (std::size_t k = 0; k < e.size(); ++k) {
        degree[e[k].first] += x[k];
        degree[e[k].second] += x[k];
    }
    for (double d : degree) CHECK(d == doctest::Approx(2.0));
    if (expect_cuts) {
        CHECK(bc.separator_stats().at(0).cuts > 0);
        CHECK(!sep.cut_sets().empty());
    }
}

} // namespace

static_assert(mip::separator<graph::subtour_separator>);

TEST_CASE("subtour separator on two disjoint triangles (integral) gives the two delta(S) >= 2 cuts") {
    const auto e = complete_graph(6);
    graph::subtour_separator sep(6, e);
    const auto x = point(e, {{{0, 1}, 1}, {{1, 2}, 1}, {{0, 2}, 1}, {{3, 4}, 1}, {{4, 5}, 1}, {{3, 5}, 1}});
    CHECK_FALSE(sep.check(x));
    mip::cut_sink sink;
    sep.enforce({x, true, 0}, sink);
    REQUIRE(sink.size() == 2);
    for (const mip::cut& c : sink.cuts()) {
        CHECK(c.lower == 2.0);
        CHECK(c.index.size() == 9); // the 3 x 3 edges between the triangles
        CHECK(c.activity(x) == 0.0);
        CHECK(c.violation(x) == doctest::Approx(2.0));
    }
    // delta({0,1,2}) and delta({3,4,5}) are one row; the separator lists the set once.
    CHECK(sink.cuts()[0].index == sink.cuts()[1].index);
    REQUIRE(sep.cut_sets().size() == 1);
    CHECK(sep.cut_sets()[0] == std::vector<int>{0, 1, 2});
    for (int k = 0; k < static_cast<int>(e.size()); ++k) {
        const bool across = (e[k].first < 3) != (e[k].second < 3);
        CHECK(sep.crosses(k, sep.cut_sets()[0]) == across);
    }
}

TEST_CASE("subtour separator: three subtours give three cuts, a tour gives none") {
    const auto e = complete_graph(9);
    graph::subtour_separator sep(9, e);
    std::vector<std::pair<std::pair<int, int>, double>> v;
    for (int t = 0; t < 3; ++t) {
        const int a = 3 * t;
        v.push_back({{a, a + 1}, 1});
        v.push_back({{a + 1, a + 2}, 1});
        v.push_back({{a, a + 2}, 1});
    }
    const auto x = point(e, v);
    mip::cut_sink sink;
    CHECK_FALSE(sep.check(x));
    sep.enforce({x, true, 0}, sink);
    CHECK(sink.size() == 3);
    CHECK(sep.cut_sets().size() == 3);
    for (const mip::cut& c : sink.cuts()) CHECK(c.violation(x) == doctest::Approx(2.0));

    std::vector<std::pair<std::pair<int, int>, double>> tour;
    for (int i = 0; i < 9; ++i) tour.push_back({{i, (i + 1) % 9}, 1});
    const auto t = point(e, tour);
    CHECK(sep.check(t));
    mip::cut_sink none;
    sep.separate({t, false, 0}, none);
    CHECK(none.empty());
}

TEST_CASE("subtour separator on a fractional point with a minimum cut of 1") {
    // Two triangles with one half edge each, joined by two half edges: degrees are all 2,
    // the support is connected, and delta({3,4,5}) = x_14 + x_25 = 1 < 2.
    const auto e = complete_graph(6);
    graph::subtour_separator sep(6, e);
    const auto x = point(e, {{{0, 1}, 1},
                             {{0, 2}, 1},
                             {{1, 2}, 0.5},
                             {{3, 4}, 1},
                             {{3, 5}, 1},
                             {{4, 5}, 0.5},
                             {{1, 4}, 0.5},
                             {{2, 5}, 0.5}});
    mip::cut_sink sink;
    sep.separate({x, false, 0}, sink);
    REQUIRE(sink.size() == 1);
    const mip::cut& c = sink.cuts()[0];
    CHECK(c.activity(x) == doctest::Approx(1.0));
    CHECK(c.violation(x) == doctest::Approx(1.0));
    REQUIRE(sep.cut_sets().size() == 1);
    CHECK(sep.cut_sets()[0] == std::vector<int>{3, 4, 5});
    // With x_14 = x_25 = 1 and the half edges gone the point is a tour: no cut.
    const auto tour = point(e, {{{0, 1}, 1}, {{0, 2}, 1}, {{3, 4}, 1}, {{3, 5}, 1}, {{1, 4}, 1}, {{2, 5}, 1}});
    mip::cut_sink none;
    sep.separate({tour, false, 0}, none);
    CHECK(none.empty());
    CHECK(sep.check(tour));
}

TEST_CASE("subtour separator on a fractional point with a disconnected support") {
    const auto e = complete_graph(6);
    graph::subtour_separator sep(6, e);
    const auto x = point(e, {{{0, 1}, 0.5}, {{1, 2}, 0.5}, {{0, 2}, 0.5}, {{3, 4}, 1}, {{4, 5}, 1}, {{3, 5}, 1}});
    mip::cut_sink sink;
    sep.separate({x, false, 0}, sink);
    CHECK(sink.size() == 2);
    for (const mip::cut& c : sink.cuts()) CHECK(c.violation(x) == doctest::Approx(2.0));
}

TEST_CASE("subtour separator: cut_for, columns with an offset, priced-in edges") {
    const std::vector<std::pair<int, int>> e = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
    graph::subtour_separator sep(4, e, 10);
    const int S[] = {0, 1};
    const mip::cut c = sep.cut_for(S);
    CHECK(c.index == std::vector<int>{11, 13});
    CHECK(c.value == std::vector<double>{1.0, 1.0});
    CHECK(c.lower == 2.0);
    const int k = sep.add_edge(0, 2);
    CHECK(k == 4);
    CHECK(sep.column(k) == 14);
    CHECK(sep.crosses(k, S));
    CHECK(sep.cut_for(S).index == std::vector<int>{11, 13, 14});
    std::vector<double> small(5, 0.0);
    CHECK_THROWS_AS(sep.check(small), scanplan::invalid_argument);
    CHECK_THROWS_AS(graph::subtour_separator(3, {{0, 0}}), scanplan::invalid_argument);
}

TEST_CASE("subtour separator in branch_and_cut: 8 cities in two clusters equal brute force") {
    const std::vector<city> c = {{0, 0}, {2, 1}, {1, 3}, {0, 2}, {9, 1}, {11, 0}, {12, 2}, {10, 3}};
    solve_and_compare(c, true, true); // the degree LP alone makes two 4-cycles: subtour cuts needed
    solve_and_compare(c, false, true);
}

TEST_CASE("subtour separator in branch_and_cut: 9 and 10 scattered cities equal brute force") {
    std::vector<city> c;
    unsigned s = 12345u;
    auto next = [&s] {
        s = s * 1103515245u + 12345u;
        return static_cast<double>((s >> 16) % 1000) / 10.0;
    };
    for (int n : {9, 10}) {
        c.clear();
        for (int i = 0; i < n; ++i) {
            const double x = next();
            c.push_back({x, next()});
        }
        solve_and_compare(c, true, false);
        solve_and_compare(c, false, false);
    }
}

namespace {

/// A random 2-factor of the complete graph on n nodes (n >= 3): disjoint cycles of at least
/// three nodes covering every node, as edge indices of complete_graph(n).
std::vector<int> random_two_factor(int n, std::mt19937& rng) {
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    std::shuffle(perm.begin(), perm.end(), rng);
    const auto e = complete_graph(n);
    std::vector<int> edges;
    int start = 0;
    while (start < n) {
        int len = n - start;
        if (len >= 6 && rng() % 2 == 0) len = 3 + static_cast<int>(rng() % static_cast<unsigned>(len - 5)); // leaves >= 3
        for (int k = 0; k < len; ++k)
            edges.push_back(edge_index(e, perm[start + k], perm[start + (k + 1) % len]));
        start += len;
    }
    return edges;
}

} // namespace

TEST_CASE("subtour separator finds a violated cut exactly when one exists (every shore enumerated), 1-edges shrunk") {
    // Points with every degree 2: convex combinations of random 2-factors, often with edges at 1
    // (shared by every factor) that shrink_one_edges contracts. Brute force over all shores S
    // (node 0 outside) gives the minimum x(delta(S)); the separator must cut exactly when it is
    // below 2 - tol, and only with violated cuts.
    std::mt19937 rng(2027);
    int violated_points = 0, shrunk_violated = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const int n = 4 + static_cast<int>(rng() % 7); // 4..10
        const auto e = complete_graph(n);
        std::vector<double> x(e.size(), 0.0);
        const int factors = 1 + static_cast<int>(rng() % 3);
        const std::vector<int> base = random_two_factor(n, rng);
        std::vector<double> weight(static_cast<std::size_t>(factors));
        double total = 0.0;
        for (double& w : weight) total += (w = 1.0 + static_cast<double>(rng() % 4));
        for (int f = 0; f < factors; ++f) {
            std::vector<int> edges = base;
            if (f > 0) { // another 2-factor sharing part of the first: re-route a random segment
                edges = random_two_factor(n, rng);
                if (rng() % 2 == 0) edges = base; // identical factors keep 1-edges
            }
            for (int k : edges) x[k] += weight[f] / total;
        }
        double min_cut = 1e300;
        for (unsigned mask = 1; mask < (1u << (n - 1)); ++mask) {
            double cut = 0.0;
            for (std::size_t k = 0; k < e.size(); ++k) {
                const bool iu = e[k].first > 0 && (mask >> (e[k].first - 1)) & 1u;
                const bool iv = e[k].second > 0 && (mask >> (e[k].second - 1)) & 1u;
                if (iu != iv) cut += x[k];
            }
            min_cut = std::min(min_cut, cut);
        }
        graph::subtour_separator sep(n, e);
        mip::cut_sink sink;
        sep.separate({x, false, 0}, sink);
        CAPTURE(trial);
        CAPTURE(n);
        CAPTURE(min_cut);
        const bool violated = min_cut < 2.0 - tolerances{}.cut_violation;
        CHECK(violated == !sink.empty());
        for (const mip::cut& c : sink.cuts()) CHECK(c.violation(x) > tolerances{}.cut_violation);
        if (violated) ++violated_points;
        std::vector<graph::weighted_edge> w;
        for (std::size_t k = 0; k < e.size(); ++k) w.push_back({e[k].first, e[k].second, x[k]});
        const bool connected = graph::components(n, w, sep.support_threshold()).size() == 1;
        if (violated && connected && std::any_of(x.begin(), x.end(), [](double v) { return v >= 1.0 - 1e-9; }))
            ++shrunk_violated; // found through the shrunk graph's minimum cut
    }
    CHECK(violated_points > 300); // both outcomes are exercised, many through a shrunk graph
    CHECK(shrunk_violated > 100);
}
