// The one tolerance object passed down through every algorithm: no literal
// epsilons in solver code.
#pragma once

namespace scanplan {

struct tolerances {
    double primal_feasibility = 1e-7; ///< bound and row violation accepted as feasible
    double dual_feasibility = 1e-7;   ///< reduced-cost sign violation accepted as optimal
    double pivot = 1e-7;              ///< smallest pivot magnitude the ratio tests accept
    double zero = 1e-12;              ///< entries below this are dropped as numerical noise
    double integrality = 1e-6;        ///< distance to an integer accepted as integral
    double cut_violation = 1e-6;      ///< smallest violation for a cut to be added
    double solution_check = 1e-6;     ///< row/bound violation (relative to 1 + |value|) a candidate solution may have
};

} // namespace scanplan
