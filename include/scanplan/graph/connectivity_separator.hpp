// connectivity_separator: cut constraints z(delta(S)) >= k (y_i + y_j - 1)
// that keep the chosen nodes k-edge-connected (k = 1 networks, k = 2 tours).
#pragma once

#include "../core/tolerances.hpp"
#include "../mip/cut.hpp"
#include "../mip/separator.hpp"
#include "algorithms.hpp"
#include "edge_cut_shore.hpp"
#include "detail/cut_rows.hpp"

#include <algorithm>
#include <numeric>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::graph {

/// For models that choose their nodes: node variables y_i (column
/// node_columns[i]) and edge variables z_e (column edge_columns[e]) on a
/// graph with nodes 0..n-1. The family is
///
///     z(delta(S)) - k y_i - k y_j >= -k     i.e.  z(delta(S)) >= k (y_i + y_j - 1)
///
/// for every S, i in S, j not in S. With k = 1 the chosen edges connect the
/// chosen nodes (a registration network; the cut form of connectivity,
/// stronger than big-M flow); with k = 2 and degree rows z(delta(i)) = 2 y_i
/// the edges form one tour through the chosen nodes (the generalized subtour
/// cut). Linking rows such as z_e <= y_i belong to the model.
///  - check(x): with y > 1/2 chosen and z > 1/2 present (z rounded as a
///    multiplicity), every two chosen nodes are joined by k edge-disjoint
///    paths: for k = 1 they lie in one component; for k >= 2 additionally
///    a max-flow from the first chosen node reaches k to every other.
///  - enforce: for each component S of the integral edge graph holding a
///    chosen node when the chosen nodes span several components, the cut with
///    i = a chosen node in S, j = one outside; for k >= 2 and a connected
///    choice, the cut of every s-t minimum cut below k from the first chosen node.
///  - separate: root r = argmax y. First the components of the support graph
///    (z > support_threshold()): each component C without r and with a node
///    of y_i + y_r > 1 gives the cut S = C, i = argmax y in C, j = r. Then
///    max-flows from r to the nodes j of r's component, by y descending,
///    while y_r + y_j > 1; a minimum cut below k (y_r + y_j' - 1) -
///    tol.cut_violation gives the cut with S = the shore of r and j' = argmax
///    y outside it; nodes beyond a cut found in this call are not targeted
///    again. At most max_flows_per_call() max-flows (default 64) and
///    max_cuts_per_call() cuts (default 16) per call.
class connectivity_separator {
public:
    connectivity_separator(int num_nodes, std::vector<std::pair<int, int>> edges, std::vector<int> node_columns,
                           std::vector<int> edge_columns, int k = 1, tolerances tol = {})
        : n_(num_nodes), edges_(std::move(edges)), node_cols_(std::move(node_columns)),
          edge_cols_(std::move(edge_columns)), k_(k), tol_(tol), support_threshold_(tol.integrality) {
        detail::check_edges(n_, edges_, "graph::connectivity_separator");
        if (static_cast<int>(node_cols_.size()) != n_ || edge_cols_.size() != edges_.size())
            throw invalid_argument("graph.column_map",
                                   "graph::connectivity_separator: one column per node and one per edge expected");
        if (k_ < 1) throw invalid_argument("graph.connectivity_k", "graph::connectivity_separator: k must be >= 1");
        for (int c : node_cols_) max_col_ = std::max(max_col_, c);
        for (int c : edge_cols_) max_col_ = std::max(max_col_, c);
        if (std::any_of(node_cols_.begin(), node_cols_.end(), [](int c) { return c < 0; }) ||
            std::any_of(edge_cols_.begin(), edge_cols_.end(), [](int c) { return c < 0; }))
            throw invalid_argument("graph.column_map", "graph::connectivity_separator: negative column index");
    }

    std::string name() const { return k_ == 1 ? "connectivity" : std::string("connectivity_k").append(std::to_string(k_)); }

