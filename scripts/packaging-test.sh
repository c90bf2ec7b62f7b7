#!/usr/bin/env bash
# Packaging test: installs scanplan into a temporary prefix (cmake --install),
# then builds and runs the consumer project tests/packaging against it: once
# with scanplan::mip alone and CGAL, Boost, zlib and nlohmann_json made
# unfindable, once with every layer. Exits non-zero on any failure.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
jobs="${SCANPLAN_JOBS:-$(nproc)}"
work="$(mktemp -d "${TMPDIR:-/tmp}/scanplan-packaging.XXXXXX")"
trap 'rm -rf "$work"' EXIT

cmake -S "$root" -B "$work/build" -DCMAKE_BUILD_TYPE=Release \
  -DSCANPLAN_BUILD_TESTS=OFF -DSCANPLAN_BUILD_CLI=OFF -DSCANPLAN_BUILD_EXAMPLES=OFF
cmake --install "$work/build" --prefix "$work/prefix"

echo "== consumer: scanplan::mip alone, without CGAL/Boost/zlib/nlohmann_json"
cmake -S "$root/tests/packaging" -B "$work/mip" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCONSUMER_MIP_ONLY=ON --no-warn-unused-cli \
  -DCMAKE_DISABLE_FIND_PACKAGE_CGAL=ON -DCMAKE_DISABLE_FIND_PACKAGE_Boost=ON \
  -DCMAKE_DISABLE_FIND_PACKAGE_ZLIB=ON -DCMAKE_DISABLE_FIND_PACKAGE_nlohmann_json=ON
cmake --build "$work/mip" -j"$jobs"
"$work/mip/mip_only"

echo "== consumer: scanplan::mip and scanplan::scanplan"
cmake -S "$root/tests/packaging" -B "$work/all" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix"
cmake --build "$work/all" -j"$jobs"
"$work/all/mip_only"
"$work/all/everything"
echo "packaging test passed"
