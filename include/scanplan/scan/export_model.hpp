// The whole OneStep model of a scene as one self-contained MILP (compact flows
// instead of lazy cuts, both levels in one weighted objective), for other solvers.
#pragma once

#include "../core/error.hpp"
#include "../geometry/scene_geometry.hpp"
#include "../lp/lp_problem.hpp"
#include "../model/model.hpp"
#include "detail/coverage_rows.hpp"
#include "detail/network_model.hpp"
#include "detail/tour_level.hpp"
#include "detail/plan_assembly.hpp"
#include "plan.hpp"
#include "plan_options.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace scanplan::scan {

/// An exported model and where its parts live.
///
/// Columns (names as written to MPS / LP; v, a, b are candidate ids, 0-based):
///   x<v>        1 when candidate v is a standpoint (binary; fixed points: fixed at 1)
///   depot       the depot of an open tour (fixed at 1)
///   y<a>_<b>    times the tour uses the edge a-b (a < b; integer 0..2, 2 = a two-standpoint tour)
///   y<a>_depot  the open tour starts or ends at a (0..1; 0..2 only if a alone could be the plan)
///   s<v>        closed tour with v as its only standpoint (only for candidates that alone cover everything)
///   r<v>        v is the root of the tour flow (closed tour without fixed points)
///   g<a>_<b>    tour flow a -> b (continuous >= 0; b may be "depot")
///   w<v>, f<a>_<b>  registration connectivity: the paper's sink choice and flow a -> b
struct exported_model {
    lp::lp_problem problem;
    double weight = 1.0;                ///< W: the objective is W * (free standpoints) + tour length
    int candidates = 0;
    int fixed = 0;                      ///< fixed standpoints (x fixed at 1, no W term)
    bool closed_tour = true;
    std::vector<int> x;                 ///< per candidate: its column
    std::vector<detail::tour_edge> edges; ///< tour edges (candidate ids; the depot is `candidates`)
    std::vector<int> y;                 ///< per tour edge: its column
};

namespace detail {

/// 10^k, the smallest power of ten >= v (v >= 1).
inline double power_of_ten_at_least(double v) {
    double w = 1.0;
    while (w < v) w *= 10.0;
    return w;
}

} // namespace detail

/// W of a scene: 1 + n * (longest reachable edge), rounded up to a power of
/// ten. A tour visits at most n candidates, so it has at most n edges, each
/// at most the longest one: every tour is shorter than W, and one standpoint
/// more always costs more than any saving on the tour. Minimizing
/// W * (standpoints) + (tour length) is therefore the same as OneStep's
/// hierarchy (fewest standpoints first, then the shortest tour), and the
/// optimum decodes as standpoints = floor(objective / W), tour = the rest.
/// The power of ten keeps both parts readable in the objective's digits.
inline double export_weight(const geometry::scene_geometry& g) {
    const int n = static_cast<int>(g.candidates.size());
    double longest = 0.0;
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) {
            const double c = g.routes(a, b);
            if (c < geometry::geodesic_routes::unreachable) longest = std::max(longest, c);
        }
    return detail::power_of_ten_at_least(std::ceil(1.0 + n * longest));
}

/// Candidates that alone make a plan: they observe every coverage row and
/// every fixed point is that candidate.
inline std::vector<char> lone_standpoints(const geometry::scene_geometry& g, const std::vector<std::vector<int>>& rows) {
    const int n = static_cast<int>(g.candidates.size());
    std::vector<char> lone(n, 1);
    for (int f : g.fixed)
        for (int v = 0; v < n; ++v)
            if (v != f) lone[v] = 0;
    for (const auto& r : rows) {
        std::vector<char> in(n, 0);
        for (int v : r) in[v] = 1;
        for (int v = 0; v < n; ++v) lone[v] = lone[v] && in[v];
    }
    return lone;
}

