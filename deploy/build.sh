#!/usr/bin/env bash
# Configures and builds the project. Usage: deploy/build.sh [--sanitize | --runtime]
#   (default)   Release build in build/, with the tests and benchmarks
#   --runtime   Release build in build/ of the programs only, after installing
#               only what they need (deploy/run.sh: a first mission sooner)
#   --sanitize  AddressSanitizer + UBSan build (Debug: template-heavy test code
#               compiles in minutes, not tens of minutes) in build-asan/
set -euo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ "${1:-}" = "--runtime" ]; then
  "$root/deploy/install-deps.sh" --runtime
  "$root/deploy/install-web-deps.sh" --runtime
else
  "$root/deploy/install-deps.sh"
  "$root/deploy/install-web-deps.sh"
fi

build_dir="$root/build"
# Unity builds (CMake batches of 8 sources per unit): the Release and the
# sanitizer builds take about 40 % less time (docs/hardening.md, "CI time").
args=(-DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON -DFORMATION_BUILD_TESTS=ON -DFORMATION_BUILD_BENCHMARKS=ON)
if [ "${1:-}" = "--runtime" ]; then
  args=(-DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON -DFORMATION_BUILD_TESTS=OFF -DFORMATION_BUILD_BENCHMARKS=OFF)
elif [ "${1:-}" = "--sanitize" ]; then
  build_dir="$root/build-asan"
  # -g1: line tables and function names, what a sanitizer's report shows,
  # without the full debug information (a sixth of the compile time here).
  args=(-DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-g1 -DFORMATION_SANITIZE=ON -DFORMATION_BUILD_BENCHMARKS=OFF
        -DCMAKE_UNITY_BUILD=ON)
fi
if [ "${CI:-}" = "true" ]; then args+=(-DFORMATION_WERROR=ON); fi

cmake -S "$root" -B "$build_dir" "${args[@]}" >/dev/null
cmake --build "$build_dir" -j "$(nproc)"
