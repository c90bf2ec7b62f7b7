// Entry point of the geometry test executable (doctest's own main).
// Kept free of CGAL so it compiles fast.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
