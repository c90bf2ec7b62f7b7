// subtour_separator: subtour elimination x(delta(S)) >= 2 for the symmetric
// TSP on edge variables, lazily by components and exactly by minimum cut.
#pragma once

#include "../core/tolerances.hpp"
#include "../mip/cut.hpp"
#include "../mip/separator.hpp"
#include "algorithms.hpp"
#include "detail/cut_rows.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::graph {

/// The subtour elimination family of the symmetric TSP on nodes 0..n-1 with
/// edge variables x_e (edge k is column column_offset + k):
///
///     x(delta(S)) >= 2    for every S, {} != S != V,
///
/// where delta(S) is the set of edges with exactly one end in S. The degree
/// rows x(delta(i)) = 2 belong to the model (the lp_problem); with them an
/// integral x is a tour exactly when its edges connect all nodes.
///  - check(x): the edges with x > 1/2 connect all nodes.
///  - enforce: one cut per connected component of the integral support that
///    is not all nodes (with two components both rows coincide; the cut pool
///    drops the duplicate).
///  - separate: the components of the support graph (x > support_threshold(),
///    tol.integrality by default) give one cut each when there are several;
///    otherwise one exact global minimum cut (Stoer-Wagner) of the weights x,
///    added when x(delta(S)) < 2 - tol.cut_violation, on the graph with the
///    edges of x_e = 1 shrunk when every node has degree 2 at the point
///    (shrink_one_edges: no violated cut is lost).
/// cut_sets() lists the node set S of every distinct cut produced (a cut and
/// its complement count once), in order of production, so a column-generation
/// pricer can give a new edge {u, v} its coefficient in old cuts: 1 when it
/// crosses S (crosses()), 0 otherwise. add_edge() registers such an edge.
class subtour_separator {
public:
    subtour_separator(int num_nodes, std::vector<std::pair<int, int>> edges, int column_offset = 0, tolerances tol = {})
        : n_(num_nodes), edges_(std::move(edges)), offset_(column_offset), tol_(tol),
          support_threshold_(tol.integrality) {
        detail::check_edges(n_, edges_, "graph::subtour_separator");
        if (offset_ < 0)
            throw invalid_argument("graph.column_offset", "graph::subtour_separator: negative column offset");
    }

    std::string name() const { return "subtour"; }

    int num_nodes() const { return n_; }
    const std::vector<std::pair<int, int>>& edges() const { return edges_; }
    int column(int edge) const { return offset_ + edge; }

    /// Registers a new edge (priced in later); its column is column_offset + its index, returned.
    int add_edge(int u, int v) {
        const std::pair<int, int> e{u, v};
        detail::check_edges(n_, std::span<const std::pair<int, int>>(&e, 1), "graph::subtour_separator::add_edge");
        edges_.push_back(e);
        return static_cast<int>(edges_.size()) - 1;
    }

    /// Edges with x > this value form the support graph in separate().
    double support_threshold() const { return support_threshold_; }
    void set_support_threshold(double t) { support_threshold_ = t; }

    bool check(std::span<const double> x) const {
        check_size(x);
        if (n_ <= 1) return true;
        return components(n_, weights(x), 0.5).size() == 1;
    }

    void enforce(const mip::separation_point& p, mip::cut_sink& sink) {
        check_size(p.x);
        if (n_ <= 1) return;
        const auto comps = components(n_, weights(p.x), 0.5);
        if (comps.size() <= 1) return;
        for (const auto& S : comps) emit(S, sink);
    }

    void separate(const mip::separation_point& p, mip::cut_sink& sink) {
        check_size(p.x);
        if (n_ <= 1) return;
        const std::vector<weighted_edge> w = weights(p.x);
        const auto comps = components(n_, w, support_threshold_);
        if (comps.size() > 1) {
            for (const auto& S : comps)
                if (violated(S, p.x)) emit(S, sink);
            return;
        }
        std::vector<weighted_edge> support;
        for (const weighted_edge& e : w)
            if (e.w > support_threshold_) support.push_back(e);
        const std::vector<int> shrunk = shrink_one_edges(w);
        const int k = 1 + *std::max_element(shrunk.begin(), shrunk.end());
        if (k < 2) return; // the 1-edges form a spanning path or cycle: no cut is violated
        std::vector<weighted_edge> between;
        for (const weighted_edge& e : support)
            if (shrunk[e.u] != shrunk[e.v]) between.push_back({shrunk[e.u], shrunk[e.v], e.w});
        const cut_side c = global_min_cut(k, between);
        if (c.value >= 2.0 - tol_.cut_violation) return;
        std::vector<char> in_side(static_cast<std::size_t>(k), 0);
        for (int s : c.side) in_side[s] = 1;
        std::vector<int> S;
        for (int v = 0; v < n_; ++v)
            if (in_side[shrunk[v]]) S.push_back(v);
        if (violated(S, p.x)) emit(S, sink);
    }

