// Options and statistics of the branch-and-cut driver: limits, tolerances,
// separation rounds, branching and heuristic settings.
#pragma once

#include "../core/limits.hpp"
#include "../core/log.hpp"
#include "../core/tolerances.hpp"
#include "../lp/simplex.hpp"

#include <cstdint>
#include <functional>
#include <span>
#include <string_view>

namespace scanplan::mip {

struct mip_options {
    tolerances tol{};
    limits lim{};                    ///< time, nodes, gap, stop flag (iteration_limit is not used)
    logger log{};
    double log_interval_s = 5.0;     ///< seconds between progress lines (also one per incumbent)
    unsigned seed = 20240611u;       ///< seed of the LP cost perturbation; the search has no other randomness
    lp::simplex_options lp{};        ///< node LP options (tolerances, seed and limits are set by the driver)

    int root_cut_rounds = 40;        ///< separation rounds at the root
    int node_cut_rounds = 3;         ///< separation rounds at other nodes (user separators)
    int tailing_off_rounds = 3;      ///< stop separating after this many rounds without progress
    double tailing_off_gain = 1e-4;  ///< relative bound gain that counts as progress
    int tree_cut_age = 10;           ///< below the root, a cut slack at this many node LPs in a row leaves the LP (it stays in the pool and comes back when violated; 0: cuts stay)
    int tree_cut_purge_nodes = 20;   ///< aged cuts are looked for every this many nodes ...
    int tree_cut_purge_rows = 20;    ///< ... and taken out when there are at least this many
    bool gomory_cuts = true;         ///< Gomory mixed-integer cuts at the root
    int gomory_per_round = 50;       ///< at most this many Gomory cuts per round
    bool knapsack_cuts = true;       ///< lifted knapsack cover cuts from the model's rows
    int knapsack_per_round = 100;    ///< at most this many knapsack cover cuts per round
    int knapsack_tree_cuts = 200;    ///< below the root, knapsack rounds stop once this many were added there (0: root only)
    bool clique_cuts = true;         ///< clique cuts from the conflict graph of the binaries (rows' pairwise conflicts)
    int clique_per_round = 100;      ///< at most this many clique cuts per round
    int clique_tree_cuts = 200;      ///< below the root, clique rounds stop once this many were added there (0: root only)
    bool cmir_cuts = true;           ///< complemented mixed-integer rounding cuts from aggregated model rows
    int cmir_per_round = 50;         ///< at most this many c-MIR cuts per round
    int cmir_tree_cuts = 20;         ///< below the root, c-MIR rounds stop once this many were added there (0: root only)
    int cmir_tree_misses = 10;       ///< ... or once this many c-MIR rounds in a row there added none
    bool zero_half_cuts = false;     ///< zero-half ({0,1/2}-Chvatal-Gomory) cuts from the model's integer rows
    int zero_half_per_round = 50;    ///< at most this many zero-half cuts per round
    int zero_half_tree_cuts = 0;     ///< below the root, zero-half rounds stop once this many were added there (0: root only)
    bool zero_half_pool_rows = false; ///< ... also from the integer cut and lazy rows in the LP (cuts of higher rank)

    int best_estimate_interval = 0; ///< with an incumbent, every k-th node by best estimate (0: only before the first)
    int reliability = 4;             ///< pseudocost observations that make a variable reliable
    int strong_candidates = 8;       ///< unreliable candidates evaluated by strong branching
    int strong_iterations = 60;      ///< dual simplex iterations per strong-branching child

    bool presolve = true;              ///< MIP presolve (mip/presolve.hpp) before the search; skipped with separators or heuristics
    bool presolve_bounds = true;       ///< ... bound propagation, fixed columns, singleton and redundant rows
    bool presolve_coefficients = true; ///< ... coefficient tightening on integer columns
    bool presolve_probing = true;      ///< ... probing on binaries
    bool presolve_parallel = true;     ///< ... parallel columns (merged, or fixed by dominance)
    bool presolve_dominated = true;    ///< ... dominated columns fixed at a bound
    bool presolve_implied_integers = true; ///< ... implied-integer continuous columns flagged
    double presolve_probing_seconds = 2.0; ///< at most this long probing (and about 100 passes over the matrix)

