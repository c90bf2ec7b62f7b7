#!/usr/bin/env bash
# First command of the README: installs what is missing, builds scanplan,
# solves a bundled Netlib LP and inspects a bundled scene (SVG in the build dir).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
build="${SCANPLAN_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j"$(nproc)" --target scanplan_cli
"$build/bin/scanplan" solve "$root/tests/data/netlib/afiro.mps.gz"
"$build/bin/scanplan" inspect "$root/tests/data/scenes/waterloo_a.geojson" --svg "$build/waterloo_a.svg"
echo "wrote $build/waterloo_a.svg"
