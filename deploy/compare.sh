#!/usr/bin/env bash
# Flies one scenario twice, centralized (formation_reference) and distributed
# (the agents over DDS, deploy/run-local.sh; or with --in-process the same
# planners in one process, which writes the same trajectory in lockstep),
# and prints the figures side by side with the gaps and the per-UAV largest
# track deviation (formation_compare, recomputed from trajectory.csv).
# Usage: deploy/compare.sh SCENARIO OUTDIR [--in-process] [--rounds R | --max-rounds M]
set -euo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FORMATION_BIN_DIR:-$root/build}"
if [ $# -lt 2 ]; then
  echo "usage: $0 SCENARIO OUTDIR [--in-process] [--rounds R | --max-rounds M]" >&2
  exit 2
fi
scenario="$1"; out="$2"; shift 2
in_process=0; rounds=(--rounds 3)
while [ $# -gt 0 ]; do
  case "$1" in
    --in-process) in_process=1; shift ;;
    --rounds|--max-rounds)
      [[ $# -ge 2 && "$2" =~ ^[0-9]+$ && "$2" -ge 1 && "$2" -le 50 ]] ||
        { echo "error: $1 needs an integer in [1, 50]" >&2; exit 2; }
      rounds=("$1" "$2"); shift 2 ;;
    *) echo "error: unknown option $1" >&2; exit 2 ;;
  esac
done
[ -f "$scenario" ] || { echo "error: $scenario: cannot open file" >&2; exit 2; }
[ -x "$bin/tools/formation_compare" ] || "$root/deploy/build.sh"
mkdir -p "$out"
# Exit 3 is a mission flown to its end with a safety violation (the
# verdict is in its results.json): still compared; any other failure stops.
flown() { "$@" || { rc=$?; [ "$rc" -eq 3 ] || exit "$rc"; }; }
flown "$bin/tools/formation_reference" --scenario "$scenario" --out "$out/reference" >/dev/null
if [ "$in_process" = 1 ]; then
  flown "$bin/tools/formation_reference" --scenario "$scenario" --policy distributed "${rounds[@]}" \
    --out "$out/distributed" >/dev/null
else
  flown "$root/deploy/run-local.sh" "$scenario" "$out/distributed" "${rounds[@]}" </dev/null >/dev/null
fi
"$bin/tools/formation_compare" --scenario "$scenario" "$out/reference" "$out/distributed"
