// Termination statuses shared by the LP and MIP solvers, with their stable
// lower-case names as used in the CLI's JSON output.
#pragma once

#include <string_view>

namespace scanplan {

enum class termination {
    not_solved,
    optimal,
    infeasible,
    unbounded,
    infeasible_or_unbounded,
    iteration_limit,
    time_limit,
    node_limit,
    gap_limit,
    interrupted,
    numerical_error,
    feasible, ///< a solution without a proof of optimality (a heuristic that finished)
};

constexpr std::string_view to_string(termination t) noexcept {
    switch (t) {
    case termination::not_solved: return "not_solved";
    case termination::optimal: return "optimal";
    case termination::infeasible: return "infeasible";
    case termination::unbounded: return "unbounded";
    case termination::infeasible_or_unbounded: return "infeasible_or_unbounded";
    case termination::iteration_limit: return "iteration_limit";
    case termination::time_limit: return "time_limit";
    case termination::node_limit: return "node_limit";
    case termination::gap_limit: return "gap_limit";
    case termination::interrupted: return "interrupted";
    case termination::numerical_error: return "numerical_error";
    case termination::feasible: return "feasible";
    }
    return "unknown";
}

/// True when the solver stopped because of a limit or a stop request
/// rather than a proof.
constexpr bool is_limit(termination t) noexcept {
    return t == termination::iteration_limit || t == termination::time_limit ||
           t == termination::node_limit || t == termination::gap_limit ||
           t == termination::interrupted;
}

} // namespace scanplan
