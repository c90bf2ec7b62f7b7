// comb_separator: comb inequalities for the symmetric TSP beyond 2-matching blossoms (block combs:
// handles from the blocks and components of the fractional support, teeth grown as node sets).
#pragma once

#include "../core/tolerances.hpp"
#include "../mip/separator.hpp"
#include "algorithms.hpp"

#include <algorithm>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace scanplan::graph {

/// A comb: a handle H and teeth T_1..T_t (node sets). It gives a valid inequality for every tour
/// when is_comb() holds: t odd and >= 3, the teeth pairwise disjoint, each tooth meeting H and
/// having a node outside H.
struct comb {
    std::vector<int> handle;
    std::vector<std::vector<int>> teeth;
};

/// May `tooth` join the teeth `chosen` of a comb with handle marks `in_handle`? It must meet the
/// handle, have a node outside it, and be disjoint from every chosen tooth (`owner[v]` >= 0:
/// v is in a chosen tooth). Nodes of `tooth` are distinct.
inline bool tooth_fits(const std::vector<int>& tooth, const std::vector<char>& in_handle, const std::vector<int>& owner) {
    bool meets = false, outside = false;
    for (int v : tooth) {
        if (owner[v] >= 0) return false; // teeth pairwise disjoint
        (in_handle[v] ? meets : outside) = true;
    }
    return meets && outside;
}

/// The comb conditions checked from scratch (n nodes).
inline bool is_comb(int n, const comb& c) {
    const int t = static_cast<int>(c.teeth.size());
    if (t < 3 || t % 2 == 0) return false;
    std::vector<char> in_handle(n, 0);
    for (int v : c.handle) {
        if (v < 0 || v >= n || in_handle[v]) return false;
        in_handle[v] = 1;
    }
    std::vector<int> owner(n, -1);
    for (int k = 0; k < t; ++k) {
        std::vector<int> s = c.teeth[k];
        std::sort(s.begin(), s.end());
        if (std::adjacent_find(s.begin(), s.end()) != s.end()) return false;
        for (int v : s)
            if (v < 0 || v >= n) return false;
        if (!tooth_fits(s, in_handle, owner)) return false;
        for (int v : s) owner[v] = k;
    }
    return true;
}

/// Cuts x(E(H)) + sum_i x(E(T_i)) <= |H| + sum_i (|T_i| - 1) - (t + 1) / 2 for combs (H, T_1..T_t):
/// with the degree equations the same as x(delta(H)) + sum_i x(delta(T_i)) >= 3t + 1, valid for
/// every tour (Chvatal; Groetschel and Padberg). Candidate handles (the "block combs" of
/// Applegate, Bixby, Chvatal and Cook): the blocks (2-connected components) and the connected
/// components, of 3 or more nodes, of the edges with t < x < 1 - t for t = 0 (within
/// tolerance), 0.1 and 0.25, each distinct handle once. Teeth: from each support edge (u, v)
/// leaving H, the set {u, v} grown greedily by any node w (not all of H) with x(w : T) > 1
/// (each such w lowers x(delta(T)) by 2 x(w : T) - 2), then chosen disjoint, smallest
/// x(delta(T)) first, while each adds 3 - x(delta(T)) > 0 to the violation; an even count
/// drops its worst tooth or adds the best disjoint one left, whichever costs less. Emits only
/// violated combs that pass is_comb(). Edge k is column column_offset + k. A cut separator only.
class comb_separator {
public:
    struct statistics {
        long long calls = 0;
        long long handles = 0;      ///< distinct handles tried
        long long combs = 0;        ///< violated combs emitted
        long long grown_combs = 0;  ///< of them, combs with a tooth of 3 or more nodes (not a blossom)
    };

    comb_separator(int num_nodes, std::vector<std::pair<int, int>> edges, int column_offset = 0, tolerances tol = {})
        : n_(num_nodes), edges_(std::move(edges)), offset_(column_offset), tol_(tol) {}

    /// Separate only at nodes of depth <= d (d < 0: everywhere, the default).
    void set_max_depth(int d) { max_depth_ = d; }

    std::string name() const { return "comb"; }
    const statistics& stats() const { return stats_; }
    /// The combs of the cuts emitted by the last separate(), in order.
    const std::vector<comb>& last_combs() const { return last_; }

