#!/usr/bin/env bash
# Builds the libFuzzer targets for the scene, MPS, TSPLIB and footprint readers with clang
# in build-fuzz and runs each for SCANPLAN_FUZZ_SECONDS (default 30); fails on a finding.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
build="${SCANPLAN_FUZZ_BUILD_DIR:-$root/build-fuzz}"
seconds="${SCANPLAN_FUZZ_SECONDS:-30}"
CXX=clang++ cmake -S "$root" -B "$build" \
  -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DSCANPLAN_BUILD_FUZZERS=ON -DSCANPLAN_FUZZ_SECONDS="$seconds" \
  -DSCANPLAN_BUILD_CLI=OFF -DSCANPLAN_BUILD_EXAMPLES=OFF
cmake --build "$build" -j"$(nproc)" --target fuzz_scene fuzz_mps fuzz_tsplib fuzz_footprints
# Each run writes new inputs to $build/tests/fuzz/corpus_<target>; a crash, a
# sanitizer report or an escaped non-scanplan exception leaves finding_<target>-*
# there and fails the test.
ctest --test-dir "$build" -L fuzz --output-on-failure -j"$(nproc)"
