// The doctest runner for scanplan_tests; test cases live in *.test.cpp files
// in a tree that mirrors include/scanplan/.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