    int k() const { return k_; }
    double support_threshold() const { return support_threshold_; }
    void set_support_threshold(double t) { support_threshold_ = t; }
    int max_flows_per_call() const { return max_flows_; }
    void set_max_flows_per_call(int m) { max_flows_ = m; }
    int max_cuts_per_call() const { return max_cuts_; }
    void set_max_cuts_per_call(int m) { max_cuts_ = m; }

    /// With a log, every cut added also appends its shore S there (crossing
    /// form, in the order of the sink), so that edges priced in later get
    /// their coefficients.
    void record_shores(std::vector<edge_cut_shore>* log) { shores_ = log; }

    bool check(std::span<const double> x) const {
        detail::check_point(x.size(), max_col_, "graph::connectivity_separator");
        return integral_violations(x, nullptr) == 0;
    }

    void enforce(const mip::separation_point& p, mip::cut_sink& sink) {
        detail::check_point(p.x.size(), max_col_, "graph::connectivity_separator");
        integral_violations(p.x, &sink);
    }

    void separate(const mip::separation_point& p, mip::cut_sink& sink) {
        const auto x = p.x;
        detail::check_point(x.size(), max_col_, "graph::connectivity_separator");
        if (n_ < 2) return;
        std::vector<double> y(static_cast<std::size_t>(n_));
        for (int i = 0; i < n_; ++i) y[i] = x[node_cols_[i]];
        const int r = static_cast<int>(std::max_element(y.begin(), y.end()) - y.begin());
        const double min_pair = 1.0 + tol_.cut_violation / k_; // y_r + y_j must exceed this for a violation
        std::vector<weighted_edge> support;
        for (const weighted_edge& e : weights(x, false))
            if (e.w > support_threshold_) support.push_back(e);
        int cuts = 0;
        const auto comps = components(n_, support, support_threshold_);
        std::vector<int> comp_of(static_cast<std::size_t>(n_));
        for (std::size_t c = 0; c < comps.size(); ++c)
            for (int v : comps[c]) comp_of[v] = static_cast<int>(c);
        for (std::size_t c = 0; c < comps.size() && cuts < max_cuts_; ++c) {
            if (static_cast<int>(c) == comp_of[r]) continue;
            const int i = *std::max_element(comps[c].begin(), comps[c].end(), [&](int a, int b) { return y[a] < y[b]; });
            if (y[i] + y[r] <= min_pair) continue;
            if (try_emit(comps[c], i, r, x, sink)) ++cuts;
        }
        // Max-flows inside r's component, most chosen nodes first.
        std::vector<int> targets;
        for (int j : comps[comp_of[r]])
            if (j != r && y[j] + y[r] > min_pair) targets.push_back(j);
        std::stable_sort(targets.begin(), targets.end(), [&](int a, int b) { return y[a] > y[b]; });
        std::vector<char> cut_off(static_cast<std::size_t>(n_), 0); // already on the far side of a cut found now
        int flows = 0;
        for (int j : targets) {
            if (cuts >= max_cuts_ || flows >= max_flows_) break;
            if (cut_off[j]) continue;
            ++flows;
            const cut_side c = min_st_cut(n_, support, r, j, tol_);
            if (c.value >= k_ * (y[r] + y[j] - 1.0) - tol_.cut_violation) continue;
            const std::vector<char> in = detail::membership(n_, c.side, "graph::connectivity_separator");
            int far = j;
            for (int v = 0; v < n_; ++v)
                if (!in[v] && y[v] > y[far]) far = v;
            if (try_emit(c.side, r, far, x, sink)) ++cuts;
            for (int v = 0; v < n_; ++v)
                if (!in[v]) cut_off[v] = 1;
        }
    }

