// solve_plan: the scan-planning methods over a scene's geometry (TwoStep,
// OneStep, LocalSearch, LS+OneStep, auto), dispatched on plan_options::method.
#pragma once

#include "auto_method.hpp"
#include "local_search.hpp"
#include "ls_one_step.hpp"
#include "one_step.hpp"
#include "plan.hpp"
#include "plan_options.hpp"
#include "two_step.hpp"

#include <string>

namespace scanplan::scan {

/// Dispatches on opt.method: twostep, onestep, localsearch, ls+onestep, auto.
inline plan solve_plan(const geometry::scene_geometry& g, const plan_options& opt) {
    if (opt.method == plan_method::twostep) return solve_two_step(g, opt);
    if (opt.method == plan_method::onestep) return solve_one_step(g, opt);
    if (opt.method == plan_method::localsearch) return solve_local_search(g, opt);
    if (opt.method == plan_method::ls_onestep) return solve_ls_one_step(g, opt);
    if (opt.method == plan_method::automatic) return solve_auto(g, opt);
    throw invalid_argument("scan.method", "unknown method " + std::to_string(static_cast<int>(opt.method)) +
                                              " (not a plan_method)");
}

} // namespace scanplan::scan