    void separate(const mip::separation_point& p, mip::cut_sink& sink) {
        last_.clear();
        if (max_depth_ >= 0 && p.depth > max_depth_) return;
        ++stats_.calls;
        const double zero = tol_.integrality;
        // Support adjacency.
        adj_.assign(n_, {});
        for (std::size_t k = 0; k < edges_.size(); ++k) {
            const double v = p.x[offset_ + k];
            if (v <= zero) continue;
            adj_[edges_[k].first].push_back({edges_[k].second, v});
            adj_[edges_[k].second].push_back({edges_[k].first, v});
        }
        std::set<std::vector<int>> tried;
        for (double t : {zero, 0.1, 0.25}) {
            std::vector<std::pair<int, int>> fractional;
            for (std::size_t k = 0; k < edges_.size(); ++k) {
                const double v = p.x[offset_ + k];
                if (v > t && v < 1.0 - t) fractional.push_back(edges_[k]);
            }
            if (fractional.empty()) continue;
            std::vector<std::vector<int>> handles = blocks(fractional);
            std::vector<weighted_edge> we;
            for (auto [u, v] : fractional) we.push_back({u, v, 1.0});
            for (auto& c : components(n_, we, 0.5)) handles.push_back(std::move(c));
            for (auto& h : handles) {
                if (h.size() < 3) continue;
                std::sort(h.begin(), h.end());
                if (!tried.insert(h).second) continue;
                ++stats_.handles;
                try_handle(h, p, sink);
            }
        }
    }

private:
    struct arc { int to; double x; };

    /// Blocks (2-connected components, as node sets) of the graph with the given edges (Tarjan).
    std::vector<std::vector<int>> blocks(const std::vector<std::pair<int, int>>& es) const {
        std::vector<std::vector<std::pair<int, int>>> g(n_); // (neighbour, edge id)
        for (std::size_t k = 0; k < es.size(); ++k) {
            g[es[k].first].emplace_back(es[k].second, static_cast<int>(k));
            g[es[k].second].emplace_back(es[k].first, static_cast<int>(k));
        }
        std::vector<int> disc(n_, 0), low(n_, 0), stack;
        std::vector<std::vector<int>> out;
        int time = 0;
        std::function<void(int, int)> dfs = [&](int u, int parent_edge) {
            disc[u] = low[u] = ++time;
            for (auto [v, id] : g[u]) {
                if (id == parent_edge) continue;
                if (disc[v] == 0) {
                    stack.push_back(id);
                    dfs(v, id);
                    low[u] = std::min(low[u], low[v]);
                    if (low[v] >= disc[u]) { // u separates the edges above id: one block
                        std::vector<int> nodes;
                        for (;;) {
                            const int e = stack.back();
                            stack.pop_back();
                            nodes.push_back(es[e].first);
                            nodes.push_back(es[e].second);
                            if (e == id) break;
                        }
                        std::sort(nodes.begin(), nodes.end());
                        nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
                        out.push_back(std::move(nodes));
                    }
                } else if (disc[v] < disc[u]) {
                    stack.push_back(id);
                    low[u] = std::min(low[u], disc[v]);
                }
            }
        };
        for (int v = 0; v < n_; ++v)
            if (disc[v] == 0 && !g[v].empty()) dfs(v, -1);
        return out;
    }

    /// x(delta(S)) for a node set with marks `in` (1 inside).
    double boundary(const std::vector<int>& S, const std::vector<char>& in) const {
        double s = 0.0;
        for (int v : S)
            for (const arc& a : adj_[v])
                if (!in[a.to]) s += a.x;
        return s;
    }

