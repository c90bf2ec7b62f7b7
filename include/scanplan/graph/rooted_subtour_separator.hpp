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

    /// Covering-tour cuts too, lifted to fractional coverage: for two rows R1,
    /// R2 (each holds a visited node), y(delta(S)) + 2 x(R1 \ S) + 2 x(R2 & S) >= 2.
    void set_rows(std::vector<std::vector<int>> rows) {
        rows_ = std::move(rows);
        by_size_.resize(rows_.size()); // the order in which the source rows rotate: the smallest first
        std::iota(by_size_.begin(), by_size_.end(), 0);
        std::stable_sort(by_size_.begin(), by_size_.end(), [&](int a, int b) { return rows_[a].size() < rows_[b].size(); });
    }

    /// Separation effort per call at the root (the tree uses a tenth of the flows
    /// for the row pairs, a sixth for the rooted cuts): flows and cuts for the
    /// row pairs (the source rows rotate over all rows), flows for the rooted cuts.
    void set_row_pair_limits(int row_flows, int row_cuts) { row_flows_ = row_flows, row_cuts_ = row_cuts; }
    void set_rooted_flows(int rooted_flows) { rooted_flows_ = rooted_flows; }

    /// The row-pair separation's sources rotate over the rows from call to
    /// call; a caller that rebuilds the separator carries the rotation over.
    int next_source_row() const { return next_source_; }
    void set_next_source_row(int r) { next_source_ = rows_.empty() ? 0 : ((r % static_cast<int>(rows_.size())) + static_cast<int>(rows_.size())) % static_cast<int>(rows_.size()); }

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
        separate_row_pairs(support, x, p.depth, sink);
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
        std::vector<double> extra(static_cast<std::size_t>(k_), 0.0);
        if (plus >= 0) extra[plus] = 1.0;
        return smaller_shore_cut(in_s, extra, upper);
    }

    /// y(E(T)) - x(T) + sum_v extra_v x_v <= upper on the smaller shore T.
    mip::cut smaller_shore_cut(const std::vector<char>& in_s, const std::vector<double>& extra, double upper) const {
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
            const double c = (in_t(v) ? -1.0 : 0.0) + extra[v];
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

    /// Covering-tour cuts lifted to fractional coverage: for rows R1, R2 and
    /// any S, y(delta(S)) + 2 x(R1 \ S) + 2 x(R2 & S) >= 2 (a plan with no
    /// chosen node of R1 outside S and none of R2 inside S has one of each on
    /// either side, so its tour crosses delta(S) twice). The most violated S
    /// of a pair is a minimum s-t cut: s joined to each p in R1 by 2 x_p, each
    /// q in R2 joined to t by 2 x_q, the support edges by y, on the nodes of
    /// positive x only (the others carry no flow). The source rows rotate from
    /// call to call; each is paired with every other row while the flow budget
    /// lasts; the most violated distinct cuts are added.
    void separate_row_pairs(const std::vector<graph::weighted_edge>& support, const std::span<const double> x, int depth,
                            mip::cut_sink& sink) {
        const int rows = static_cast<int>(rows_.size());
        if (rows < 2) return;
        const int max_flows = depth == 0 ? row_flows_ : std::max(1, row_flows_ / 10);
        // Compress to the nodes of positive x (every support edge joins two of them).
        std::vector<int> id(k_, -1), node_of;
        for (int v = 0; v < k_; ++v)
            if (x[node_cols_[v]] > 1e-9) id[v] = static_cast<int>(node_of.size()), node_of.push_back(v);
        const int n = static_cast<int>(node_of.size());
        const int s = n, t = n + 1;
        std::vector<graph::weighted_edge> inner;
        for (const auto& e : support)
            if (id[e.u] >= 0 && id[e.v] >= 0) inner.push_back({id[e.u], id[e.v], e.w});
        struct found_cut {
            double violation;
            std::vector<char> in_s; // per tour node
            int r1, r2;
        };
        std::vector<found_cut> found;
        int flows = 0;
        for (int a = 0; a < rows && flows < max_flows; ++a) {
            const int r1 = by_size_[next_source_];
            std::vector<graph::weighted_edge> base = inner;
            for (int v : rows_[r1])
                if (id[v] >= 0) base.push_back({s, id[v], 2.0 * x[node_cols_[v]]});
            for (int r2 = 0; r2 < rows && flows < max_flows; ++r2) {
                if (r2 == r1) continue;
                ++flows;
                std::vector<graph::weighted_edge> g = base;
                for (int v : rows_[r2])
                    if (id[v] >= 0) g.push_back({id[v], t, 2.0 * x[node_cols_[v]]});
                const graph::cut_side c = graph::min_st_cut(n + 2, g, s, t, tol_);
                if (!(c.value < 2.0 - 1e-4)) continue;
                // S: the source side. The nodes of zero x stay outside it: at this point they
                // change neither side of the inequality, and it is valid for every S.
                std::vector<char> in_s(k_, 0);
                for (int w : c.side)
                    if (w < n) in_s[node_of[w]] = 1;
                found.push_back({2.0 - c.value, std::move(in_s), r1, r2});
            }
            next_source_ = (next_source_ + 1) % rows;
        }
        std::stable_sort(found.begin(), found.end(), [](const found_cut& a, const found_cut& b) { return a.violation > b.violation; });
        std::vector<std::vector<double>> added; // the node coefficients of the cuts added (distinct cuts only)
        std::vector<std::vector<char>> added_shores;
        for (const found_cut& f : found) {
            if (static_cast<int>(added.size()) >= row_cuts_) break;
            // y(delta(S)) = y(delta(T)) = 2 x(T) - 2 y(E(T)) on either shore T, so the cut is
            // y(E(T)) - x(T) - x(R1 \ S) - x(R2 & S) <= -1.
            std::vector<double> extra(k_, 0.0);
            for (int v : rows_[f.r1])
                if (!f.in_s[v]) extra[v] -= 1.0;
            for (int v : rows_[f.r2])
                if (f.in_s[v]) extra[v] -= 1.0;
            bool seen = false;
            for (std::size_t i = 0; i < added.size() && !seen; ++i) seen = added_shores[i] == f.in_s && added[i] == extra;
            if (seen) continue;
            sink.add(smaller_shore_cut(f.in_s, extra, -1.0));
            added.push_back(std::move(extra));
            added_shores.push_back(f.in_s);
        }
    }

    std::vector<std::vector<int>> rows_;
    std::vector<int> by_size_; ///< rows_ indices by size, ascending (stable)
    int row_flows_ = 200, row_cuts_ = 40, rooted_flows_ = 48;
    int k_;
    std::vector<std::pair<int, int>> edges_;
    std::vector<int> node_cols_, edge_cols_;
    std::vector<std::vector<int>> roots_;
    tolerances tol_;
    int next_source_ = 0; ///< the first source row of the next call
    std::vector<edge_cut_shore>* shores_ = nullptr;
};

static_assert(mip::cut_separator<rooted_subtour_cuts> && !mip::constraint_family<rooted_subtour_cuts>);

} // namespace scanplan::graph
