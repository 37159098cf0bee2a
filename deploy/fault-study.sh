#!/usr/bin/env bash
# The measured tables of docs/faults.md, reproducible:
#   deploy/fault-study.sh OUTDIR [kills] [loss] [converging] [stops] [realtime-stops]
# (no part named: all). Writes OUTDIR/*.csv and prints markdown tables.
#  kills           every UAV of the paper mission killed at t = 20, 60, 100 s,
#                  with and without reconfiguration (in-process swarm, which
#                  writes the lockstep DDS run's bytes)
#  loss            10 / 30 / 50 % loss on every link: the paper mission and a
#                  generated 12-UAV one (in-process swarm)
#  converging      10 / 30 / 50 / 70 % loss on every link where separation
#                  binds (crossing, crossing-radio-600, converging-eight),
#                  ten loss seeds each (in-process swarm)
#  stops           lockstep DDS mission of 400 steps, one agent SIGSTOPped for
#                  5 s, 10 runs (each UAV in turn), against an undisturbed run
#  realtime-stops  real-time DDS mission of 30 s, the same, 10 runs
# Usage: deploy/fault-study.sh OUTDIR [kills] [loss] [converging] [stops] [realtime-stops]
set -uo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FORMATION_BIN_DIR:-$root/build}"
[ $# -ge 1 ] || { echo "usage: $0 OUTDIR [kills] [loss] [converging] [stops] [realtime-stops]" >&2; exit 2; }
out="$1"; shift
parts=("$@"); [ ${#parts[@]} -gt 0 ] || parts=(kills loss converging stops realtime-stops)
mkdir -p "$out" || exit 2
ref="$bin/tools/formation_reference"
paper="$root/deploy/scenarios/paper-six-uav.yaml"
json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print($2)" "$3"; }
with_faults() {  # SCENARIO NAME YAML-LINES... -> file with the faults: list replaced
  local src="$1" name="$2"; shift 2
  local f="$out/scenarios/$name.yaml"; mkdir -p "$out/scenarios"
  python3 - "$src" "$f" "$@" << 'EOF'
import re, sys
src, dst, extra = sys.argv[1], sys.argv[2], sys.argv[3:]
text = re.sub(r'^faults:.*$', '', open(src).read(), flags=re.M)
open(dst, 'w').write(text.rstrip() + '\n' + '\n'.join(extra) + '\n')
EOF
  echo "$f"
}

for part in "${parts[@]}"; do
  case "$part" in
    kills)
      csv="$out/kills.csv"
      echo "uav,role,at,p_r,p_m,p_r_ablation,p_m_ablation,collisions,min_separation_m,epoch_steps_late" > "$csv"
      for id in 1 2 3 4 5 6; do
        role=$(grep -E "^\s*- \{id: $id," "$paper" | sed -E 's/.*role: ([a-z_]+).*/\1/')
        for at in 20 60 100; do
          f=$(with_faults "$paper" "kill-$id-$at" "faults:" "  - {at: $at, kind: kill_uav, uavs: [$id]}")
          "$ref" --policy distributed --scenario "$f" --out "$out/kill-$id-$at" > /dev/null || exit 1
          "$ref" --policy distributed --scenario "$f" --out "$out/kill-$id-$at-ablation" --no-reconfigure > /dev/null || exit 1
          r="$out/kill-$id-$at/results.json"; a="$out/kill-$id-$at-ablation/results.json"
          # Rows flown on an epoch older than the one announced at `at`.
          late=$(awk -F, -v at="$at" 'NR > 1 && $1 >= at && $12 < 1 {n++} END {print n + 0}' "$out/kill-$id-$at/trajectory.csv")
          echo "$id,$role,$at,$(json x "'%.4f,%.4f' % (d['p_r']['overall'], d['p_m']['overall'])" "$r"),$(json x "'%.4f,%.4f' % (d['p_r']['overall'], d['p_m']['overall'])" "$a"),$(json x "'%d,%.1f' % (d['collisions'], d['min_separation_m'])" "$r"),$late" >> "$csv"
        done
      done
      echo "### Kills (paper mission, in-process swarm; ablation: --no-reconfigure)"
      echo "| UAV | role | t [s] | P_r | P_r ablation | P_m | P_m ablation | collisions | min sep [m] | rows on an old epoch |"
      echo "|---|---|---|---|---|---|---|---|---|---|"
      tail -n +2 "$csv" | awk -F, '{printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $6, $5, $7, $8, $9, $10}'
      ;;
    loss)
      csv="$out/loss.csv"
      echo "scenario,loss,p_r,p_m,collisions,min_separation_m,terrain_clearance_min_m,connected_fraction,guarded_pairs,holds,wall_s" > "$csv"
      "$bin/tools/formation_scenario" --uavs 12 --out "$out/scenarios/generated-12.yaml" > /dev/null 2>&1 ||
        { mkdir -p "$out/scenarios"; "$bin/tools/formation_scenario" --uavs 12 --out "$out/scenarios/generated-12.yaml" > /dev/null; }
      for sc in "$paper" "$out/scenarios/generated-12.yaml"; do
        name=$(basename "$sc" .yaml)
        for p in 0 0.1 0.3 0.5; do
          f=$(with_faults "$sc" "$name-loss-$p" "links: {loss: $p, seed: 7}" "faults: []")
          # Exit 3 is the verdict of a run that flew (a safety figure missed), which the table shows.
          "$ref" --policy distributed --scenario "$f" --out "$out/$name-loss-$p" > /dev/null; rc=$?
          [ "$rc" = 0 ] || [ "$rc" = 3 ] || exit 1
          echo "$name,$p,$(json x "'%.4f,%.4f,%d,%.1f,%.1f,%.3f,%d,%d,%.1f' % (d['p_r']['overall'], d['p_m']['overall'], d['collisions'], d['min_separation_m'], d['terrain_clearance_min_m'], d['connected_fraction'], d['swarm']['guarded_pairs'], d['swarm']['holds'], d['wall_s'])" "$out/$name-loss-$p/results.json")" >> "$csv"
        done
      done
      echo "### Message loss on every link (in-process swarm, seed 7)"
      echo "| scenario | loss | P_r | P_m | collisions | min sep [m] | terrain clearance min [m] | connected | guarded pair-rounds | holds |"
      echo "|---|---|---|---|---|---|---|---|---|---|"
      tail -n +2 "$csv" | awk -F, '{printf "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $5, $6, $7, $8, $9, $10}'
      ;;
    converging)
      csv="$out/converging.csv"
      echo "scenario,loss,seed,d_min,collisions,min_separation_m,guarded_pairs,holds" > "$csv"
      for sc in crossing crossing-radio-600 suite/converging-eight; do
        name=$(basename "$sc")
        for p in 0.1 0.3 0.5 0.7; do
          for seed in 1 2 3 4 5 6 7 8 9 10; do
            f=$(with_faults "$root/deploy/scenarios/$sc.yaml" "$name-loss-$p-$seed" "links: {loss: $p, seed: $seed}" "faults: []")
            "$ref" --policy distributed --scenario "$f" --out "$out/$name-loss-$p-$seed" > /dev/null 2>&1
            [ -f "$out/$name-loss-$p-$seed/results.json" ] || { echo "no results for $f" >&2; exit 1; }
            d_min=$(sed -nE 's/^safety:.*d_min: *([0-9.]+).*/\1/p' "$f")
            echo "$name,$p,$seed,$d_min,$(json x "'%d,%.1f,%d,%d' % (d['collisions'], d['min_separation_m'], d['swarm']['guarded_pairs'], d['swarm']['holds'])" "$out/$name-loss-$p-$seed/results.json")" >> "$csv"
          done
        done
      done
      echo "### Converging missions under loss on every link (in-process swarm, seeds 1-10)"
      echo "| scenario | d_min [m] | loss | runs below d_min | pair-steps below d_min | worst separation [m] |"
      echo "|---|---|---|---|---|---|"
      python3 - "$csv" << 'EOF'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
