// blossom_separator: 2-matching (blossom) inequalities for the symmetric TSP,
// found by a Groetschel-Holland heuristic on the fractional support.
#pragma once

#include "../core/error.hpp"
#include "../core/tolerances.hpp"
#include "../mip/separator.hpp"
#include "algorithms.hpp"

#include <algorithm>
#include <set>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::graph {

/// Cuts x(E(H)) + x(T) <= |H| + (|T| - 1) / 2 for a handle H (node set) and an
/// odd number |T| >= 3 of pairwise disjoint teeth T (edges with one end in H),
/// valid for every tour (half the degree rows of H plus the bounds x_t <= 1,
/// rounded down). Candidates: H = a component of the edges with t < x < 1 - t
/// for t = 0 (within tolerance), 0.1 and 0.25, each distinct handle once;
/// teeth chosen greedily among the edges leaving H, largest x first, those with
/// x_t > 1/2 (each adds x_t - 1/2 to the violation), keeping them disjoint; an
/// even count drops its smallest tooth or adds the best disjoint edge left,
/// whichever costs less (Groetschel and Holland's heuristic, with teeth chosen
/// by their x instead of only among the edges at 1).
/// Edge k is column column_offset + k. A cut separator only (every tour
/// satisfies these cuts), so it has no check() or enforce().
class blossom_separator {
public:
    blossom_separator(int num_nodes, std::vector<std::pair<int, int>> edges, int column_offset = 0,
                      tolerances tol = {})
        : n_(num_nodes), edges_(std::move(edges)), offset_(column_offset), tol_(tol) {}

    std::string name() const { return "blossom"; }

    void separate(const mip::separation_point& p, mip::cut_sink& sink) {
        std::set<std::vector<int>> tried;
        for (double t : {tol_.integrality, 0.1, 0.25}) separate_with_handles(p, t, tried, sink);
    }

private:
    /// Handles: the components (of 3 or more nodes) of the edges with t < x < 1 - t, each tried once.
    void separate_with_handles(const mip::separation_point& p, double t, std::set<std::vector<int>>& tried,
                               mip::cut_sink& sink) const {
        const double zero = tol_.integrality;
        std::vector<weighted_edge> fractional;
        for (std::size_t k = 0; k < edges_.size(); ++k) {
            const double v = p.x[offset_ + k];
            if (v > t && v < 1.0 - t) fractional.push_back({edges_[k].first, edges_[k].second, 1.0});
        }
        if (fractional.empty()) return;
        auto comps = components(n_, fractional, 0.5);
        std::vector<int> in(n_, -1);
        for (std::size_t c = 0; c < comps.size(); ++c) {
            if (comps[c].size() < 3 || !tried.insert(comps[c]).second) continue;
            for (int v : comps[c]) in[v] = static_cast<int>(c);
        }
        // The edges leaving each handle, largest x first.
        std::vector<std::vector<std::pair<double, int>>> leaving(comps.size());
        std::vector<double> inside(comps.size(), 0.0);
        for (std::size_t k = 0; k < edges_.size(); ++k) {
            const auto [u, v] = edges_[k];
            const double xv = p.x[offset_ + k];
            if (xv <= zero) continue;
            if (in[u] >= 0 && in[u] == in[v]) inside[in[u]] += xv;
            else {
                if (in[u] >= 0) leaving[in[u]].emplace_back(xv, static_cast<int>(k));
                if (in[v] >= 0) leaving[in[v]].emplace_back(xv, static_cast<int>(k));
            }
        }
        std::vector<char> used(n_, 0);
        for (std::size_t c = 0; c < comps.size(); ++c) {
            const auto& handle = comps[c];
            if (handle.empty() || in[handle.front()] != static_cast<int>(c)) continue; // small, or tried before
            auto& out = leaving[c];
            std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
            std::vector<int> teeth;
            double tooth_sum = 0.0;
            std::size_t next = out.size(); // the first disjoint edge with x <= 1/2 not taken
            for (std::size_t i = 0; i < out.size(); ++i) {
                const auto [u, v] = edges_[out[i].second];
                if (used[u] || used[v]) continue;
                if (out[i].first <= 0.5) {
                    next = i;
                    break;
                }
                used[u] = used[v] = 1;
                teeth.push_back(out[i].second);
                tooth_sum += out[i].first;
            }
            if (teeth.size() % 2 == 0 && !teeth.empty()) {
                const double drop = p.x[offset_ + teeth.back()] - 0.5;
                const double add = next < out.size() ? 0.5 - out[next].first : lp::inf;
                if (add < drop) {
                    teeth.push_back(out[next].second);
                    tooth_sum += out[next].first;
                } else {
                    tooth_sum -= p.x[offset_ + teeth.back()];
                    teeth.pop_back();
                }
            }
            for (const auto& [xv, k] : out) { // clear the marks (the teeth are among these)
                const auto [u, v] = edges_[k];
                used[u] = used[v] = 0;
            }
            if (teeth.size() < 3) continue;
            const double rhs = static_cast<double>(handle.size()) + static_cast<double>(teeth.size() - 1) / 2.0;
            if (inside[c] + tooth_sum <= rhs + tol_.cut_violation) continue;
            mip::cut cut;
            for (std::size_t k = 0; k < edges_.size(); ++k) {
                const auto [u, v] = edges_[k];
                if (in[u] == static_cast<int>(c) && in[v] == static_cast<int>(c)) {
                    cut.index.push_back(offset_ + static_cast<int>(k));
                    cut.value.push_back(1.0);
                }
            }
            for (int k : teeth) {
                cut.index.push_back(offset_ + k);
                cut.value.push_back(1.0);
            }
            cut.lower = -lp::inf;
            cut.upper = rhs;
            sink.add(std::move(cut));
        }
    }

    int n_;
    std::vector<std::pair<int, int>> edges_;
    int offset_;
    tolerances tol_;
};

static_assert(mip::cut_separator<blossom_separator> && !mip::constraint_family<blossom_separator>);

} // namespace scanplan::graph