    /// The row z(delta(S)) - k y_i - k y_j >= -k (i in S, j not in S).
    mip::cut cut_for(std::span<const int> S, int i, int j) const {
        const std::vector<char> in = detail::membership(n_, S, "graph::connectivity_separator::cut_for");
        detail::check_node(n_, i, "graph::connectivity_separator::cut_for");
        detail::check_node(n_, j, "graph::connectivity_separator::cut_for");
        if (!in[i] || in[j])
            throw invalid_argument("graph.cut_nodes", "graph::connectivity_separator::cut_for: needs i in S, j outside");
        mip::cut c;
        detail::append_delta(edges_, [this](int e) { return edge_cols_[e]; }, in, 1.0, c);
        c.index.push_back(node_cols_[i]);
        c.value.push_back(-static_cast<double>(k_));
        c.index.push_back(node_cols_[j]);
        c.value.push_back(-static_cast<double>(k_));
        c.lower = -static_cast<double>(k_);
        c.normalize(tol_.zero);
        return c;
    }

private:
    /// Edge weights from the point: z clipped at 0, or rounded (integral points).
    std::vector<weighted_edge> weights(std::span<const double> x, bool rounded) const {
        std::vector<weighted_edge> w;
        w.reserve(edges_.size());
        for (std::size_t e = 0; e < edges_.size(); ++e) {
            const double z = std::max(0.0, x[edge_cols_[e]]);
            w.push_back({edges_[e].first, edges_[e].second, rounded ? std::round(z) : z});
        }
        return w;
    }

    bool try_emit(std::span<const int> S, int i, int j, std::span<const double> x, mip::cut_sink& sink) const {
        mip::cut c = cut_for(S, i, j);
        if (c.violation(x) <= tol_.cut_violation) return false;
        sink.add(std::move(c));
        record(S);
        return true;
    }

    void record(std::span<const int> S) const {
        if (shores_) shores_->push_back({detail::membership(n_, S, "graph::connectivity_separator"), true});
    }

    /// Counts (and with a sink, adds) violated cuts at an integral point.
    int integral_violations(std::span<const double> x, mip::cut_sink* sink) const {
        std::vector<int> chosen;
        for (int i = 0; i < n_; ++i)
            if (x[node_cols_[i]] > 0.5) chosen.push_back(i);
        if (chosen.size() < 2) return 0;
        const std::vector<weighted_edge> w = weights(x, true);
        const auto comps = components(n_, w, 0.5);
        std::vector<int> comp_of(static_cast<std::size_t>(n_));
        for (std::size_t c = 0; c < comps.size(); ++c)
            for (int v : comps[c]) comp_of[v] = static_cast<int>(c);
        int found = 0;
        std::vector<char> done(comps.size(), 0);
        for (int i : chosen) {
            const int c = comp_of[i];
            if (done[c]) continue;
            done[c] = 1;
            const auto j = std::find_if(chosen.begin(), chosen.end(), [&](int v) { return comp_of[v] != c; });
            if (j == chosen.end()) break; // every chosen node in this one component
            ++found;
            if (sink) {
                sink->add(cut_for(comps[c], i, *j));
                record(comps[c]);
            }
        }
        if (found > 0 || k_ == 1) return found;
        const int r = chosen.front();
        for (std::size_t t = 1; t < chosen.size(); ++t) {
            const cut_side c = min_st_cut(n_, w, r, chosen[t], tol_);
            if (c.value > k_ - 0.5) continue; // integral weights: the value is a whole number
            ++found;
            if (!sink) return found;
            sink->add(cut_for(c.side, r, chosen[t]));
            record(c.side);
        }
        return found;
    }

    int n_;
    std::vector<std::pair<int, int>> edges_;
    std::vector<int> node_cols_;
    std::vector<int> edge_cols_;
    int k_;
    tolerances tol_;
    double support_threshold_;
    int max_col_ = -1;
    int max_flows_ = 64;
    int max_cuts_ = 16;
    std::vector<edge_cut_shore>* shores_ = nullptr;
};

static_assert(mip::constraint_family<connectivity_separator> && mip::cut_separator<connectivity_separator>);

} // namespace scanplan::graph
