// Level-1 reduced-cost fixing for level 2: the candidates and candidate pairs that no plan
// with at most the proven (or the start's) number of standpoints can use, by the cover LP.
#pragma once

#include "../../model/cuts.hpp"
#include "../../model/incremental_lp.hpp"
#include "../../model/solve.hpp"
#include "cover_level.hpp"
#include "network_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace scanplan::scan::detail {

/// Rounds of the cover LP's cut loop (count_fixing_of).
inline constexpr int count_fixing_rounds = 30;

/// What the cover level's LP relaxation proves about every network
/// solution: its number of chosen free nodes is at least `lp_bound` +
/// sum of `cost[v]` over the chosen nodes v. A node whose cost alone, or a
/// pair whose two costs, lift the bound past `max_chosen` appears in no
/// solution with at most `max_chosen` chosen free nodes.
///
/// Validity does not rest on the simplex's accuracy: for any row multipliers
/// y (here the LP's duals), d = c - A'y is computed anew and, for every x
/// within the column bounds and rows, c'x = y'Ax + d'x >= sum_i min(y_i L_i,
/// y_i U_i) + sum_j min(d_j l_j, d_j u_j) (a row term is -inf when its dual
/// has the sign of an infinite row bound; Neumaier and Shcherbina's safe
/// bound). A node column (bounds [0, 1]) at value 1 adds max(d_v, 0) to
/// that sum. The margin absorbs rounding in the sums.
struct count_fixing {
    double lp_bound = -std::numeric_limits<double>::infinity();
    std::vector<double> cost; ///< per node: max(d_v, 0) (0 for fixed and banned nodes)
    double max_chosen = 0.0;
    static constexpr double margin = 1e-6;

    bool excludes(int v) const { return !cost.empty() && lp_bound + cost[v] > max_chosen + margin; }
    bool excludes(int a, int b) const { return !cost.empty() && lp_bound + cost[a] + cost[b] > max_chosen + margin; }
};

/// The fixing for network solutions with at most `max_chosen` chosen free
/// nodes, from the cover LP with the network's cuts at fractional points
/// (connectivity, and for k >= 2 the bridge and core cuts) as rows. Returns no fixing (cost empty) when the LP does not solve to
/// optimality within the limits or its bound is not finite.
inline count_fixing count_fixing_of(const network_problem& np, int max_chosen, const level_options& o) {
    count_fixing out;
    out.max_chosen = max_chosen;
    cover_model cm = build_cover_level(np);
    for (var v : cm.m.vars()) cm.m.set_type(v, var_type::continuous);
    network_separators seps(np, cm.network);
    const solve_options so = solve_options_for(o);
    lp::simplex_options lo = so.mip.lp;
    lo.lim = o.lim;
    lo.tol = so.mip.tol;
    // The cut loop on the live LP (re-solved warm): the network's cuts at each LP point (valid
    // for every plan) become rows, until none is found, the bound stalls or the rounds run out.
    incremental_lp lp(cm.m, lo);
    termination t = lp.solve();
    if (t != termination::optimal) return out;
    std::vector<double> y(lp.duals().begin(), lp.duals().end()); // the last optimal LP's duals
    double last_bound = -std::numeric_limits<double>::infinity();
    for (int round = 0; round < count_fixing_rounds && t == termination::optimal; ++round) {
        if (lp.objective_value() < last_bound + 1e-4 * std::max(1.0, std::abs(last_bound))) break;
        last_bound = lp.objective_value();
        mip::cut_sink sink;
        seps.separate(lp.values(), sink);
        if (sink.empty() || o.lim.time.exhausted()) break;
        for (const mip::cut& c : sink.cuts()) lp.add_constraint(to_constraint(cm.m, c));
        t = lp.solve();
        if (t == termination::optimal) y.assign(lp.duals().begin(), lp.duals().end());
    }
    // Rows added after the last optimal solve get multiplier 0 (any multipliers are valid).
    const lp::lp_problem p = cm.m.lower();
    y.resize(static_cast<std::size_t>(p.num_rows()), 0.0);
    // Any multipliers give a valid bound; a dual whose sign would meet an infinite row bound
    // (rounding noise) is set to 0 rather than making the bound -inf.
    for (int i = 0; i < p.num_rows(); ++i)
        if ((y[i] > 0 && !std::isfinite(p.row_lower[i])) || (y[i] < 0 && !std::isfinite(p.row_upper[i]))) y[i] = 0.0;
    const double big = std::numeric_limits<double>::infinity();
    double bound = p.objective_offset;
    for (int i = 0; i < p.num_rows(); ++i) {
        if (y[i] > 0) bound += std::isfinite(p.row_lower[i]) ? y[i] * p.row_lower[i] : -big;
        else if (y[i] < 0) bound += std::isfinite(p.row_upper[i]) ? y[i] * p.row_upper[i] : -big;
    }
    std::vector<double> d(p.cost);
    for (int j = 0; j < p.num_cols(); ++j)
        for (int k = p.matrix.start[j]; k < p.matrix.start[j + 1]; ++k) d[j] -= p.matrix.value[k] * y[p.matrix.index[k]];
    for (int j = 0; j < p.num_cols(); ++j) {
        if (d[j] > 0) bound += std::isfinite(p.col_lower[j]) ? d[j] * p.col_lower[j] : -big;
        else if (d[j] < 0) bound += std::isfinite(p.col_upper[j]) ? d[j] * p.col_upper[j] : -big;
    }
    if (!std::isfinite(bound)) return out;
    out.lp_bound = bound;
    out.cost.assign(static_cast<std::size_t>(np.nodes), 0.0);
    for (int v = 0; v < np.nodes; ++v) {
        const int j = cm.network.x[v].index(); // x_v is column v (add_network)
        // Only a node column that may take 1 from 0 adds to the bound (fixed and banned ones are
        // settled; their term is already in the sum at their only value).
        if (p.col_lower[j] == 0.0 && p.col_upper[j] == 1.0) out.cost[v] = std::max(d[j], 0.0);
    }
    return out;
}

} // namespace scanplan::scan::detail
