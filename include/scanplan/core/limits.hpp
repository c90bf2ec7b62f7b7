// Work limits of a solve: its time budget (deadline and stop flag, core/budget.hpp),
// iteration and node caps, and the MIP gap tolerances.
#pragma once

#include "budget.hpp"

#include <cstdint>
#include <limits>

namespace scanplan {

struct limits {
    budget time{};                 ///< deadline and stop flag: copied down unchanged, split with time.share(f)
    std::int64_t iteration_limit = std::numeric_limits<std::int64_t>::max();
    std::int64_t node_limit = std::numeric_limits<std::int64_t>::max();
    double relative_gap = 1e-9;    ///< MIP: prune nodes within (incumbent - bound) / max(1, |incumbent|) of this
    double absolute_gap = 1e-9;    ///< MIP: prune nodes within this of the incumbent
};

} // namespace scanplan
