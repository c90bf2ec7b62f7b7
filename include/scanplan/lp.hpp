// Umbrella header of the lp layer: the plain-data problem, bases, the
// bounded primal/dual simplex solver and the presolve that can wrap it.
#pragma once

#include "lp/basis.hpp"
#include "lp/lp_problem.hpp"
#include "lp/presolve.hpp"
#include "lp/simplex.hpp"
