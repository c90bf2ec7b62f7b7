// Umbrella header of the io layer: problem file formats read and written by
// scanplan (MPS, CPLEX LP).
#pragma once

#include "io/lp_format.hpp"
#include "io/mps.hpp"
#include "io/tsplib.hpp"
#include "io/agplib.hpp"
// Later io headers (tsplib, scene) are added here.
