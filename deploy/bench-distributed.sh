#!/usr/bin/env bash
# Benchmark of the distributed mission (not a test): for each N, generates
# an N-UAV scenario on the paper's threat field, flies it in lockstep with
# deploy/run-local.sh, and prints wall time, real-time factor, the per-step
# time split and DDS payload per step, and the wall time of the same
# planners in one process on one thread (formation_reference --policy
# distributed --threads 1), whose trajectory.csv the DDS run must match
# ("same" in the last column). The paper scenario itself runs first.
# Usage: deploy/bench-distributed.sh [OUTDIR] [N ...]   (default: out/bench 12 24)
# FORMATION_AGENTS_PER_PROCESS=K passes --agents-per-process K to run-local
# (default: its own choice, printed in the table).
set -euo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FORMATION_BIN_DIR:-$root/build}"
out="${1:-$root/out/bench}"; [ $# -gt 0 ] && shift
sizes=("$@"); [ ${#sizes[@]} -gt 0 ] || sizes=(12 24)
"$root/deploy/build.sh" >/dev/null
mkdir -p "$out"

# One number from results.json (nlohmann's dump(2): one key per line).
field() { sed -n "s/^ *\"$2\": \([-0-9.e+]*\),\{0,1\}$/\1/p" "$1" | head -1; }

printf '| scenario | UAVs | processes | wall [s] | real-time factor | solving / waiting / messaging [ms per agent-step] | payload [kB per step] | messages recv | misses | energy [J] | min sep [m] | swarm, 1 thread [s] | trajectory |\n'
printf '|---|---|---|---|---|---|---|---|---|---|---|---|---|\n'
launch=(); [ -z "${FORMATION_AGENTS_PER_PROCESS:-}" ] || launch=(--agents-per-process "$FORMATION_AGENTS_PER_PROCESS")
run() {
  local name="$1" file="$2" n="$3" dir="$out/$1"
  "$root/deploy/run-local.sh" "$file" "$dir" "${launch[@]}" </dev/null >"$out/$name.log" 2>&1 || {
    echo "$name: run failed, see $out/$name.log" >&2; return 1; }
  local processes
  processes=$(sed -n 's/^run-local: [0-9]* agents in \([0-9]*\) processes.*/\1/p' "$out/$name.log")
  local t0 t1 same=differs
  t0=$(date +%s.%N)
  "$bin/tools/formation_reference" --policy distributed --threads 1 --scenario "$file" --out "$dir-swarm" \
    --log-level warn >/dev/null 2>&1 || true
  t1=$(date +%s.%N)
  cmp -s "$dir/trajectory.csv" "$dir-swarm/trajectory.csv" && same=same
  local r="$dir/results.json"
  printf '| %s | %s | %s | %.2f | %.1f | %.2f / %.2f / %.2f | %.1f | %s | %s | %.4g | %.1f | %.2f | %s |\n' "$name" "$n" \
    "${processes:-$n}" "$(field "$r" wall_s)" "$(field "$r" real_time_factor)" "$(field "$r" solving)" "$(field "$r" waiting)" \
    "$(field "$r" messaging)" "$(awk -v b="$(field "$r" payload_bytes_per_step)" 'BEGIN { print b / 1000 }')" \
    "$(field "$r" messages_received)" "$(field "$r" neighbour_misses)" "$(field "$r" energy_j)" \
    "$(field "$r" min_separation_m)" "$(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }')" "$same"
}
run paper-six-uav "$root/deploy/scenarios/paper-six-uav.yaml" 6
for n in "${sizes[@]}"; do
  "$bin/tools/formation_scenario" --uavs "$n" --out "$out/generated-$n.yaml" >/dev/null
  run "generated-$n" "$out/generated-$n.yaml" "$n"
done
