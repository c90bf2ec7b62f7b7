// A survey plan as plain data: standpoints in route order, the registration
// network, the route length and the proof status; what planners return and writers print.
#pragma once

#include "../core/status.hpp"
#include "../geometry/point.hpp"
#include "method.hpp"

#include <optional>
#include <string>
#include <vector>

namespace scanplan::scan {

/// One edge of the chosen registration network (candidate ids a < b).
struct registration_link {
    int a = 0, b = 0;
    double wall_overlap = 0.0;  ///< L_ab [m]
    double floor_overlap = 0.0; ///< A_ab [m^2]
};

/// What off-grid refinement (refine::refine_plan) did to a plan: where each
/// standpoint stands now and the route legs between them.
struct refinement {
    std::vector<geometry::point> positions;              ///< per standpoint, in route order
    std::vector<char> moved;                             ///< per standpoint: left its candidate
    std::vector<std::vector<geometry::point>> legs;      ///< leg k: standpoint k -> k + 1 (closed: last -> first)
    double tour_length_grid = 0.0;                       ///< the tour before refinement [m]
};

/// One stage of the `auto` method (TwoStep, LocalSearch, OneStep in turn):
/// what it ran and what it gave.
struct stage_report {
    std::string name;                          ///< "twostep", "localsearch" or "onestep"
    bool ran = false;                          ///< false: skipped (see `note`)
    double seconds = 0.0;                      ///< wall time of the stage
    double time_limit_s = 0.0;                 ///< the time it was given (infinity: no limit)
    termination status = termination::not_solved; ///< the stage's own status
    int standpoints = 0;                       ///< of the stage's plan (0: none)
    double tour_length = 0.0;                  ///< of the stage's plan [m]
    bool produced = false;                     ///< the returned plan is this stage's (the first to reach it)
    std::string note;                          ///< why it was skipped or failed, in words
};

/// What OneStep's exact tour search saw (its level 2): the root LP bound and
/// how much of the model the fixing rules left live. `ran` is false for the
/// other methods and when the search did not start.
struct tour_search_report {
    bool ran = false;
    double root_bound = 0.0;   ///< the LP bound on the tour after the root's cut loop [m]
    double route_bound = 0.0;  ///< the combinatorial bound on every route (detail::tour_bounds) [m]
    int candidates = 0;        ///< candidates of the scene
    int live_candidates = 0;   ///< not left out by the bounds (the start's standpoints always live)
    long pairs = 0;            ///< reachable candidate pairs
    long live_pairs = 0;       ///< pairs kept as tour edges
};

struct plan {
    plan_method method = plan_method::twostep; ///< the method that made it (to_string: "twostep", ..., "auto")
    termination status = termination::not_solved;
    std::vector<int> standpoints;              ///< candidate ids in route order
    std::vector<registration_link> registration;
    double tour_length = 0.0;                  ///< geodesic length of the route [m]
    bool closed_tour = true;                   ///< back to the first standpoint
    bool optimal = false;                      ///< every objective level proven optimal
    double gap = 0.0;                          ///< relative gap of the first level not proven: the count's, then the tour's (0: optimal)
    double bound_standpoints = 0.0;            ///< proven lower bound on the number of standpoints
    double bound_tour_length = 0.0;            ///< proven lower bound on the tour: TwoStep's for these standpoints, OneStep's and auto's for every plan of this count; 0: none
    int redundancy = 1;                        ///< 1 connected, k >= 2 after-pruning-k-edge-connected
    long long nodes = 0;                       ///< branch-and-cut nodes over all levels
    double time_s = 0.0;
    std::string reason;                        ///< why there is no plan (infeasible), in words
    /// Set by refinement: positions off the grid and the new legs. The proof
    /// fields above (optimal, gap, bound_*) still describe the grid plan.
    std::optional<refinement> refined;
    /// Method `auto`: the stage whose plan this is, and every stage in order
    /// (both empty for the other methods).
    std::string stage;
    std::vector<stage_report> stages;
    /// OneStep, LS+OneStep and auto's OneStep stage: the exact tour search's figures.
    tour_search_report tour_search;
};

} // namespace scanplan::scan
