// Umbrella header of the lp layer: the plain-data problem, bases, and the
// bounded primal/dual simplex solver.
#pragma once

#include "lp/basis.hpp"
#include "lp/lp_problem.hpp"
#include "lp/simplex.hpp"
