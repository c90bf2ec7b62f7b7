// Rooted generalized subtour cuts for tours through chosen nodes: a set R
// known to hold a visited node makes y(delta(S)) >= 2 x_i valid for S outside R.
#pragma once

#include "../core/tolerances.hpp"
#include "algorithms.hpp"
#include "edge_cut_shore.hpp"
#include "../mip/separator.hpp"

#include <algorithm>
#include <numeric>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::graph {

/// Tour nodes 0..k-1 with node columns x and edge columns y (degree rows
/// y(delta(v)) = 2 x_v in the model). Each root set R holds at least one
/// visited node in every feasible plan (the depot, a fixed standpoint, or
/// the observers of a coverage row), so for S disjoint from R and i in S,
/// y(delta(S)) >= 2 x_i: the tour must leave S to reach R. That is much
/// stronger than y(delta(S)) >= 2 (x_i + x_j - 1) when the x are fractional.
/// Separated by max-flow from the contracted R on the support graph; added
/// in the sparse inside form of the smaller shore (equal by the degree
/// rows). A cut separator only: the tour separator enforces the tours.
class rooted_subtour_cuts {
public:
    rooted_subtour_cuts(int tour_nodes, std::vector<std::pair<int, int>> edges, std::vector<int> node_columns,
                        std::vector<int> edge_columns, std::vector<std::vector<int>> root_sets, tolerances tol = {})
        : k_(tour_nodes), edges_(std::move(edges)), node_cols_(std::move(node_columns)),
          edge_cols_(std::move(edge_columns)), roots_(std::move(root_sets)), tol_(tol) {}

    std::string name() const { return "rooted subtour"; }

    /// Covering-tour cuts too: for two disjoint rows R1, R2 (each holds a
    /// visited node), y(delta(S)) >= 2 for every S holding R1 and missing R2.
    void set_rows(std::vector<std::vector<int>> rows) {
        rows_ = std::move(rows);
        by_size_.resize(rows_.size()); // the source rows of every call: the smallest first
        std::iota(by_size_.begin(), by_size_.end(), 0);
        std::stable_sort(by_size_.begin(), by_size_.end(), [&](int a, int b) { return rows_[a].size() < rows_[b].size(); });
    }

    /// Separation effort per call at the root (the tree uses a tenth of the flows):
    /// source rows (the smallest first) and flows and cuts for the row pairs,
    /// flows for the rooted cuts.
    void set_root_limits(int row_sources, int row_flows, int row_cuts, int rooted_flows) {
        row_sources_ = row_sources, row_flows_ = row_flows, row_cuts_ = row_cuts, rooted_flows_ = rooted_flows;
    }

    /// With a log, every cut added also appends its shore there (in the order
    /// of the sink), so that edges priced in later get their coefficients.
    void record_shores(std::vector<edge_cut_shore>* log) { shores_ = log; }

