// Exit codes of the scanplan program, one per kind of outcome, so scripts can
// tell bad input from an infeasible model from a stopped solve.
#pragma once

#include <scanplan/core/status.hpp>

namespace scanplan::cli {

enum exit_code : int {
    exit_ok = 0,          ///< solved (optimal, or a heuristic such as LocalSearch finished)
    exit_internal = 1,    ///< internal or numerical failure
    exit_bad_input = 2,   ///< unreadable file, malformed input, bad flags
    exit_infeasible = 3,  ///< the model has no solution
    exit_unbounded = 4,   ///< the objective is unbounded
    exit_stopped = 5,     ///< a time/iteration limit or Ctrl-C stopped the solve
};

inline int exit_code_for(termination t) {
    switch (t) {
    case termination::optimal:
    case termination::feasible: return exit_ok;
    case termination::infeasible: return exit_infeasible;
    case termination::unbounded:
    case termination::infeasible_or_unbounded: return exit_unbounded;
    default: return is_limit(t) ? exit_stopped : exit_internal;
    }
}

} // namespace scanplan::cli
