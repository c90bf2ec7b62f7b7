#!/usr/bin/env bash
# First command of the README: installs what is missing, builds scanplan and
# solves a bundled Netlib LP with the command-line program.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
build="${SCANPLAN_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j"$(nproc)" --target scanplan_cli
"$build/bin/scanplan" solve "$root/tests/data/netlib/afiro.mps.gz"
