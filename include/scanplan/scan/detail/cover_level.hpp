// The cover level (level 1 of TwoStep and OneStep, and LocalSearch's windows' count):
// the fewest chosen nodes of a network problem, by branch-and-cut.
#pragma once

#include "../../mip/branch_and_cut.hpp"
#include "network_model.hpp"

#include <utility>
#include <vector>

namespace scanplan::scan::detail {

/// Covering level: min (number of chosen free nodes) over the network
/// problem. `start` (chosen nodes) is a MIP start when non-empty.
inline level_result solve_cover_level(const network_problem& np, const std::vector<int>& start,
                                      const level_options& o,
                                      mip::heuristic heuristic = {}) {
    lp::lp_problem p;
    lp::problem_builder build(p);
    const network_columns c = add_network(build, np, 1.0);
    build.finish();
    mip::branch_and_cut<> bc(p, mip_options_for(o));
    network_separators seps(np, c);
    seps.attach(bc);
    if (heuristic) bc.add_heuristic(std::move(heuristic));
    if (!start.empty()) {
        std::vector<double> s(p.cost.size(), 0.0);
        start_network(s, np, c, start);
        bc.add_start(s);
    }
    return solve_level(bc, c);
}

} // namespace scanplan::scan::detail
