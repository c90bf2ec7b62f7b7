// Entry point of the geometry test executable (the shared doctest runner).
// Kept free of CGAL so it compiles fast.
#include "../support/doctest_runner.hpp"