    void try_handle(const std::vector<int>& H, const mip::separation_point& p, mip::cut_sink& sink) {
        const double eps = 1e-9;
        std::vector<char> in_handle(n_, 0);
        for (int v : H) in_handle[v] = 1;
        const double handle_cut = boundary(H, in_handle);
        // Candidate teeth from the support edges leaving H.
        struct tooth { double cut; std::vector<int> nodes; };
        std::vector<tooth> cands;
        std::vector<char> in_tooth(n_, 0);
        std::vector<double> attach(n_, 0.0); // x(w : T) for nodes next to T
        for (int u : H)
            for (const arc& a0 : adj_[u]) {
                if (in_handle[a0.to]) continue;
                std::vector<int> T = {u, a0.to};
                int handle_nodes = 1;
                for (int v : T) in_tooth[v] = 1;
                double cut = boundary(T, in_tooth);
                for (;;) { // grow by the node most attached to T while that attachment exceeds 1
                    std::vector<int> touched;
                    for (int v : T)
                        for (const arc& a : adj_[v])
                            if (!in_tooth[a.to]) {
                                if (attach[a.to] == 0.0) touched.push_back(a.to);
                                attach[a.to] += a.x;
                            }
                    int best = -1;
                    for (int w : touched)
                        if (attach[w] > 1.0 + eps && (best < 0 || attach[w] > attach[best]) &&
                            !(in_handle[w] && handle_nodes + 1 >= static_cast<int>(H.size())))
                            best = w;
                    const double gain = best >= 0 ? 2.0 * attach[best] - 2.0 : 0.0;
                    for (int w : touched) attach[w] = 0.0;
                    if (best < 0 || static_cast<int>(T.size()) >= n_ / 2) break;
                    T.push_back(best);
                    in_tooth[best] = 1;
                    if (in_handle[best]) ++handle_nodes;
                    cut -= gain;
                }
                for (int v : T) in_tooth[v] = 0;
                cands.push_back({cut, std::move(T)});
            }
        std::sort(cands.begin(), cands.end(), [](const tooth& a, const tooth& b) {
            return a.cut < b.cut || (a.cut == b.cut && a.nodes < b.nodes);
        });
        // Disjoint teeth, smallest boundary first, while each helps (3 - cut > 0).
        std::vector<int> owner(n_, -1);
        std::vector<int> chosen;
        std::size_t next = cands.size(); // the first fitting candidate that does not help
        for (std::size_t i = 0; i < cands.size(); ++i) {
            if (!tooth_fits(cands[i].nodes, in_handle, owner)) continue;
            if (cands[i].cut >= 3.0 - eps) {
                next = i;
                break;
            }
            for (int v : cands[i].nodes) owner[v] = static_cast<int>(chosen.size());
            chosen.push_back(static_cast<int>(i));
        }
        if (chosen.size() % 2 == 0 && !chosen.empty()) {
            const double drop = 3.0 - cands[chosen.back()].cut;             // loss when the worst goes
            const double add = next < cands.size() ? cands[next].cut - 3.0 : lp::inf; // loss when the next joins
            if (add < drop) chosen.push_back(static_cast<int>(next));
            else chosen.pop_back();
        }
        if (chosen.size() < 3) return;
        comb c;
        c.handle = H;
        double teeth_cut = 0.0;
        for (int i : chosen) {
            c.teeth.push_back(cands[i].nodes);
            teeth_cut += cands[i].cut;
        }
        const int t = static_cast<int>(chosen.size());
        if (handle_cut + teeth_cut >= 3.0 * t + 1.0 - eps) return;
        if (!is_comb(n_, c)) return;
        // The cut in the <= form over E(H) and E(T_i), an edge inside both counted twice.
        std::vector<int> mark(n_, -1);
        mip::cut cut;
        double rhs = static_cast<double>(H.size()) - (t + 1) / 2.0;
        std::vector<double> coef(edges_.size(), 0.0);
        auto add_set = [&](const std::vector<int>& S, int id) {
            for (int v : S) mark[v] = id;
            for (std::size_t k = 0; k < edges_.size(); ++k)
                if (mark[edges_[k].first] == id && mark[edges_[k].second] == id) coef[k] += 1.0;
        };
        add_set(H, 0);
        for (int k = 0; k < t; ++k) {
            add_set(c.teeth[k], k + 1);
            rhs += static_cast<double>(c.teeth[k].size()) - 1.0;
        }
        double activity = 0.0;
        for (std::size_t k = 0; k < edges_.size(); ++k)
            if (coef[k] != 0.0) {
                cut.index.push_back(offset_ + static_cast<int>(k));
                cut.value.push_back(coef[k]);
                activity += coef[k] * p.x[offset_ + k];
            }
        if (activity - rhs <= tol_.cut_violation * std::max(1.0, std::abs(activity))) return;
        cut.lower = -lp::inf;
        cut.upper = rhs;
        sink.add(std::move(cut));
        ++stats_.combs;
        if (std::any_of(c.teeth.begin(), c.teeth.end(), [](const auto& T) { return T.size() > 2; })) ++stats_.grown_combs;
        last_.push_back(std::move(c));
    }

    int n_;
    std::vector<std::pair<int, int>> edges_;
    int offset_;
    tolerances tol_;
    std::vector<std::vector<arc>> adj_;
    int max_depth_ = -1;
    statistics stats_;
    std::vector<comb> last_;
};

static_assert(mip::cut_separator<comb_separator> && !mip::constraint_family<comb_separator>);

} // namespace scanplan::graph
