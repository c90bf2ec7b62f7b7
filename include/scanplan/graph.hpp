// Umbrella header of the graph layer: plain-data graph algorithms, the
// subtour, blossom, comb, connectivity and bridge separators, tour heuristics (Lin-Kernighan too) and the exact TSP.
#pragma once

#include "graph/algorithms.hpp"
#include "graph/blossom_separator.hpp"
#include "graph/bridge_separator.hpp"
#include "graph/comb_separator.hpp"
#include "graph/connectivity_separator.hpp"
#include "graph/lin_kernighan.hpp"
#include "graph/subtour_separator.hpp"
#include "graph/tour_heuristics.hpp"
#include "graph/tsp.hpp"
