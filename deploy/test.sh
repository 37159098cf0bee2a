#!/usr/bin/env bash
# Installs missing Debian packages, builds, and runs the test suite.
# Usage: deploy/test.sh [--sanitize]
#   --sanitize  runs the unit tests under AddressSanitizer + UBSan instead
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/deploy/build.sh" "$@"

build_dir="$root/build"
label_args=()
if [ "${1:-}" = "--sanitize" ]; then
  build_dir="$root/build-asan"
  label_args=(-L unit)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
fi
ctest --test-dir "$build_dir" --output-on-failure -j "$(nproc)" "${label_args[@]}"