    /// Node sets of the distinct cuts produced so far, in order.
    const std::vector<std::vector<int>>& cut_sets() const { return cut_sets_; }

    /// True when edge k has exactly one end in S.
    bool crosses(int edge, std::span<const int> S) const {
        const auto [u, v] = edges_.at(static_cast<std::size_t>(edge));
        const bool iu = std::find(S.begin(), S.end(), u) != S.end();
        const bool iv = std::find(S.begin(), S.end(), v) != S.end();
        return iu != iv;
    }

    /// The row x(delta(S)) >= 2 over the known edges.
    mip::cut cut_for(std::span<const int> S) const {
        const std::vector<char> in = detail::membership(n_, S, "graph::subtour_separator::cut_for");
        mip::cut c;
        detail::append_delta(edges_, [this](int k) { return column(k); }, in, 1.0, c);
        c.lower = 2.0;
        c.normalize(tol_.zero);
        return c;
    }

private:
    void check_size(std::span<const double> x) const {
        detail::check_point(x.size(), offset_ + static_cast<int>(edges_.size()) - 1, "graph::subtour_separator");
    }

    std::vector<weighted_edge> weights(std::span<const double> x) const {
        std::vector<weighted_edge> w;
        w.reserve(edges_.size());
        for (std::size_t k = 0; k < edges_.size(); ++k)
            w.push_back({edges_[k].first, edges_[k].second, std::max(0.0, x[offset_ + k])});
        return w;
    }

    /// Each node's shrunk node (0..k-1): the ends of every edge with x_e = 1 share one, when every
    /// node has degree 2 at the point (else the identity). No violated cut is lost: if S is violated
    /// and a 1-edge uv has u in S, v not, then x(delta(S + v)) = x(delta(S)) + 2 - 2 x(v, S)
    /// <= x(delta(S)), and S + v is not all nodes (S = V - v has x(delta(S)) = 2, not violated);
    /// repeating ends at a violated cut that is a union of shrunk nodes (so k = 1 means none is
    /// violated). Padberg and Rinaldi's first shrinking rule; deep in a search it leaves a fraction
    /// of the graph for the minimum cut.
    std::vector<int> shrink_one_edges(std::span<const weighted_edge> w) const {
        constexpr double one = 1.0 - 1e-9, degree_tol = 1e-6;
        std::vector<double> degree(static_cast<std::size_t>(n_), 0.0);
        for (const weighted_edge& e : w) {
            degree[e.u] += e.w;
            degree[e.v] += e.w;
        }
        std::vector<int> parent(static_cast<std::size_t>(n_));
        std::iota(parent.begin(), parent.end(), 0);
        const bool degrees_two =
            std::all_of(degree.begin(), degree.end(), [](double g) { return std::abs(g - 2.0) <= degree_tol; });
        auto find = [&](int v) {
            while (parent[v] != v) v = parent[v] = parent[parent[v]];
            return v;
        };
        if (degrees_two)
            for (const weighted_edge& e : w)
                if (e.w >= one && e.u != e.v) parent[find(e.u)] = find(e.v);
        std::vector<int> id(static_cast<std::size_t>(n_), -1), out(static_cast<std::size_t>(n_));
        int k = 0;
        for (int v = 0; v < n_; ++v) {
            int& r = id[find(v)];
            if (r < 0) r = k++;
            out[v] = r;
        }
        return out;
    }

    bool violated(std::span<const int> S, std::span<const double> x) const {
        const mip::cut c = cut_for(S);
        return c.violation(x) > tol_.cut_violation;
    }

    void emit(const std::vector<int>& S, mip::cut_sink& sink) {
        sink.add(cut_for(S));
        // Canonical key: the shore without node 0, so S and V \ S count once.
        std::vector<int> key;
        const std::vector<char> in = detail::membership(n_, S, "graph::subtour_separator");
        for (int v = 0; v < n_; ++v)
            if (in[v] != in[0]) key.push_back(v);
        if (seen_.insert(key).second) cut_sets_.push_back(detail::sorted_set(S));
    }

    int n_;
    std::vector<std::pair<int, int>> edges_;
    int offset_;
    tolerances tol_;
    double support_threshold_;
    std::vector<std::vector<int>> cut_sets_;
    std::set<std::vector<int>> seen_;
};

static_assert(mip::constraint_family<subtour_separator> && mip::cut_separator<subtour_separator>);

} // namespace scanplan::graph
