// The node set behind an edge cut row, kept for column generation: from it a new
// edge column (an edge priced in later) gets its coefficient in the row.
#pragma once

#include <vector>

namespace scanplan::graph {

/// A cut row's edge part, as the separators of this layer write it: coefficient
/// 1 on every edge with exactly one end in the shore (`crossing`, z(delta(S)))
/// or with both ends in it (the inside form y(E(T))). The row's node terms do
/// not depend on the edges.
struct edge_cut_shore {
    std::vector<char> in; ///< per node: in the shore
    bool crossing = true;

    double coefficient(int a, int b) const {
        return crossing ? (in[a] != in[b] ? 1.0 : 0.0) : (in[a] && in[b] ? 1.0 : 0.0);
    }
};

} // namespace scanplan::graph
