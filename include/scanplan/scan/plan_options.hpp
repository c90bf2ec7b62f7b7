// plan_options: what a planner is asked for: method, formulation, redundancy,
// tour shape, limits, logging and the LocalSearch parameters.
#pragma once

#include "../core/limits.hpp"
#include "../core/log.hpp"
#include "method.hpp"

#include <string>

namespace scanplan::scan {

struct plan_options {
    plan_method method = plan_method::twostep;              ///< the CLI's default is automatic ("auto")
    plan_formulation formulation = plan_formulation::standard; ///< "default" or "paper" (scan/method.hpp)
    int redundancy = 1;                  ///< 1 connected, k >= 2 after-pruning-k-edge-connected
    bool closed_tour = true;
    limits lim{};
    logger log{};
    unsigned seed = 0;                   ///< LocalSearch order and LP perturbation (0: the defaults)
    bool zero_half_cuts = false;         ///< zero-half cuts (mip_options::zero_half_cuts) in the count level's branch-and-cut (off: they change which optimal set level 1 returns, waterloo_a's TwoStep tour 454.79 -> 470.54 m, and prove no count)
    int ls_neighbours = 2;               ///< LocalSearch: np, the route neighbours optimized with each standpoint (even)
    int ls_iterations = 2;               ///< LocalSearch: i, passes over the shuffled standpoints
    int ls_restarts = 4;                 ///< LocalSearch: further runs of the i passes from the start, each shuffled anew, while time is left (best kept)
    int ls_candidates = 40;              ///< LocalSearch: free candidates per subproblem (nearest to the window)
};

} // namespace scanplan::scan
