// LS+OneStep: LocalSearch's plan as the MIP start of OneStep, in one time budget
// (the same optimum as OneStep, often sooner).
#pragma once

#include "../geometry/scene_geometry.hpp"
#include "local_search.hpp"
#include "one_step.hpp"
#include "plan.hpp"
#include "plan_options.hpp"

namespace scanplan::scan {

/// LS+OneStep: LocalSearch's plan as the MIP start of OneStep (the same
/// optimum as OneStep, often sooner). The time limit covers both;
/// LocalSearch (with its TwoStep start) has at most half of it.
inline plan solve_ls_one_step(const geometry::scene_geometry& g, const plan_options& opt) {
    const stopwatch clock;
    const plan ls = solve_local_search(g, detail::time_share(opt, 0.5));
    if (ls.standpoints.size() <= 1 || ls.status == termination::infeasible) {
        plan out = ls;
        out.method = plan_method::ls_onestep;
        return out;
    }
    plan out = solve_one_step(g, opt, &ls);
    out.method = plan_method::ls_onestep;
    out.nodes += ls.nodes;
    out.time_s = clock.elapsed_s();
    return out;
}

} // namespace scanplan::scan
