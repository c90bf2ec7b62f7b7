// The column bounds of a branch-and-cut search: global bounds (valid at every
// node) and the bounds in the LP now, with the bound changes that make a node.
#pragma once

#include "../lp/basis.hpp"
#include "../lp/lp_problem.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

namespace scanplan::mip {

/// One tightening of column `col` to [lo, up].
struct bound_change {
    int col;
    double lo, up;
};

/// Global bounds start as the problem's (integer columns rounded inwards) and
/// only tighten by proofs valid everywhere (root reduced-cost fixing, root
/// strong branching). A node is the global bounds tightened by its changes.
class node_domain {
public:
    node_domain() = default;
    node_domain(const lp::lp_problem& p, const std::vector<char>& is_int, double integrality_tol)
        : global_lo_(p.col_lower), global_up_(p.col_upper) {
        for (std::size_t j = 0; j < global_lo_.size(); ++j)
            if (is_int[j]) {
                global_lo_[j] = std::ceil(global_lo_[j] - integrality_tol);
                global_up_[j] = std::floor(global_up_[j] + integrality_tol);
            }
    }

    /// Some column's global bounds are empty: the problem is infeasible.
    bool empty() const {
        for (std::size_t j = 0; j < global_lo_.size(); ++j)
            if (global_lo_[j] > global_up_[j]) return true;
        return false;
    }

    /// Starts tracking `lp` (built with the problem's bounds) and loads the global bounds into it.
    template <class Lp>
    void attach(Lp& lp, const lp::lp_problem& p) {
        cur_lo_ = p.col_lower;
        cur_up_ = p.col_upper;
        for (int j = 0; j < num_cols(); ++j) set(lp, j, global_lo_[j], global_up_[j]);
    }

    /// Sets the LP bounds to the global bounds tightened by `changes`. O(n):
    /// every column is compared, so bounds tightened directly at an earlier
    /// node (reduced-cost fixing, strong branching) never leak into this one.
    template <class Lp>
    void apply(Lp& lp, const std::vector<bound_change>& changes) {
        target_lo_ = global_lo_;
        target_up_ = global_up_;
        for (const auto& c : changes) {
            target_lo_[c.col] = std::max(target_lo_[c.col], c.lo);
            target_up_[c.col] = std::min(target_up_[c.col], c.up);
        }
        for (int j = 0; j < num_cols(); ++j) set(lp, j, target_lo_[j], std::max(target_lo_[j], target_up_[j]));
    }

    /// Sets column j's LP bounds (a no-op when unchanged).
    template <class Lp>
    void set(Lp& lp, int j, double lo, double up) {
        if (cur_lo_[j] == lo && cur_up_[j] == up) return;
        cur_lo_[j] = lo;
        cur_up_[j] = up;
        lp.set_col_bounds(j, lo, up);
    }

    /// Tightens column j globally (a proof valid at every node) and in the LP.
    template <class Lp>
    void tighten_globally(Lp& lp, int j, double lo, double up) {
        global_lo_[j] = lo;
        global_up_[j] = up;
        set(lp, j, lo, up);
    }

    int num_cols() const { return static_cast<int>(global_lo_.size()); }
    double lo(int j) const { return cur_lo_[j]; }
    double up(int j) const { return cur_up_[j]; }
    const std::vector<double>& lower() const { return cur_lo_; }
    const std::vector<double>& upper() const { return cur_up_; }

private:
    std::vector<double> global_lo_, global_up_, cur_lo_, cur_up_, target_lo_, target_up_;
};

/// A stored basis extended by basic logicals for the rows added since.
inline lp::basis with_new_rows_basic(const lp::basis& b, int num_rows) {
    lp::basis e = b;
    e.row_status.resize(num_rows, lp::basis_status::basic);
    return e;
}

/// A stored basis after rows left the LP (`row_map`: old row -> new row, -1 removed; the stored basis may
/// have fewer rows than the map, those added after it was taken): the kept rows' statuses. Empty when a
/// removed row was nonbasic in it (taking the row out would leave it one basic variable too many).
inline std::optional<lp::basis> without_removed_rows(const lp::basis& b, const std::vector<int>& row_map) {
    lp::basis e;
    e.col_status = b.col_status;
    for (std::size_t i = 0; i < b.row_status.size(); ++i) {
        if (row_map[i] >= 0)
            e.row_status.push_back(b.row_status[i]);
        else if (b.row_status[i] != lp::basis_status::basic)
            return std::nullopt;
    }
    return e;
}

} // namespace scanplan::mip
