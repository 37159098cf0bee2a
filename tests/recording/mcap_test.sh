#!/usr/bin/env bash
# The paper mission placed on Earth (an `origin` key) with a UAV killed at
# 20 s, flown as seven processes, exported with deploy/export-mcap.sh, and
# run.mcap read back and checked by mcap_check.cjs (docs/recording.md).
# Usage: mcap_test.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build="$1"; src="$2"
work="$(mktemp -d /tmp/formation-mcap-test.XXXXXX)"
trap 'rm -rf "$work"' EXIT
fail() { echo "FAILED: $*" >&2; tail -20 "$work/run.log" >&2; exit 1; }
export FORMATION_BIN_DIR="$build"
origin="47.397742,8.545594,488"
{ cat "$src/deploy/scenarios/paper-six-uav.yaml"
  echo "origin: {latitude_deg: 47.397742, longitude_deg: 8.545594, altitude_m: 488}"; } > "$work/paper-on-earth.yaml"
echo "at 20 kill 6" > "$work/commands.txt"
"$src/deploy/run-local.sh" "$work/paper-on-earth.yaml" "$work/run" --commands "$work/commands.txt" \
  < /dev/null > "$work/run.log" 2>&1 || fail "the mission exited $?"
"$src/deploy/export-mcap.sh" "$work/run" || fail "export-mcap exited $?"
ls -l "$work/run/run.mcap"
node "$src/tests/recording/mcap_check.cjs" "$src" "$work/run" "$origin" || fail "run.mcap does not hold the run"
# Bad input is refused by name, and nothing is written.
rm -f "$work/run/run.mcap"
"$src/deploy/export-mcap.sh" "$work/run" --origin 95,8 2> "$work/bad.err"; code=$?
[ "$code" -eq 2 ] && [ ! -e "$work/run/run.mcap" ] && grep -q -- "--origin 95,8" "$work/bad.err" ||
  fail "a bad --origin: exit $code, $(cat "$work/bad.err")"
"$src/deploy/export-mcap.sh" "$work/no-such-run" 2> "$work/missing.err"; code=$?
[ "$code" -eq 2 ] && grep -q "no-such-run" "$work/missing.err" || fail "a missing OUTDIR: exit $code, $(cat "$work/missing.err")"
echo "ok: a bad origin and a missing run are refused, and no run.mcap is left"
