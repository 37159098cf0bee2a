#!/usr/bin/env bash
# The exchange rounds, open loop (docs/results.md, "The rounds, open loop"):
#  - on the cases where the couplings bind, for each case and step, rounds
#    1..R against the joint solve of the same snapshot (flown there with 3
#    rounds a step): OUTDIR/rounds.csv, rounds.txt, rounds.png (gnuplot);
#  - on the suite's nine-UAV and 24-UAV missions, three steps each, flown
#    there and studied with rounds that stop on a residual (at most 10): the
#    round each step stops at and the gap there: OUTDIR/settling.csv.
# Prints both as markdown tables (OUTDIR/rounds.md).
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
header="scenario,step,round,objective,joint_objective,gap,max_violation_m,holds,planned"
echo "$header" > "$out/rounds.csv"
: > "$out/rounds.txt"
for c in "${cases[@]}"; do
  name="${c%%:*}"; steps="${c##*:}"
  "$bin/tools/formation_rounds" --scenario "$sc/$name.yaml" --steps "$steps" --rounds "$rounds" \
    --out "$out/$name.csv" | tee -a "$out/rounds.txt"
  tail -n +2 "$out/$name.csv" >> "$out/rounds.csv"
done
# The residual stop, open loop: flown to the step and studied with it.
# The nine-UAV mission's cost per step is small (about 4 from step 80), so
# it is studied once more with every solve at ξ = 1e-4 (the scenario's
# tolerance, flight included): at ξ = 0.01 the joint solve itself is not
# accurate to 1 % there.
"$bin/tools/formation_scenario" --uavs 24 --comm-range 2000 --out "$out/generated-24-radio-2000.yaml" >/dev/null
sed 's/^name: nine-interacting$/name: nine-interacting-tol-1e-4/; s/^solver: .*/solver:  {max_iter: 200, tol: 0.0001}/' \
  "$sc/suite/nine-interacting.yaml" > "$out/nine-interacting-tol-1e-4.yaml"
grep -q '^name: nine-interacting-tol-1e-4$' "$out/nine-interacting-tol-1e-4.yaml" &&
  grep -q '^solver:  {max_iter: 200, tol: 0.0001}$' "$out/nine-interacting-tol-1e-4.yaml" ||
  { echo "error: could not set the nine-UAV mission's tolerance" >&2; exit 1; }
settling=(
  "$sc/suite/nine-interacting.yaml:50,60,100,125"
  "$out/nine-interacting-tol-1e-4.yaml:50,60,100,125"
  "$out/generated-24-radio-2000.yaml:40,100,160"
)
echo "$header" > "$out/settling.csv"
for c in "${settling[@]}"; do
  file="${c%%:*}"; steps="${c##*:}"; name="$(basename "$file" .yaml)"
  "$bin/tools/formation_rounds" --scenario "$file" --steps "$steps" --max-rounds 10 --closed-loop-max-rounds 10 \
    --out "$out/settling-$name.csv" | tee -a "$out/rounds.txt"
  tail -n +2 "$out/settling-$name.csv" >> "$out/settling.csv"
done
node "$root/deploy/rounds-table.cjs" "$out/rounds.csv" "$out/settling.csv" "$out/rounds.txt" | tee "$out/rounds.md"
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
