// The doctest runner for scanplan_tests; test cases live in *.test.cpp files
// in a tree that mirrors include/scanplan/.
#include "support/doctest_runner.hpp"
