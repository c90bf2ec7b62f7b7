// tsp_branch_and_cut: the symmetric TSP built by hand on mip::branch_and_cut,
// with graph::subtour_separator holding the subtour constraints lazily.
// Solves TSPLIB ulysses16 (all 120 edges) and compares with the published
// optimum 6859. Run as a test: exits non-zero on any mismatch.
#include <scanplan/graph/subtour_separator.hpp>
#include <scanplan/io/tsplib.hpp>
#include <scanplan/lp/lp_problem.hpp>
#include <scanplan/mip/branch_and_cut.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

int main() {
    const scanplan::io::tsp_instance tsp = scanplan::io::read_tsplib(SCANPLAN_EXAMPLE_DATA "/tsplib/ulysses16.tsp");
    const int n = tsp.dimension;

    // Degree rows x(delta(i)) = 2, one binary column per edge, cost d(u, v).
    scanplan::lp::lp_problem p;
    for (int i = 0; i < n; ++i) p.add_row(2.0, 2.0, {}, {}, "deg" + std::to_string(i));
    std::vector<std::pair<int, int>> edges;
    for (int u = 0; u < n; ++u)
        for (int v = u + 1; v < n; ++v) {
            const int rows[] = {u, v};
            const double ones[] = {1.0, 1.0};
            p.add_column(tsp.distance(u, v), 0.0, 1.0, rows, ones, {}, scanplan::lp::var_kind::integer);
            edges.emplace_back(u, v);
        }

    // Subtour elimination x(delta(S)) >= 2: lazily at integral points (by
    // connected components) and as cuts at fractional ones (minimum cut).
    scanplan::graph::subtour_separator subtours(n, edges);
    scanplan::mip::branch_and_cut<> bc(std::move(p));
    bc.add_separator(subtours); // referenced, must outlive solve()
    const scanplan::termination status = bc.solve();

    // Walk the tour from the chosen edges.
    std::vector<std::vector<int>> adj(n);
    for (std::size_t e = 0; e < edges.size(); ++e)
        if (bc.has_solution() && bc.solution()[e] > 0.5) {
            adj[edges[e].first].push_back(edges[e].second);
            adj[edges[e].second].push_back(edges[e].first);
        }
    std::vector<int> tour;
    for (int prev = -1, v = 0; bc.has_solution() && static_cast<int>(tour.size()) < n;) {
        tour.push_back(v);
        const int next = adj[v].size() == 2 ? (adj[v][0] != prev ? adj[v][0] : adj[v][1]) : -1;
        if (next < 0 || next == 0) break;
        prev = v, v = next;
    }
    const long long length = static_cast<int>(tour.size()) == n ? tsp.tour_length(tour) : -1;

    const auto& st = bc.statistics();
    const auto& sep = bc.separator_stats()[0];
    std::printf("ulysses16: %s, length %lld (objective %g, bound %g), known optimum 6859\n",
                std::string(scanplan::to_string(status)).c_str(), length, bc.objective(), bc.bound());
    std::printf("%lld nodes, %lld lazy rows, %lld cuts; separator '%s': %lld enforce, %lld separate calls; %.2f s\n",
                static_cast<long long>(st.nodes), static_cast<long long>(st.lazy), static_cast<long long>(st.cuts),
                sep.name.c_str(), static_cast<long long>(sep.enforce_calls), static_cast<long long>(sep.separate_calls),
                st.seconds);
    std::printf("tour:");
    for (int v : tour) std::printf(" %d", v + 1);
    std::printf("\n");

    const bool ok = status == scanplan::termination::optimal && length == 6859 && std::abs(bc.objective() - 6859) < 1e-6;
    return ok ? 0 : 1;
}
