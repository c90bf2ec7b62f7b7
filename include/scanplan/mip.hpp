// Umbrella header of the mip layer: branch-and-cut with separators (lazy
// constraints and cuts), the cut pool, options and statistics.
#pragma once

#include "mip/branch_and_cut.hpp"
#include "mip/cut.hpp"
#include "mip/cut_pool.hpp"
#include "mip/options.hpp"
#include "mip/separator.hpp"
