// Bound-based reductions of OneStep's tour level: candidates and candidate
// pairs that no route as short as the incumbent can use are left out.
#pragma once

#include <algorithm>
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
            for (std::size_t b = a + 1; b < groups_.size(); ++b) {
                double ab = inf;
                for (int r : groups_[a]) ab = std::min(ab, to_group_[b * n_ + r]);
                far = std::max(far, ab);
            }
        return closed_ ? 2.0 * far : far;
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

    int n_;
    bool closed_;
    std::vector<double> d_;
    std::vector<std::vector<int>> groups_;
    std::vector<double> to_group_;
    std::vector<double> node_;
    std::vector<int> pair_groups_;
};

} // namespace scanplan::scan::detail
