#!/usr/bin/env bash
# The exchange rounds, open loop, on the cases where the couplings bind
# (docs/distributed.md, "Measured: the rounds"): for each case and step,
# rounds 1..R against the joint solve of the same snapshot. Writes
# OUTDIR/rounds.csv, OUTDIR/rounds.txt and OUTDIR/rounds.png (gnuplot).
# Usage: deploy/coordination-study.sh [OUTDIR] [ROUNDS]
set -euo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FORMATION_BIN_DIR:-$root/build}"
out="${1:-$root/out/coordination}"
rounds="${2:-20}"
[[ "$rounds" =~ ^[0-9]+$ && "$rounds" -ge 1 && "$rounds" -le 100 ]] || { echo "error: ROUNDS must be in [1, 100]" >&2; exit 2; }
[ -x "$bin/tools/formation_rounds" ] || "$root/deploy/build.sh"
mkdir -p "$out"
sc="$root/deploy/scenarios"
# case:steps — links bind (short radios, a stretched line), d_min binds
# (crossing), both at once (crossing with a 600 m radio).
cases=(
  "paper-radio-2000:5,40"
  "paper-radio-1700:5,40"
  "stretched:10,30,60"
  "crossing:10,15"
  "crossing-radio-600:12,20"
)
echo "scenario,step,round,objective,joint_objective,gap,max_violation_m,holds" > "$out/rounds.csv"
: > "$out/rounds.txt"
for c in "${cases[@]}"; do
  name="${c%%:*}"; steps="${c##*:}"
  "$bin/tools/formation_rounds" --scenario "$sc/$name.yaml" --steps "$steps" --rounds "$rounds" \
    --out "$out/$name.csv" | tee -a "$out/rounds.txt"
  tail -n +2 "$out/$name.csv" >> "$out/rounds.csv"
done
if command -v gnuplot >/dev/null; then
  gnuplot <<GP
set terminal pngcairo size 1100,480 noenhanced
set output "$out/rounds.png"
set datafile separator ","
set multiplot layout 1,2
set title "objective gap to the joint solve"
set xlabel "exchange round"; set ylabel "gap [%]"; set grid
set key outside bottom center horizontal font ",8"
plot for [c in "paper-radio-2000:5 paper-radio-1700:5 stretched:10 stretched:30 stretched:60 crossing:10 crossing:15 crossing-radio-600:12 crossing-radio-600:20"] \
  "$out/rounds.csv" using (strcol(1).":".strcol(2) eq c ? \$3 : NaN):(100*\$6) with linespoints title c
set title "largest violation of the true pair rows"
set ylabel "violation [m]"
plot for [c in "paper-radio-2000:5 paper-radio-1700:5 stretched:10 stretched:30 stretched:60 crossing:10 crossing:15 crossing-radio-600:12 crossing-radio-600:20"] \
  "$out/rounds.csv" using (strcol(1).":".strcol(2) eq c ? \$3 : NaN):7 with linespoints title c
unset multiplot
GP
  echo "plot: $out/rounds.png"
else
  echo "gnuplot not installed (deploy/install-deps.sh installs it): no plot" >&2
fi
