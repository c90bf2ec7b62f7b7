// simplex_options and simplex_statistics: the settings of lp::simplex_solver
// (tolerances, limits, algorithm, refactor interval, perturbation) and its counts.
#pragma once

#include "../core/limits.hpp"
#include "../core/tolerances.hpp"

#include <cstdint>

namespace scanplan::lp {

enum class simplex_algorithm {
    automatic, ///< dual simplex when the basis is dual feasible (after bound flips), else primal
    primal,    ///< primal simplex only (phase 1 and 2)
};

struct simplex_options {
    tolerances tol{};
    limits lim{};
    simplex_algorithm algorithm = simplex_algorithm::automatic;
    bool scale = true;
    int refactor_interval = 100; ///< basis updates between fresh LU factorizations
    int stall_before_perturbation = 30; ///< degenerate primal steps in a row before costs are perturbed
    /// automatic: a dual infeasible start goes through the dual phase 1 (auxiliary problem) first.
    /// Off by default: on Netlib it halves some solves and slows others 10x (docs/lp-engine.md).
    bool dual_phase1 = false;
    bool perturb_dual = false; ///< the dual simplex perturbs costs after stall_before_perturbation degenerate pivots (off: as dual_phase1)
    unsigned seed = 20240611u;           ///< seed of the cost perturbation (same seed, same pivots)
};

struct simplex_statistics {
    std::int64_t iterations = 0; ///< pivots and primal bound flips of the last solve()
    std::int64_t primal_iterations = 0;
    std::int64_t dual_iterations = 0;
    std::int64_t bound_flips = 0;
    std::int64_t dual_fallbacks = 0;   ///< dual simplex runs ended in numerical trouble, the primal simplex went on
    std::int64_t dual_phase1_runs = 0; ///< runs of the dual phase 1 (auxiliary problem) of the last solve()
    std::int64_t factorizations = 0;
    std::int64_t basis_repairs = 0;
    std::int64_t unscaled_cleanups = 0; ///< optima re-solved with tighter tolerances after the unscaled check failed
    double seconds = 0.0;
};

} // namespace scanplan::lp
