#!/usr/bin/env bash
# The paper's claims as measured tables: regenerates docs/results.md (and
# docs/data/results-*.csv, docs/img/pareto.png) from runs of this build.
#  1. Ablations on the paper scenario and on variants where links and
#     separation bind: distributed (the agents' method, in process) vs
#     centralized (joint solve) vs naive vs no-links vs no-jamming.
#  2. Pareto sweeps: the weight of the energy cost (11 points) and the
#     weight of the missile exposure at an energy weight of 0.3 (9 points),
#     one front of energy against exposure over both; and the role weights
#     on the paper scenario and on the short radio (11 points each).
#  3. Effort or energy: the paper's v² speed cost against the energy model as the cost.
# Every run is formation_reference; its output directory (with report.html)
# stays under OUTDIR. Usage: deploy/paper-tables.sh [OUTDIR] [--quick]
#   --quick  40 steps per run and 3 sweep points (a check that the script works; the
#            tables it writes then go to OUTDIR/results.md only, never to docs/)
set -euo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FORMATION_BIN_DIR:-$root/build}"
out="$root/out/paper-tables"; quick=false
for a in "$@"; do
  case "$a" in
    --quick) quick=true ;;
    -*) echo "error: unknown option $a" >&2; exit 2 ;;
    *) out="$a" ;;
  esac
done
[ -x "$bin/tools/formation_reference" ] || "$root/deploy/build.sh"
ref="$bin/tools/formation_reference"
sc="$root/deploy/scenarios"
steps=(); shares=(0.05 0.14 0.23 0.32 0.41 0.5 0.59 0.68 0.77 0.86 0.95)
energies=(0 1e-4 3e-4 1e-3 3e-3 1e-2 3e-2 0.1 0.3 1 3)
exposures=(0.01 0.1 1 3 10 30 100 300 1000)
if $quick; then steps=(--steps 40); shares=(0.05 0.5 0.95); energies=(0 1e-2 1); exposures=(1 100); fi
mkdir -p "$out"
run() {  # run NAME ARGS...: one formation_reference run into OUTDIR/NAME
  local name="$1"; shift
  local code=0
  "$ref" "$@" "${steps[@]}" --out "$out/$name" --log-level warn > "$out/$name.log" 2>&1 || code=$?
  # 3: flown, with a safety figure broken: a result like any other here.
  if [ "$code" -ne 0 ] && [ "$code" -ne 3 ]; then
    echo "error: $name: formation_reference exited $code:" >&2; cat "$out/$name.log" >&2; exit 1
  fi
  echo "  $name (exit $code)"
}
echo "ablations:"
for s in paper-six-uav paper-radio-1700 stretched crossing crossing-radio-600; do
  for p in distributed formation naive no-links no-jamming; do run "ablation-$s-$p" --scenario "$sc/$s.yaml" --policy "$p"; done
done
echo "Pareto sweep over the energy cost's weight (the energy model as the only speed cost):"
for w in "${energies[@]}"; do
  run "front-$w" --scenario "$sc/paper-six-uav.yaml" --set weights.speed=0 --set "weights.energy=$w"
done
echo "Pareto sweep over the missile exposure's weight (energy weight 0.3):"
for m in "${exposures[@]}"; do
  run "expo-$m" --scenario "$sc/paper-six-uav.yaml" --set weights.speed=0 --set weights.energy=0.3 \
    --set "weights.missile_exposure=$m"
done
echo "Pareto sweeps over the role weights (the jammers' share):"
for s in paper-six-uav paper-radio-1700; do
  for a in "${shares[@]}"; do
    j=$(awk -v a="$a" 'BEGIN { printf "%.4f", a / 2 }'); r=$(awk -v a="$a" 'BEGIN { printf "%.4f", 1 - a }')
    run "roles-$s-$a" --scenario "$sc/$s.yaml" --role-weights "$r,$j,$j"
  done
done
echo "effort or energy:"
run "cost-quadratic" --scenario "$sc/paper-six-uav.yaml"
run "cost-none" --scenario "$sc/paper-six-uav.yaml" --set weights.speed=0
# The energy model's slope at the leader's 40 m/s matched to the v² term's:
# 2·1e-4·40 = w_e·(3 c1 40² − c2/40²)  →  w_e = 2.63e-3 per J.
run "cost-energy" --scenario "$sc/paper-six-uav.yaml" --set weights.speed=0 --set weights.energy=2.63e-3
run "cost-energy-strong" --scenario "$sc/paper-six-uav.yaml" --set weights.speed=0 --set weights.energy=1e-2

target_md="$root/docs/results.md"; data="$root/docs/data"; img="$root/docs/img"
if $quick; then target_md="$out/results.md"; data="$out"; img="$out"; fi
mkdir -p "$data" "$img"
node "$root/deploy/results-tables.cjs" "$out" "$target_md" "$data" "${energies[*]}" "${shares[*]}" "${exposures[*]}"
if command -v gnuplot >/dev/null; then
  gnuplot <<GP
set terminal pngcairo size 900,560 noenhanced
set output "$img/pareto.png"
set datafile separator ","
set title "Paper scenario, centralized: energy against exposure"
set xlabel "exposure (P_r + P_m) / 2"; set ylabel "energy [MJ]"; set grid
set key bottom left box opaque samplen 2 font ",9"
plot "$data/results-front.csv" skip 1 using (strcol(2) eq "energy" ? \$5 : 1/0):(\$3/1e6) with linespoints pt 7 title "weights.energy sweep (label: weight per J)", \
     "" skip 1 using (strcol(2) eq "energy" ? \$5 : 1/0):(\$3/1e6):(sprintf("%g", \$1)) with labels offset 1.5,0.6 notitle, \
     "" skip 1 using (strcol(2) eq "exposure" ? \$5 : 1/0):(\$3/1e6) with linespoints pt 9 lc rgb "dark-green" title "weights.missile_exposure sweep at energy 0.3 (label: weight)", \
     "" skip 1 using (strcol(2) eq "exposure" ? \$5 : 1/0):(\$3/1e6):(sprintf("%g", \$1)) with labels offset -1.5,-0.6 notitle, \
     "$data/results-front.csv" skip 1 using (\$8 > 0 ? \$5 : 1/0):(\$3/1e6) with points pt 6 ps 2.2 lc rgb "red" title "non-dominated", \
     "$data/results-roles.csv" skip 1 using (strcol(1) eq "paper-six-uav" ? \$6 : 1/0):(\$4/1e6) with points pt 5 ps 0.8 lc rgb "black" title "role-weight sweep (paper)"
GP
fi
echo "tables: $target_md"
