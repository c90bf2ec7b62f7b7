// Umbrella header of the refinement layer: off-grid standpoint refinement
// with NLopt (scanplan::refine; needs CGAL and NLopt).
#pragma once

#include "refine/refine_plan.hpp"
