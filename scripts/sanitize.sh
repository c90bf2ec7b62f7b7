#!/usr/bin/env bash
# Builds the unit tests and the scanplan program with AddressSanitizer and
# UndefinedBehaviorSanitizer (-O1, line tables, assertions on) in build-asan and
# runs them (ctest -LE long). -g1: with full -g the CLI needed over 10 GB to compile.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
build="${SCANPLAN_ASAN_BUILD_DIR:-$root/build-asan}"
sanitize="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined"
cmake -S "$root" -B "$build" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DCMAKE_CXX_FLAGS="$sanitize" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DSCANPLAN_BUILD_EXAMPLES=OFF -DSCANPLAN_BUILD_FUZZERS=OFF
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1:detect_stack_use_after_return=0"
# tests/ubsan.supp silences one report inside CGAL's own iterators (see there).
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$root/tests/ubsan.supp"
cmake --build "$build" -j"$(nproc)" --target scanplan_tests scanplan_geometry_tests scanplan_cli
ctest --test-dir "$build" -LE long --output-on-failure -j"$(nproc)"
