// Bound-based reductions of OneStep's tour level: candidates and candidate
// pairs that no route as short as the incumbent can use are left out.
#pragma once

#include "../../graph/tsp.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

namespace scanplan::scan::detail {

/// Lower bounds on the length of any route that visits a node of every
/// group (the coverage rows, and each fixed standpoint as a group of one),
/// given distances that obey the triangle inequality (geodesics do):
/// - through node p, closed: 2 max_R d(p, R); open: max_R d(p, R), where
///   d(p, R) = min over r in R of d(p, r) (the route reaches R and comes back);
/// - with the step p-q, closed: d(p, q) + max_R min_r (d(q, r) + d(r, p)) (the
///   rest of the tour is a q-to-p path through R); open: d(p, q) + max_R
///   min_r min(d(p, r), d(q, r)) (R lies beyond p or beyond q on the path).
/// The step bound takes its max over `pair_groups` groups only: those that
/// give the node bounds (the groups farthest from some node), most used first.
class tour_bounds {
public:
    using distance_fn = std::function<double(int, int)>;

    tour_bounds(int nodes, distance_fn d, std::vector<std::vector<int>> groups, bool closed, int pair_groups = 24)
        : n_(nodes), closed_(closed), d_(static_cast<std::size_t>(nodes) * nodes), groups_(std::move(groups)) {
        for (int a = 0; a < n_; ++a)
            for (int b = 0; b < n_; ++b) d_[index(a, b)] = a == b ? 0.0 : d(a, b);
        // to_group_[R * n + p] = d(p, R)
        to_group_.assign(groups_.size() * n_, inf);
        for (std::size_t R = 0; R < groups_.size(); ++R)
            for (int p = 0; p < n_; ++p) {
                double best = inf;
                for (int r : groups_[R]) best = std::min(best, d_[index(p, r)]);
                to_group_[R * n_ + p] = best;
            }
        node_.assign(n_, 0.0);
        std::vector<int> farthest(n_, -1), uses(groups_.size(), 0);
        for (int p = 0; p < n_; ++p) {
            for (std::size_t R = 0; R < groups_.size(); ++R)
                if (to_group_[R * n_ + p] > node_[p]) node_[p] = to_group_[R * n_ + p], farthest[p] = static_cast<int>(R);
            if (farthest[p] >= 0) ++uses[farthest[p]];
            if (closed_) node_[p] *= 2.0;
        }
        std::vector<int> order(groups_.size());
        std::iota(order.begin(), order.end(), 0);
        std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return uses[a] > uses[b]; });
        for (int R : order)
            if (uses[R] > 0 && static_cast<int>(pair_groups_.size()) < pair_groups) pair_groups_.push_back(R);
    }

    /// A lower bound on every route: it visits both of any two groups, so it
    /// is at least twice (closed) or once (open) the largest group distance
    /// min over r in R1 of d(r, R2).
    double any_route() const {
        double far = 0.0;
        for (std::size_t a = 0; a < groups_.size(); ++a)
            for (std::size_t b = a + 1; b < groups_.size(); ++b) far = std::max(far, set_distance(a, b));
        return closed_ ? 2.0 * far : far;
    }

    /// A lower bound on every route by a TSP over groups: a route meets the
    /// groups in some order, and each of its legs between consecutive groups
    /// is at least their set distance D(R1, R2) = min d(r1, r2) (geodesics
    /// obey the triangle inequality), so the optimal TSP (closed) or
    /// Hamiltonian path (open) over any subset of groups under D bounds every
    /// route. Subsets of up to `max_groups` compact groups are tried (see
    /// below); the TSP's proven bound is used, so a time limit keeps it valid.
    double group_tour(int max_groups, const limits& lim = {}) const {
        const int g = static_cast<int>(groups_.size());
        double best = any_route();
        if (g < 3 || !std::isfinite(best)) return best; // (an unreachable group: no route at all)
        std::vector<double> D(static_cast<std::size_t>(g) * g, 0.0);
        for (int a = 0; a < g; ++a)
            for (int b = a + 1; b < g; ++b) {
                D[static_cast<std::size_t>(a) * g + b] = D[static_cast<std::size_t>(b) * g + a] = set_distance(a, b);
            }
        // Set distances obey no triangle inequality: a wide group is near groups
        // far apart and lets the TSP shortcut through it. So the groups are
        // picked among the compact ones (diameter up to a quantile; each of a
        // few quantiles is tried), farthest-first: the farthest pair, then the
        // group farthest from those chosen, while one is at a positive distance.
        std::vector<double> diameter(g, 0.0);
        for (int a = 0; a < g; ++a)
            for (int r : groups_[a])
                for (int q : groups_[a]) diameter[a] = std::max(diameter[a], d_[index(r, q)]);
        std::vector<double> sorted = diameter;
        std::sort(sorted.begin(), sorted.end());
        for (double quantile : {0.25, 0.5, 0.75, 1.0}) {
            const double widest = sorted[std::min<std::size_t>(g - 1, static_cast<std::size_t>(quantile * (g - 1)))];
            int a0 = -1, b0 = -1;
            for (int a = 0; a < g; ++a)
                for (int b = a + 1; b < g; ++b)
                    if (diameter[a] <= widest && diameter[b] <= widest &&
                        (a0 < 0 || D[static_cast<std::size_t>(a) * g + b] > D[static_cast<std::size_t>(a0) * g + b0]))
                        a0 = a, b0 = b;
            if (a0 < 0) continue;
            std::vector<int> pick = {a0, b0};
            std::vector<double> gap(g); // distance to the nearest chosen group
            for (int c = 0; c < g; ++c)
                gap[c] = std::min(D[static_cast<std::size_t>(c) * g + a0], D[static_cast<std::size_t>(c) * g + b0]);
            std::vector<char> in(g, 0);
            in[a0] = in[b0] = 1;
            while (static_cast<int>(pick.size()) < max_groups) {
                int far = -1;
                for (int c = 0; c < g; ++c) {
                    if (in[c] || diameter[c] > widest) continue;
                    gap[c] = std::min(gap[c], D[static_cast<std::size_t>(c) * g + pick.back()]);
                    if (far < 0 || gap[c] > gap[far]) far = c;
                }
                if (far < 0 || !(gap[far] > 0.0)) break; // the rest meet a chosen group
                in[far] = 1;
                pick.push_back(far);
            }
            const int p = static_cast<int>(pick.size());
            const int cities = p + (closed_ ? 0 : 1); // open: a depot at distance 0
            if (cities < 3) continue;
            auto dist = [&](int i, int j) {
                return i >= p || j >= p ? 0.0 : D[static_cast<std::size_t>(pick[i]) * g + pick[j]];
            };
            graph::tsp_options o;
            o.lim = lim;
            const graph::tsp_result r = graph::solve_tsp(cities, dist, o);
            best = std::max(best, r.status == termination::optimal ? r.length : r.bound);
            if (lim.time.exhausted()) break;
        }
        return best;
    }

    /// A lower bound on every route through p.
    double through_node(int p) const { return node_[p]; }

    /// A lower bound on every route that steps from p to q (or back).
    double through_step(int p, int q) const {
        const double pq = d_[index(p, q)];
        double best = closed_ ? 2.0 * pq : pq;
        for (int R : pair_groups_) {
            double rest = inf;
            for (int r : groups_[R]) {
                const double via = closed_ ? d_[index(q, r)] + d_[index(r, p)] : std::min(d_[index(p, r)], d_[index(q, r)]);
                rest = std::min(rest, via);
            }
            best = std::max(best, pq + rest);
        }
        return std::max({best, node_[p], node_[q]});
    }

private:
    static constexpr double inf = std::numeric_limits<double>::infinity();
    std::size_t index(int a, int b) const { return static_cast<std::size_t>(a) * n_ + b; }
    /// D(R_a, R_b) = min over r in R_a of d(r, R_b).
    double set_distance(std::size_t a, std::size_t b) const {
        double ab = inf;
        for (int r : groups_[a]) ab = std::min(ab, to_group_[b * n_ + r]);
        return ab;
    }

    int n_;
    bool closed_;
    std::vector<double> d_;
    std::vector<std::vector<int>> groups_;
    std::vector<double> to_group_;
    std::vector<double> node_;
    std::vector<int> pair_groups_;
};

} // namespace scanplan::scan::detail