groups = {}
for r in rows:
    groups.setdefault((r['scenario'], r['loss']), []).append(r)
for (name, loss), g in groups.items():
    below = [r for r in g if int(r['collisions']) > 0]
    print('| %s | %s | %s | %d of %d | %d | %.1f |' % (name, g[0]['d_min'], loss, len(below), len(g),
          sum(int(r['collisions']) for r in g), min(float(r['min_separation_m']) for r in g)))
EOF
      ;;
    stops|realtime-stops)
      if [ "$part" = stops ]; then mode=(); seconds=400; else mode=(--realtime); seconds=30; fi
      f=$(with_faults "$paper" "$part" "faults: []"); sed -i "s/duration: 200/duration: $seconds/" "$f"
      csv="$out/$part.csv"
      echo "run,uav,exit,wall_s,baseline_wall_s,steps,collisions,min_separation_m,lost_step,back_step" > "$csv"
      t0=$(date +%s.%N)
      "$root/deploy/run-local.sh" "$f" "$out/$part-base" "${mode[@]}" < /dev/null > "$out/$part-base.log" 2>&1
      base=$(echo "$(date +%s.%N) - $t0" | bc)
      for run in $(seq 1 10); do
        id=$(( (run - 1) % 6 + 1 )); dir="$out/$part-$run"
        t0=$(date +%s.%N)
        "$root/deploy/run-local.sh" "$f" "$dir" "${mode[@]}" < /dev/null > "$dir.log" 2>&1 &
        job=$!
        for _ in $(seq 600); do grep -q "mission start" "$dir.log" 2> /dev/null && break; sleep 0.1; done
        sleep $(( 1 + run % 4 ))
        pid=$(pgrep -f "[u]av_agent --scenario $f --id $id " | head -1)
        kill -STOP "$pid"; sleep 5; kill -CONT "$pid"
        wait "$job"; rc=$?
        wall=$(echo "$(date +%s.%N) - $t0" | bc)
        lost=$(awk -F, -v id="$id" '$4 ~ "lost "id"\"" {print $2; exit}' "$dir/events.csv")
        back=$(awk -F, -v id="$id" '$4 ~ "rejoin "id"\"" {print $2; exit}' "$dir/events.csv")
        echo "$run,$id,$rc,$wall,$base,$(json x "'%d,%d,%.1f' % (d['steps'], d['collisions'], d['min_separation_m'])" "$dir/results.json"),${lost:--},${back:--}" >> "$csv"
      done
      echo "### SIGSTOP of one agent for 5 s ($part, ${seconds}-step mission; target: wall <= baseline + 5 + 5 s)"
      echo "| run | UAV | exit | wall [s] | baseline [s] | within target | steps | collisions | min sep [m] | lost at step | back at step |"
      echo "|---|---|---|---|---|---|---|---|---|---|---|"
      tail -n +2 "$csv" | awk -F, '{ok = ($4 <= $5 + 10) ? "yes" : "no"; printf "| %s | %s | %s | %.1f | %.1f | %s | %s | %s | %s | %s | %s |\n", $1, $2, $3, $4, $5, ok, $6, $7, $8, $9, $10}'
      ;;
    *) echo "unknown part '$part' (kills, loss, converging, stops, realtime-stops)" >&2; exit 2 ;;
  esac
done
