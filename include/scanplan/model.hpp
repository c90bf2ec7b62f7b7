// Umbrella header of the modelling layer: variables, linear expressions,
// constraints, objectives, the model and its lowering, solve(), solutions and the incremental LP.
#pragma once

#include "core.hpp"
#include "lp/lp_problem.hpp"
#include "model/constraint.hpp"
#include "model/cuts.hpp"
#include "model/incremental_lp.hpp"
#include "model/linear_expr.hpp"
#include "model/lowering.hpp"
#include "model/model.hpp"
#include "model/objective.hpp"
#include "model/solution.hpp"
#include "model/solve.hpp"
#include "model/var.hpp"
