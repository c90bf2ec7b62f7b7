// The cover level (level 1 of TwoStep and OneStep, and LocalSearch's windows' count):
// the fewest chosen nodes of a network problem, as a model solved by branch-and-cut.
#pragma once

#include "../../model/model.hpp"
#include "../../model/solve.hpp"
#include "greedy_cover.hpp"
#include "network_model.hpp"

#include <utility>
#include <vector>

namespace scanplan::scan::detail {

/// The cover level as a model:  min x(free nodes)  over the network part
/// (add_network). Its variables are the network's.
struct cover_model {
    model m{"cover_level"};
    network_vars network;
};

inline cover_model build_cover_level(const network_problem& np) {
    cover_model cm;
    cm.network = add_network(cm.m, np);
    cm.m.set_objective(chosen_free_nodes(np, cm.network));
    return cm;
}

/// Covering level: the fewest chosen free nodes of the network problem.
/// `start` (chosen nodes) is a MIP start when non-empty; with
/// `greedy_heuristic` the search runs greedy_cover on its node LPs.
inline level_result solve_cover_level(const network_problem& np, const std::vector<int>& start,
                                      const level_options& o, bool greedy_heuristic = false) {
    cover_model cm = build_cover_level(np);
    solve_options so = solve_options_for(o);
    so.mip.zero_half_cuts = o.zero_half_cuts;
    network_separators seps(np, cm.network);
    seps.attach(so);
    if (greedy_heuristic) so.add_heuristic(greedy_cover_heuristic(np, cm.network, cm.m.num_vars()));
    if (!start.empty()) {
        std::vector<double> s(static_cast<std::size_t>(cm.m.num_vars()), 0.0);
        start_network(s, np, cm.network, start);
        cm.m.set_start(s);
    }
    return level_result_of(solve(cm.m, so), cm.network);
}

} // namespace scanplan::scan::detail
