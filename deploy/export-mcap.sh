#!/usr/bin/env bash
# Writes OUTDIR/run.mcap, a recording of a finished run that Foxglove opens
# (docs/recording.md): each UAV's pose (foxglove.PoseInFrame) and, with a
# geodetic origin, its foxglove.LocationFix; the threats, the jammed
# sectors, the backbone and the formation as foxglove.SceneUpdate; the
# events as foxglove.Log; the connectivity figures. Made from the run's
# files alone (what formation_report draws), through @mcap/core.
# The origin is the scenario's `origin` key, else --origin LAT,LON[,ALT];
# without one there is no LocationFix channel.
# Exit code 2 on bad arguments or an unreadable run, 1 on failure.
# Usage: deploy/export-mcap.sh OUTDIR [--origin LAT,LON[,ALT]]
set -euo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FORMATION_BIN_DIR:-$root/build}"
[ $# -ge 1 ] || { echo "usage: $0 OUTDIR [--origin LAT,LON[,ALT]]" >&2; exit 2; }
out="$1"; shift
[ -d "$out" ] || { echo "error: $out: no such directory" >&2; exit 2; }
origin=()
while [ $# -gt 0 ]; do
  case "$1" in
    --origin) [ $# -ge 2 ] || { echo "error: --origin needs LAT,LON[,ALT]" >&2; exit 2; }; origin=(--origin "$2"); shift 2 ;;
    *) echo "unknown option: $1" >&2; exit 2 ;;
  esac
done
command -v node >/dev/null || { echo "error: node not found (deploy/install-deps.sh installs it)" >&2; exit 1; }
[ -d "$root/build-web/node_modules/@mcap/core" ] ||
  { echo "error: @mcap/core not installed (deploy/install-web-deps.sh)" >&2; exit 1; }
data="$(mktemp /tmp/formation-export-mcap.XXXXXX.json)"
trap 'rm -f "$data"' EXIT
"$bin/tools/formation_report" "$out" --data "$data" --log-level warn > /dev/null || exit 2
node "$root/tools/mcap/export-mcap.cjs" "$data" "$out/run.mcap" "${origin[@]}"
