#!/usr/bin/env bash
# Installs the Debian packages scanplan needs to build and test (only those
# missing), so a fresh Debian 12 machine needs nothing else (clang and its
# runtime libraries for the libFuzzer targets of scripts/fuzz.sh; PROJ for the CLI's
# --crs and --gpx, GDAL's ogrinfo for the test that reads plans as GIS tools do, chromium and python3
# for the test that renders the HTML report).
set -euo pipefail
packages=(cmake g++ make libeigen3-dev zlib1g-dev doctest-dev nlohmann-json3-dev libboost-dev libboost-graph-dev libcgal-dev libgmp-dev libmpfr-dev libnlopt-dev libproj-dev gdal-bin chromium python3 clang libclang-rt-14-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  echo "installing: ${missing[*]}"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}"
fi
