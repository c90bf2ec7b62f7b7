// A separator that keeps the subgraph induced by the chosen nodes connected,
// with vertex-cut inequalities x(C) >= x_i + x_j - 1 over node variables only.
#pragma once

#include "../core/tolerances.hpp"
#include "algorithms.hpp"
#include "../mip/separator.hpp"

#include <algorithm>
#include <numeric>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::graph {

/// Node v is column v. For chosen i and j in different components of the
/// chosen nodes' induced subgraph, C = the unchosen neighbours of i's
/// component separates them, so x(C) >= x_i + x_j - 1 is violated; valid for
/// every plan whose chosen nodes induce a connected subgraph.
/// At fractional points (separate), r = argmax x and, for the nodes j by x
/// descending with x_r + x_j > 1, a minimum vertex separator C of r and j
/// under weights x (max-flow on the split graph) gives the cut when
/// x(C) < x_r + x_j - 1; at most max_flows_per_call() flows per call, and
/// only down to max_separation_depth() in the tree.
class induced_connectivity {
public:
    induced_connectivity(int num_nodes, const std::vector<std::pair<int, int>>& edges, tolerances tol = {})
        : n_(num_nodes), edges_(edges), adj_(num_nodes), tol_(tol) {
        for (auto [u, v] : edges) {
            adj_[u].push_back(v);
            adj_[v].push_back(u);
        }
    }

    std::string name() const { return "registration connectivity"; }

    bool check(std::span<const double> x) const { return components(x).size() <= 1; }

    void enforce(const mip::separation_point& p, mip::cut_sink& sink) {
        const auto comps = components(p.x);
        if (comps.size() <= 1) return;
        std::vector<char> in(n_, 0);
        for (std::size_t c = 0; c < comps.size(); ++c) {
            const auto& S = comps[c];
            const int j = comps[(c + 1) % comps.size()].front(); // a chosen node outside S
            std::fill(in.begin(), in.end(), 0);
            for (int v : S) in[v] = 1;
            std::vector<char> seen(n_, 0);
            std::vector<int> C; // the neighbours of S outside it separate S from j
            for (int v : S)
                for (int w : adj_[v])
                    if (!in[w] && !seen[w]) {
                        seen[w] = 1;
                        C.push_back(w);
                    }
            sink.add(vertex_cut_row(C, S.front(), j)); // i: the first node of S
        }
    }

    void separate(const mip::separation_point& p, mip::cut_sink& sink) {
        if (p.depth > max_depth_ || n_ < 2) return;
        const auto x = p.x.first(static_cast<std::size_t>(n_));
        std::vector<double> w(x.begin(), x.end());
        for (double& v : w) v = std::clamp(v, 0.0, 1.0);
        const int r = static_cast<int>(std::max_element(w.begin(), w.end()) - w.begin());
        std::vector<int> order(n_);
        std::iota(order.begin(), order.end(), 0);
        std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return w[a] > w[b]; });
        std::vector<char> adjacent(n_, 0), beyond(n_, 0);
        for (int v : adj_[r]) adjacent[v] = 1;
        int flows = 0;
        for (int j : order) {
            if (j == r || adjacent[j] || beyond[j]) continue;
            const double need = w[r] + w[j] - 1.0;
            if (need <= tol_.cut_violation || flows >= max_flows_) break;
            ++flows;
            const graph::vertex_cut c = graph::min_vertex_cut(n_, edges_, w, r, j, tol_);
            if (!(c.value < need - tol_.cut_violation) || !separates(c.nodes, r, j)) continue;
            for (int v : reachable_without(c.nodes, j)) beyond[v] = 1;
            sink.add(vertex_cut_row(c.nodes, r, j));
        }
    }

    int max_flows_per_call() const { return max_flows_; }
    void set_max_flows_per_call(int m) { max_flows_ = m; }
    int max_separation_depth() const { return max_depth_; }
    void set_max_separation_depth(int d) { max_depth_ = d; }

private:
    /// x(C) - x_i - x_j >= -1: with i and j chosen, a node of C (separating them) is too.
    static mip::cut vertex_cut_row(const std::vector<int>& C, int i, int j) {
        mip::cut cut;
        for (int v : C) {
            cut.index.push_back(v);
            cut.value.push_back(1.0);
        }
        cut.index.push_back(i);
        cut.value.push_back(-1.0);
        cut.index.push_back(j);
        cut.value.push_back(-1.0);
        cut.lower = -1.0;
        cut.upper = lp::inf;
        return cut;
    }

    /// The nodes reachable from `from` without entering `removed`.
    std::vector<int> reachable_without(const std::vector<int>& removed, int from) const {
        std::vector<char> blocked(n_, 0), seen(n_, 0);
        for (int v : removed) blocked[v] = 1;
        std::vector<int> out{from};
        seen[from] = 1;
        for (std::size_t h = 0; h < out.size(); ++h)
            for (int w : adj_[out[h]])
                if (!blocked[w] && !seen[w]) {
                    seen[w] = 1;
                    out.push_back(w);
                }
        return out;
    }

    bool separates(const std::vector<int>& removed, int a, int b) const {
        const auto reach = reachable_without(removed, a);
        return std::find(reach.begin(), reach.end(), b) == reach.end();
    }

    /// Components of the chosen nodes (x > 0.5) in the induced subgraph.
    std::vector<std::vector<int>> components(std::span<const double> x) const {
        std::vector<int> comp(n_, -1);
        std::vector<std::vector<int>> out;
        for (int s = 0; s < n_; ++s) {
            if (x[s] <= 0.5 || comp[s] >= 0) continue;
            std::vector<int> members{s}, stack{s};
            comp[s] = static_cast<int>(out.size());
            while (!stack.empty()) {
                const int v = stack.back();
                stack.pop_back();
                for (int w : adj_[v])
                    if (x[w] > 0.5 && comp[w] < 0) {
                        comp[w] = comp[s];
                        members.push_back(w);
                        stack.push_back(w);
                    }
            }
            out.push_back(std::move(members));
        }
        return out;
    }

    int n_;
    std::vector<std::pair<int, int>> edges_;
    std::vector<std::vector<int>> adj_;
    tolerances tol_;
    int max_flows_ = 16;
    int max_depth_ = 8;
};

static_assert(mip::constraint_family<induced_connectivity> && mip::cut_separator<induced_connectivity>);

} // namespace scanplan::graph
