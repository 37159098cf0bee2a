#!/usr/bin/env bash
# Builds the libFuzzer targets with clang under ASan/UBSan (build-fuzz/) and
# runs each for a bounded time on its seed corpus. A crash, hang, leak or
# sanitizer report fails the run; its input is kept under
# build-fuzz/artifacts/ (make it a regression input: tests/fuzz/regressions/).
# Prints executions per target. Usage: deploy/fuzz.sh [SECONDS per target, default 60]
set -euo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-60}"
[[ "$seconds" =~ ^[0-9]+$ && "$seconds" -ge 1 ]] || { echo "usage: $0 [SECONDS]" >&2; exit 2; }
"$root/deploy/install-deps.sh"
"$root/deploy/install-web-deps.sh"
build="$root/build-fuzz"
# -O1 -g1: what sanitizer reports need (line tables), 15 % quicker to build
# than RelWithDebInfo's -O2 -g. A unity build, as deploy/build.sh's.
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" -DFORMATION_BUILD_FUZZERS=ON -DCMAKE_UNITY_BUILD=ON \
  -DFORMATION_SANITIZE=ON -DFORMATION_BUILD_BENCHMARKS=OFF >/dev/null
targets=(scenario operator_command dds_sample)
cmake --build "$build" -j "$(nproc)" --target make_dds_seeds fuzz_seeds "${targets[@]/%/_fuzzer}"

# Seeds: the shipped scenarios and the tests' inputs (read only), plus what
# an earlier run of this script found (build-fuzz/corpus/, grows).
declare -A seeds=(
  [scenario]="$root/deploy/scenarios $root/tests/fuzz/regressions/scenario"
  [operator_command]="$root/tests/fuzz/seeds/operator_command $root/tests/fuzz/regressions/operator_command"
  [dds_sample]="$build/tests/fuzz/seeds/dds_sample $root/tests/fuzz/regressions/dds_sample"
)
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:new_delete_type_mismatch=0
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
status=0
report="$build/fuzz-report.txt"
: > "$report"
for t in "${targets[@]}"; do
  corpus="$build/corpus/$t"; artifacts="$build/artifacts/$t/"
  mkdir -p "$corpus" "$artifacts"
  log="$build/fuzz-$t.log"
  # -timeout: an input that takes 10 s is a hang; -rss_limit_mb: a leak or
  # a runaway allocation.
  # shellcheck disable=SC2086
  if "$build/tests/fuzz/${t}_fuzzer" "$corpus" ${seeds[$t]} -max_total_time="$seconds" -timeout=10 \
       -rss_limit_mb=2048 -print_final_stats=1 -artifact_prefix="$artifacts" > "$log" 2>&1; then
    result=ok
  else
    result="FAILED (see $log; input in $artifacts)"
    status=1
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  edges=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  printf '%-18s %10s executions in %4s s, coverage %5s edges, corpus %5s inputs: %s\n' "$t" "${runs:-?}" \
    "$seconds" "${edges:-?}" "$(find "$corpus" -type f | wc -l)" "$result" | tee -a "$report"
done
exit $status
