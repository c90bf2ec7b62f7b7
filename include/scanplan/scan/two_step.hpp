// TwoStep: the fewest standpoints with a registrable network (set cover with
// connectivity cuts), then the exact shortest tour over them (graph::solve_tsp).
#pragma once

#include "../geometry/scene_geometry.hpp"
#include "detail/planning_kit.hpp"
#include "plan.hpp"
#include "plan_options.hpp"

namespace scanplan::scan {

/// TwoStep. Level 1: min sum x_p s.t. every coverage row is met, the fixed
/// standpoints are chosen, and the chosen standpoints' registration network
/// is connected (vertex-cut inequalities, also at fractional points; the
/// paper formulation: single-commodity flow), with redundancy 2 also edge
/// variables and the paper's bridge cuts (eq. 15), with redundancy k >= 3
/// edge and core variables and core cuts (network_separators). Level 2: the exact
/// shortest closed (or open) tour over the chosen standpoints. `start` (a plan
/// of the same scene) is level 1's MIP start, its dominated candidates
/// replaced by the ones that dominate them; without one, a greedy cover.
inline plan solve_two_step(const geometry::scene_geometry& g, const plan_options& opt, const plan* start = nullptr) {
    return detail::fewest_then_shortest_tour(g, opt, start);
}

} // namespace scanplan::scan