    bool reduced_cost_fixing = true; ///< tighten bounds by reduced costs against the incumbent
    bool rounding_heuristic = true;  ///< lock-based simple rounding at every node
    int dive_every = 25;             ///< run the diving heuristic every this many nodes (0: never)
    int dive_every_before_incumbent = 10; ///< ... this many while there is no incumbent (0: as dive_every)
    int dive_depth = 200;            ///< at most this many fixings per dive
    int pump_rounds = 200;           ///< feasibility pump (mip/feasibility_pump.hpp) at the root without an incumbent: LP solves at most (0: off)
    int pump_stage_rounds = 50;      ///< ... restarted (another seed) after this many without a solution, and after each solution
    double pump_time_share = 0.25;   ///< ... for at most this share of the time left
    int rens_node_limit = 500;       ///< RENS and RINS (mip/rens.hpp) sub-MIPs search at most this many nodes (0: neither runs)
    double rens_min_fixed = 0.5;     ///< ... and run only when at least this fraction of the integer columns is fixed
    double rens_time_share = 0.2;    ///< ... each for at most this share of the time left
    int rens_every = 50;             ///< RENS at the root, then every this many nodes: RINS with an incumbent, else RENS (0: root only)

    /// Called with each accepted incumbent (the columns of the problem solved) and what found it
    /// ("rens", "diving", "lp", ...). With the presolve on, the search runs on the reduced problem
    /// and only its final solution is reported here (source "presolved search").
    std::function<void(std::span<const double> x, std::string_view source)> on_incumbent{};
};

struct mip_statistics {
    std::int64_t nodes = 0;
    std::int64_t lp_iterations = 0;
    std::int64_t cuts = 0;          ///< cut rows added to the LP (separators, Gomory, knapsack covers, cliques, c-MIR, zero-half)
    std::int64_t lazy = 0;          ///< lazy constraint rows added by enforce()
    std::int64_t cuts_aged_out = 0; ///< cut rows taken out of the LP below the root after tree_cut_age slack node LPs
    std::int64_t warm_bases_lost = 0; ///< open nodes whose stored basis held an aged-out row as nonbasic (they start from the LP's basis)
    std::int64_t gomory = 0;          ///< of `cuts`: Gomory mixed-integer cuts
    std::int64_t knapsack_covers = 0; ///< of `cuts`: lifted knapsack cover cuts
    std::int64_t knapsack_tree = 0;   ///< of `knapsack_covers`: added below the root
    std::int64_t cliques = 0;         ///< of `cuts`: clique cuts
    std::int64_t clique_tree = 0;     ///< of `cliques`: added below the root
    std::int64_t cmir = 0;            ///< of `cuts`: complemented mixed-integer rounding cuts
    std::int64_t cmir_tree = 0;       ///< of `cmir`: added below the root
    std::int64_t zero_half = 0;       ///< of `cuts`: zero-half cuts
    std::int64_t zero_half_tree = 0;  ///< of `zero_half`: added below the root
    std::int64_t strong_branchings = 0;
    std::int64_t incumbents = 0;
    std::int64_t reduced_cost_fixings = 0;
    std::int64_t submip_runs = 0;                ///< RENS and RINS sub-MIPs solved
    std::int64_t submip_nodes = 0;               ///< nodes of those sub-MIPs (not in `nodes`)
    std::int64_t heuristic_solutions_rens = 0;   ///< incumbents found by RENS
    std::int64_t heuristic_solutions_rins = 0;   ///< incumbents found by RINS
    std::int64_t pump_lp_solves = 0;             ///< LP solves of the feasibility pump
    std::int64_t heuristic_solutions_pump = 0;   ///< incumbents found by the feasibility pump
    bool presolved = false;             ///< the search ran on the presolved problem (the counts below are set)
    int presolve_rows_removed = 0;
    int presolve_columns_removed = 0;
    int presolve_bounds_tightened = 0;
    int presolve_coefficients_tightened = 0;
    int presolve_probing_fixings = 0;
    int presolve_parallel_merged = 0;  ///< columns merged into a parallel one
    int presolve_parallel_fixed = 0;   ///< parallel columns with other costs fixed at a bound
    int presolve_dominated_fixed = 0;  ///< dominated columns fixed at a bound
    int presolve_implied_integers = 0; ///< continuous columns flagged implied-integer
    double presolve_seconds = 0.0;
    bool root_solved = false;       ///< the root LP was solved (root_bound and root_seconds are set)
    double root_bound = 0.0;        ///< LP bound after the root cut loop, in the problem's own sense
    double root_seconds = 0.0;
    double seconds = 0.0;
};

} // namespace scanplan::mip
