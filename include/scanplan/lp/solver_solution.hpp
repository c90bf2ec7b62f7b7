// solver_solution: another solver's (CBC's, HiGHS's) answer to an exported model as plain data:
// status, objective, column values by name; io::read_solver_solution fills it, scan reads it.
#pragma once

#include "../core/status.hpp"

#include <cmath>
#include <cstddef>
#include <string>
#include <unordered_map>

namespace scanplan::lp {

struct solver_solution {
    std::string format;                 ///< "cbc" or "highs"
    std::string status;                 ///< the solver's status text, as written
    bool optimal = false;               ///< the solver reports a proven optimum
    bool has_solution = false;          ///< column values are a solution (not infeasible, not "no integer solution")
    bool proved_infeasible = false;     ///< the solver reports the model infeasible (not merely no solution found)
    termination stopped_by = termination::feasible; ///< a non-optimal solution's limit: time_limit, node_limit or feasible
    double objective = std::nan("");
    std::unordered_map<std::string, double> values; ///< by column name
    std::unordered_map<std::string, std::size_t> line_of; ///< line of each column's value (1-based)
    std::string file;
};

} // namespace scanplan::lp
