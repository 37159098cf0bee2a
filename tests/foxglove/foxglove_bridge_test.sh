#!/usr/bin/env bash
# A real-time paper mission (15 s) with the ground station's Foxglove bridge
# on: ws_client_test.cjs, on @foxglove/ws-protocol, is refused without the
# token, from another page and under another host name, then subscribes and
# gets every UAV's pose while the mission flies; the mission ends well.
# Usage: foxglove_bridge_test.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build="$1"; src="$2"
work="$(mktemp -d /tmp/formation-foxglove-test.XXXXXX)"
launcher=""
cleanup() {
  [ -n "$launcher" ] && kill -INT "$launcher" 2>/dev/null && wait "$launcher" 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAILED: $*" >&2; tail -30 "$work/run.log" >&2; exit 1; }
export FORMATION_BIN_DIR="$build"
sed 's/duration: 200/duration: 15/' "$src/deploy/scenarios/paper-six-uav.yaml" > "$work/paper-15.yaml"
"$src/deploy/run-local.sh" "$work/paper-15.yaml" "$work/run" --realtime --foxglove-port 0 < /dev/null > "$work/run.log" 2>&1 &
launcher=$!
url=""
for _ in $(seq 1 120); do
  url=$(grep -m1 -o 'Foxglove WebSocket ws://[^ ]*' "$work/run.log" | cut -d' ' -f3)
  [ -n "$url" ] && break
  kill -0 "$launcher" 2>/dev/null || fail "the mission ended before the bridge was announced"
  sleep 0.5
done
[ -n "$url" ] || fail "no Foxglove WebSocket address in the station's log within 60 s"
echo "bridge at ${url%%\?*}"
node "$src/tests/foxglove/ws_client_test.cjs" "$src" "$url" 6 || fail "the Foxglove client did not get the mission"
wait "$launcher"; code=$?; launcher=""
[ "$code" -eq 0 ] || fail "the mission exited $code"
echo "ok: the mission ended well (exit 0) with the bridge serving"
