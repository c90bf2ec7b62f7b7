#!/usr/bin/env bash
# Builds scanplan and runs the whole unit-test suite (everything but the
# "long" label). This is the README's test command; .ci/run calls it.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
build="${SCANPLAN_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j"$(nproc)"
ctest --test-dir "$build" -LE long --output-on-failure -j"$(nproc)"
