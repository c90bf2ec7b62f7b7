// The one place that turns what a planning run proved (the count of standpoints, the
// tour) into a plan's status, optimal flag, gap and bounds.
#pragma once

#include "../../core/status.hpp"
#include "../plan.hpp"

#include <algorithm>
#include <cstddef>

namespace scanplan::scan::detail {

/// What one level of a planning run established.
struct level_proof {
    /// optimal: proven; a limit (time_limit, node_limit, interrupted): the search stopped;
    /// feasible: not searched exactly (a heuristic level); anything else: the search failed.
    termination status = termination::not_solved;
    double bound = 0.0; ///< proven lower bound on the level's objective (0: none)
};

/// What a planning run proved. `count`: the number of standpoints (fixed
/// ones included). `tour`: the tour length, over the scope the planner's
/// bound has: TwoStep's holds for its own standpoints, OneStep's for every
/// plan with that many standpoints, LocalSearch has none (bound 0).
struct plan_proof {
    level_proof count;
    level_proof tour;
};

/// Writes p's optimal, status, gap, bound_standpoints and bound_tour_length
/// from the proof (p's standpoints and tour_length already set):
///  - optimal: both levels proven;
///  - status: `optimal` when so; else `interrupted` when either level was;
///    else the count's when it stopped at a limit; else the tour's when it is
///    not proven; else the count's;
///  - gap: 0 when optimal; while the count is not proven, its relative gap
///    (count - bound) / max(1, count); else the tour's (tour - bound) / max(1, tour).
inline void compose_status(plan& p, const plan_proof& proof) {
    const bool count_proven = proof.count.status == termination::optimal;
    const bool tour_proven = proof.tour.status == termination::optimal;
    p.bound_standpoints = proof.count.bound;
    p.bound_tour_length = proof.tour.bound;
    p.optimal = count_proven && tour_proven;
    if (p.optimal)
        p.status = termination::optimal;
    else if (proof.count.status == termination::interrupted || proof.tour.status == termination::interrupted)
        p.status = termination::interrupted;
    else if (is_limit(proof.count.status))
        p.status = proof.count.status;
    else if (!tour_proven)
        p.status = proof.tour.status;
    else
        p.status = proof.count.status;
    const double count = static_cast<double>(p.standpoints.size());
    if (p.optimal)
        p.gap = 0.0;
    else if (!count_proven)
        p.gap = std::max(0.0, count - proof.count.bound) / std::max(1.0, count);
    else
        p.gap = std::max(0.0, p.tour_length - proof.tour.bound) / std::max(1.0, p.tour_length);
}

/// The count proof a plan carries: proven when its bound meets its standpoints.
inline level_proof count_proof_of(const plan& p) {
    const bool proven = !p.standpoints.empty() && p.bound_standpoints >= static_cast<double>(p.standpoints.size()) - 0.5;
    return {proven ? termination::optimal : (is_limit(p.status) ? p.status : termination::feasible), p.bound_standpoints};
}

} // namespace scanplan::scan::detail
