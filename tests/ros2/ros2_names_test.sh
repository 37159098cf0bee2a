#!/usr/bin/env bash
# The paper mission flown with --ros2-names (docs/ros2.md):
#  - its trajectory is byte for byte the one flown with the formation's own
#    names (the names change, nothing else);
#  - wire_capture, a Fast DDS participant on the ROS 2 names, takes one
#    sample of every top-level type off the wire, and decode_test.cjs
#    decodes each from the .msg definitions to the same values;
#  - Cyclone DDS reads rt/uav/state under the ROS 2 type name, and the
#    samples it reads are this mission's;
#  - flown again with DDS Security, the keystore's observer identity takes
#    every type off the wire (what each UAV addresses to another included),
#    and the same decoding holds.
# Usage: ros2_names_test.sh BUILD_DIR SOURCE_DIR WIRE_CAPTURE CYCLONE_READER
set -uo pipefail
build="$1"; src="$2"; capture_bin="$3"; cyclone_bin="$4"
work="$(mktemp -d /tmp/formation-ros2-test.XXXXXX)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  wait 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAILED: $*" >&2; for f in "$work"/*.log; do echo "--- $f"; tail -30 "$f"; done >&2; exit 1; }
export FORMATION_BIN_DIR="$build"
scenario="$src/deploy/scenarios/paper-six-uav.yaml"
mission=$(printf '%04x%04x%04x' $RANDOM $RANDOM $RANDOM)

"$src/deploy/run-local.sh" "$scenario" "$work/plain" --mission "$mission" < /dev/null > "$work/plain.log" 2>&1 ||
  fail "the mission with the formation's names exited $?"

# The readers join first, on a domain of their own; a domain another
# mission holds is refused by the launcher (exit 4): another one is tried.
for attempt in 1 2 3; do
  domain=$("$src/deploy/dds/random-domain.sh")
  rm -rf "$work/capture"
  "$capture_bin" --domain "$domain" --out "$work/capture" --seconds 90 > "$work/capture.log" 2>&1 &
  capture=$!; pids+=("$capture")
  "$cyclone_bin" "$domain" 1 100 90 > "$work/cyclone.log" 2>&1 &
  cyclone=$!; pids+=("$cyclone")
  sleep 1
  "$src/deploy/run-local.sh" "$scenario" "$work/ros2" --ros2-names --domain "$domain" --mission "$mission" \
    < /dev/null > "$work/ros2.log" 2>&1
  code=$?
  [ "$code" -ne 4 ] && break
  kill "$capture" "$cyclone" 2>/dev/null; wait "$capture" "$cyclone" 2>/dev/null
done
[ "$code" -eq 0 ] || fail "the mission with --ros2-names exited $code"
cmp -s "$work/plain/trajectory.csv" "$work/ros2/trajectory.csv" ||
  fail "trajectory.csv differs between the formation's names and --ros2-names"
echo "ok: --ros2-names flies the same trajectory.csv, byte for byte"

wait "$capture" || fail "wire_capture did not take every type off the wire"
cat "$work/capture.log"
node "$src/tests/ros2/decode_test.cjs" "$src" "$work/capture" || fail "the .msg definitions decode the wire differently"

wait "$cyclone" || fail "Cyclone DDS did not read rt/uav/state"
samples=$(grep -c '^sample ' "$work/cyclone.log")
ours=$(grep -c "^sample id=1 mission=0*$mission " "$work/cyclone.log")
[ "$samples" -ge 60 ] && [ "$ours" -eq "$samples" ] ||
  fail "Cyclone read $samples samples of rt/uav/state, $ours of them UAV 1's of mission $mission"
# Every round-0 state Cyclone read (the state at its step's start) is
# UAV 1's row of that step in trajectory.csv (dt = 1 s: t is the step).
checked=$(awk -F'[ =,]' '
  FNR == NR { if (FNR > 1 && $2 == 1) { x[$1] = $3; y[$1] = $4; z[$1] = $5 } next }
  /^sample / {
    for (i = 2; i < NF; i += 2) v[$i] = $(i + 1)
    if (v["round"] != 0 || v["step"] < 0) next
    s = v["step"]
    if (!(s in x)) { print "no row of step " s > "/dev/stderr"; bad = 1; next }
    d = (v["x"] - x[s])^2 + (v["y"] - y[s])^2 + (v["z"] - z[s])^2
    if (d > 1e-6) { print "step " s ": Cyclone read " v["x"] "," v["y"] "," v["z"] ", trajectory.csv has " x[s] "," y[s] "," z[s] > "/dev/stderr"; bad = 1 }
    n++
  }
  END { if (bad) exit 1; print n + 0 }' "$work/ros2/trajectory.csv" "$work/cyclone.log") ||
  fail "the states Cyclone read are not the trajectory's"
[ "$checked" -ge 10 ] || fail "Cyclone read only $checked round-0 states of the mission's steps"
grep '^sample ' "$work/cyclone.log" | grep -v 'step=-1' | head -2
echo "ok: Cyclone DDS read $samples samples of UAV 1 of this mission from rt/uav/state as formation_msgs::msg::dds_::UavState_;" \
     "$checked round-0 states, each at its step's position in trajectory.csv"

# A secure mission: the observer identity reads it all. In real time (15 s
# of the paper mission): a lockstep mission can end before the observer's
# security handshakes with every participant complete.
"$src/deploy/keystore.sh" create "$work/keys" 1 2 3 4 5 6 > /dev/null || fail "keystore create"
"$src/deploy/keystore.sh" issue "$work/keys" observer > /dev/null || fail "keystore issue observer"
rm -rf "$work/capture-secure"
domain=$("$src/deploy/dds/random-domain.sh")
# The window is the test's whole budget, not a figure: the capture ends as
# soon as it holds every type (about 25 s in), but a secure start on a
# loaded machine has taken over 50 s before the mission's samples flowed.
"$capture_bin" --domain "$domain" --out "$work/capture-secure" --seconds 150 --security "$work/keys" \
  > "$work/capture-secure.log" 2>&1 &
capture=$!; pids+=("$capture")
sleep 1
sed 's/duration: 200/duration: 15/' "$scenario" > "$work/paper-15.yaml"
"$src/deploy/run-local.sh" "$work/paper-15.yaml" "$work/secure" --realtime --ros2-names --security "$work/keys" \
  --domain "$domain" --mission "$mission" < /dev/null > "$work/secure.log" 2>&1 ||
  fail "the secure mission with --ros2-names exited $?"
wait "$capture" || fail "the observer did not take every type off the secure mission's wire"
cat "$work/capture-secure.log"
node "$src/tests/ros2/decode_test.cjs" "$src" "$work/capture-secure" || fail "the secure mission's samples decode differently"
echo "ok: with DDS Security, the observer identity read every type, and the .msg definitions decode them"