/// Builds the complete OneStep model of a scene as one MILP:
///
///   min  W * sum_{v free} x_v + sum_e c_e y_e
///   s.t. the covering part (every coverage row has a standpoint, fixed points
///        chosen) and the registration network connected by the paper's
///        single-commodity flow (add_network with paper = true: columns w, f);
///        degree rows y(delta(v)) + 2 s_v = 2 x_v for every candidate (and the
///        depot, x = 1, for open tours);
///        the tour connected by a single-commodity flow g on the tour edges.
///
/// Tour flow. N tour nodes (the candidates, plus the depot when open). One
/// root sends one unit to every other chosen node: the depot for an open
/// tour, else the first fixed point, else the node with r_v = 1 where
/// sum_v r_v = 1 and r_v <= x_v. Per tour edge, g_ab + g_ba <= (N - 1) y_ab;
/// per node, inflow - outflow >= x_v - N r_v (r_v the root indicator, a
/// constant for a depot or fixed root). So every chosen non-root node
/// absorbs at least one unit, the root may send up to N - 1 and unchosen
/// nodes (degree 0, so no flow) absorb nothing. A cycle of the y edges that
/// misses the root would need a net inflow >= its size through edges with
/// y = 0: impossible, so the chosen nodes form one tour through the root.
/// Any tour is feasible: the root sends K - 1 <= N - 1 units one way round.
///
/// The degenerate plans: a closed tour with one standpoint v uses s_v (a loop
/// of length 0), an open one the edge v-depot twice; both exist only for the
/// candidates that alone cover everything, and the flow forbids them when a
/// second node is chosen (it could not be reached).
///
/// Redundancy 2 or more (bridge or core cuts, lazy in OneStep) has no
/// compact form here: scan.export_redundancy. The registration flow is the
/// paper's in both formulations, since the default one's vertex-cut
/// separator is lazy.
inline exported_model export_one_step_model(const geometry::scene_geometry& g, const plan_options& opt) {
    if (opt.redundancy != 1)
        throw invalid_argument("scan.export_redundancy",
                               "exported models support redundancy 1 only (redundancy " + std::to_string(opt.redundancy) +
                                   " needs the lazy bridge or core cuts of scanplan's own solver)");
    const int n = static_cast<int>(g.candidates.size());
    if (n == 0) throw invalid_argument("scan.export_empty", "the scene has no candidate standpoints; nothing to export");
    exported_model em;
    em.candidates = n;
    em.fixed = static_cast<int>(g.fixed.size());
    em.closed_tour = opt.closed_tour;
    em.weight = export_weight(g);
    const double W = em.weight;

    detail::network_problem np;
    np.nodes = n;
    np.rows = detail::reduced_coverage(g);
    np.registration = detail::registration_pairs(g);
    np.fixed.assign(n, 0);
    for (int f : g.fixed) np.fixed[f] = 1;
    np.redundancy = 1;
    np.paper = true;
    const std::vector<char> lone = lone_standpoints(g, np.rows);

    model md("scanplan_onestep");
    const detail::network_vars c = detail::add_network(md, np, true);
    em.x = columns_of(c.x);
    auto node_name = [&](int v) { return v == n ? std::string("depot") : std::to_string(v); };

    // Tour nodes 0..n-1 are the candidates, n the depot (open tours).
    const bool depot = !opt.closed_tour;
    const int N = n + (depot ? 1 : 0);
    std::vector<var> x = c.x;
    if (depot) x.push_back(md.add_integer(1.0, 1.0, "depot"));
    for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) {
            const double cost = g.routes(a, b);
            if (cost < geometry::geodesic_routes::unreachable) em.edges.push_back({a, b, cost, 0.0, 2.0});
        }
    if (depot)
        for (int a = 0; a < n; ++a) em.edges.push_back({a, n, 0.0, 0.0, lone[a] ? 2.0 : 1.0});
    std::vector<var> y;
    linear_expr_builder objective;
    objective.add(detail::chosen_free_nodes(np, c), W);
    for (const auto& e : em.edges) {
        y.push_back(md.add_integer(e.lower, e.upper, detail::label("y", node_name(e.a), node_name(e.b))));
        objective.add(y.back(), e.cost);
    }
    em.y = columns_of(y);

    // Degree rows y(delta(v)) + 2 s_v - 2 x_v = 0.
    std::vector<linear_expr> degree(N);
    for (int v = 0; v < N; ++v) {
        degree[v] = -2.0 * x[v];
        if (!depot && lone[v]) degree[v] += 2.0 * md.add_integer(0.0, 1.0, detail::label("s", std::to_string(v)));
    }
    for (std::size_t e = 0; e < em.edges.size(); ++e) {
        degree[em.edges[e].a] += y[e];
        degree[em.edges[e].b] += y[e];
    }
    for (int v = 0; v < N; ++v) md.add_constraint(std::move(degree[v]), 0.0, 0.0, detail::label("deg", node_name(v)));

    // Tour flow: balance rows inflow - outflow - x_v + N r_v >= 0 (root constant moves to the bound).
    int root = -1; // a constant root, or -1: chosen by the r columns
    if (depot) root = n;
    else if (!g.fixed.empty()) root = g.fixed.front();
    std::vector<var> r; // root indicators r_v (no constant root)
    if (root < 0)
        for (int v = 0; v < n; ++v) r.push_back(md.add_integer(0.0, 1.0, detail::label("r", std::to_string(v))));
    std::vector<linear_expr_builder> balance(N), capacity(em.edges.size());
    for (int v = 0; v < N; ++v) {
        balance[v].add(x[v], -1.0);
        if (root < 0) balance[v].add(r[v], static_cast<double>(N));
    }
    for (std::size_t e = 0; e < em.edges.size(); ++e) {
        const int a = em.edges[e].a, b = em.edges[e].b;
        capacity[e].add(y[e], -static_cast<double>(N - 1)); // g_ab + g_ba - (N-1) y <= 0
        for (auto [from, to] : {std::pair{a, b}, std::pair{b, a}}) {
            const var f = md.add_continuous(0.0, inf, detail::label("g", node_name(from), node_name(to)));
            capacity[e].add(f);
            balance[to].add(f);
            balance[from].add(f, -1.0);
        }
    }
    for (int v = 0; v < N; ++v)
        md.add_constraint(std::move(balance[v]).finish(), v == root ? -static_cast<double>(N) : 0.0, inf,
                          detail::label("tbal", node_name(v)));
    if (root < 0) {
        md.add_constraint(sum(r), 1.0, 1.0, "one_root");
        for (int v = 0; v < n; ++v) md.add_constraint(r[v] - x[v], -inf, 0.0, detail::label("rootx", std::to_string(v))); // r_v <= x_v
    }
    for (std::size_t e = 0; e < em.edges.size(); ++e)
        md.add_constraint(std::move(capacity[e]).finish(), -inf, 0.0,
                          detail::label("tcap", node_name(em.edges[e].a), node_name(em.edges[e].b)));
    md.set_objective(std::move(objective).finish());
    em.problem = md.lower();
    em.problem.validate();
    return em;
}

/// Number of free standpoints and tour length encoded in an objective value.
struct decoded_objective {
    long long free_standpoints = 0;
    double tour_length = 0.0;
};

inline decoded_objective decode_objective(double objective, double weight) {
    decoded_objective d;
    d.free_standpoints = static_cast<long long>(std::floor(objective / weight + 1e-6));
    d.tour_length = objective - weight * static_cast<double>(d.free_standpoints);
    return d;
}

} // namespace scanplan::scan
