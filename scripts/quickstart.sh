#!/usr/bin/env bash
# First command of the README: installs what is missing, builds scanplan and
# plans the bundled scene, printing the summary and writing GeoJSON and SVG.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
"$root/scripts/install-deps.sh"
build="${SCANPLAN_BUILD_DIR:-$root/build}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release
cmake --build "$build" -j"$(nproc)" --target scanplan_cli
"$build/bin/scanplan" plan --time-limit 120 -o "$build/plan.geojson" --svg "$build/plan.svg"
