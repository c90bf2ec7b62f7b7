// objective: a linear objective with sense, priority and degradation tolerances;
// a model holds one or several (lexicographic multi-objective, highest priority first).
#pragma once

#include "linear_expr.hpp"

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <span>
#include <string>
#include <vector>

namespace scanplan {

using lp::objective_sense;

/// One objective of a model. With several objectives solve() (model/solve.hpp)
/// optimizes them lexicographically, by decreasing priority (as Gurobi's
/// ObjNPriority): once an objective is optimal at value z*, the lower-priority
/// ones may only use solutions within min(abs_tol, rel_tol * |z*|) of z*,
/// counting only the tolerances set above 0; with none set, exactly z*.
struct objective {
    linear_expr expr;
    objective_sense sense = objective_sense::minimize;
    int priority = 0;     ///< higher = more important
    double abs_tol = 0.0; ///< allowed absolute degradation for lower priorities
    double rel_tol = 0.0; ///< allowed degradation relative to |z*|
    std::string name;
};

/// Positions of `objs` ordered by decreasing priority; equal priorities keep
/// their order of addition (stable).
inline std::vector<std::size_t> priority_order(std::span<const objective> objs) {
    std::vector<std::size_t> order(objs.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return objs[a].priority > objs[b].priority; });
    return order;
}

} // namespace scanplan
