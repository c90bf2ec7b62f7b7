// Umbrella header of the io layer: the engine's file formats (MPS, CPLEX LP,
// solver solution files, TSPLIB), with no geometry; scenes and plans are survey_io's.
#pragma once

#include "io/lp_format.hpp"
#include "io/mps.hpp"
#include "io/solution_file.hpp"
#include "io/tsplib.hpp"