    void separate(const mip::separation_point& p, mip::cut_sink& sink) {
        if (roots_.empty() || k_ < 2) return;
        const auto& x = p.x;
        std::vector<graph::weighted_edge> support;
        for (std::size_t e = 0; e < edges_.size(); ++e) {
            const double v = x[edge_cols_[e]];
            if (v > 1e-9) support.push_back({edges_[e].first, edges_[e].second, v});
        }
        separate_row_pairs(support, p.depth, sink);
        int flows = 0;
        const int max_flows = p.depth == 0 ? rooted_flows_ : std::max(1, rooted_flows_ / 6);
        for (const auto& R : roots_) {
            std::vector<int> map(k_), in_root(k_, 0);
            for (int v : R) in_root[v] = 1;
            int next = 1;
            for (int v = 0; v < k_; ++v) map[v] = in_root[v] ? 0 : next++;
            std::vector<graph::weighted_edge> g;
            for (const auto& e : support)
                if (map[e.u] != map[e.v]) g.push_back({map[e.u], map[e.v], e.w});
            std::vector<int> targets;
            for (int v = 0; v < k_; ++v)
                if (!in_root[v] && x[node_cols_[v]] > 0.01) targets.push_back(v);
            std::stable_sort(targets.begin(), targets.end(),
                             [&](int a, int b) { return x[node_cols_[a]] > x[node_cols_[b]]; });
            std::vector<char> done(k_, 0);
            for (int i : targets) {
                if (done[i]) continue;
                if (flows++ >= max_flows) return;
                const double need = 2.0 * x[node_cols_[i]];
                const graph::cut_side c = graph::min_st_cut(next, g, 0, map[i], tol_);
                if (!(c.value < need - 1e-4 * std::max(1.0, need))) continue;
                std::vector<char> root_side(k_, 0);
                {
                    std::vector<char> side_mapped(next, 0);
                    for (int v : c.side) side_mapped[v] = 1;
                    for (int v = 0; v < k_; ++v) root_side[v] = side_mapped[map[v]];
                }
                // S = the non-root side (holds i), Q = the root side. By the degree rows
                // y(delta(S)) = 2 x(S) - 2 y(E(S)) = 2 x(Q) - 2 y(E(Q)), so the cut
                // y(delta(S)) >= 2 x_i is y(E(T)) <= x(T) - x_i on either shore T.
                std::vector<char> in_s(k_, 0);
                for (int v = 0; v < k_; ++v) {
                    in_s[v] = !root_side[v];
                    if (in_s[v]) done[v] = 1; // one cut per shore
                }
                sink.add(smaller_shore_cut(in_s, i, 0.0));
            }
        }
    }

private:
    /// y(E(T)) - x(T) + x_plus <= upper on the smaller shore T of S | rest
    /// (by the degree rows the same cut on either shore; `plus` -1: none).
    mip::cut smaller_shore_cut(const std::vector<char>& in_s, int plus, double upper) const {
        int s_size = 0;
        for (int v = 0; v < k_; ++v) s_size += in_s[v] ? 1 : 0;
        const bool use_s = s_size <= k_ - s_size;
        auto in_t = [&](int v) { return (in_s[v] != 0) == use_s; };
        mip::cut cut;
        for (std::size_t e = 0; e < edges_.size(); ++e)
            if (in_t(edges_[e].first) && in_t(edges_[e].second)) {
                cut.index.push_back(edge_cols_[e]);
                cut.value.push_back(1.0);
            }
        for (int v = 0; v < k_; ++v) {
            const double c = (in_t(v) ? -1.0 : 0.0) + (v == plus ? 1.0 : 0.0);
            if (c != 0.0) {
                cut.index.push_back(node_cols_[v]);
                cut.value.push_back(c);
            }
        }
        cut.lower = -lp::inf;
        cut.upper = upper;
        if (shores_) {
            std::vector<char> in(static_cast<std::size_t>(k_));
            for (int v = 0; v < k_; ++v) in[v] = in_t(v) ? 1 : 0;
            shores_->push_back({std::move(in), false});
        }
        return cut;
    }

    void separate_row_pairs(const std::vector<graph::weighted_edge>& support, int depth,
                            mip::cut_sink& sink) {
        if (rows_.size() < 2) return;
        const int max_flows = depth == 0 ? row_flows_ : std::max(1, row_flows_ / 10);
        int flows = 0, added = 0;
        for (std::size_t a = 0; a < std::min<std::size_t>(static_cast<std::size_t>(row_sources_), by_size_.size()); ++a) {
            const auto& R1 = rows_[by_size_[a]];
            std::vector<char> in1(k_, 0);
            for (int v : R1) in1[v] = 1;
            for (std::size_t b = 0; b < rows_.size(); ++b) {
                const auto& R2 = rows_[b];
                if (std::any_of(R2.begin(), R2.end(), [&](int v) { return in1[v] != 0; })) continue;
                if (flows++ >= max_flows || added >= row_cuts_) return;
                std::vector<int> map(k_);
                std::vector<char> in2(k_, 0);
                for (int v : R2) in2[v] = 1;
                int next = 2;
                for (int v = 0; v < k_; ++v) map[v] = in1[v] ? 0 : in2[v] ? 1 : next++;
                std::vector<graph::weighted_edge> g;
                for (const auto& e : support)
                    if (map[e.u] != map[e.v]) g.push_back({map[e.u], map[e.v], e.w});
                const graph::cut_side c = graph::min_st_cut(next, g, 0, 1, tol_);
                if (!(c.value < 2.0 - 1e-4)) continue;
                std::vector<char> side_mapped(next, 0), in_s(k_, 0);
                for (int v : c.side) side_mapped[v] = 1;
                for (int v = 0; v < k_; ++v) in_s[v] = side_mapped[map[v]];
                sink.add(smaller_shore_cut(in_s, -1, -1.0)); // every tour crosses twice: y(delta(S)) >= 2
                ++added;
            }
        }
    }

    std::vector<std::vector<int>> rows_;
    std::vector<int> by_size_; ///< rows_ indices by size, ascending (stable)
    int row_sources_ = 3, row_flows_ = 200, row_cuts_ = 40, rooted_flows_ = 48;
    int k_;
    std::vector<std::pair<int, int>> edges_;
    std::vector<int> node_cols_, edge_cols_;
    std::vector<std::vector<int>> roots_;
    tolerances tol_;
    std::vector<edge_cut_shore>* shores_ = nullptr;
};

static_assert(mip::cut_separator<rooted_subtour_cuts> && !mip::constraint_family<rooted_subtour_cuts>);

} // namespace scanplan::graph
