#!/usr/bin/env bash
# The main job: installs missing Debian packages, builds, and flies the
# six-UAV paper mission as seven processes on this host (a ground station
# and one agent per UAV over Fast DDS, lockstep), then writes the run as
# OUTDIR/run.mcap for Foxglove (deploy/export-mcap.sh).
# Usage: deploy/run.sh [SCENARIO] [OUTDIR]
set -euo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
scenario="${1:-$root/deploy/scenarios/paper-six-uav.yaml}"
out="${2:-$root/out/paper-six-uav}"
# Only what flying needs: the tests' tool chains and builds are test.sh's.
"$root/deploy/build.sh" --runtime
echo "flying $scenario; the ground station reads operator commands on stdin (README.md)"
"$root/deploy/run-local.sh" "$scenario" "$out"
# The run as a recording Foxglove opens (docs/recording.md).
"$root/deploy/export-mcap.sh" "$out" || echo "warning: no run.mcap (deploy/export-mcap.sh exited $?)" >&2
echo "results in $out (results.json, trajectory.csv, connectivity.csv, events.csv, links.csv, run.mcap); open $out/report.html"
