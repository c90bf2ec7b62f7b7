// Umbrella header of the core layer: errors, statuses, tolerances, limits, logging.
// Everything else in scanplan depends on these and on nothing else here.
#pragma once

#include "core/error.hpp"
#include "core/limits.hpp"
#include "core/log.hpp"
#include "core/status.hpp"
#include "core/tolerances.hpp"
