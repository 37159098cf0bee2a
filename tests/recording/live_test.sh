#!/usr/bin/env bash
# A mission recorded live from DDS by formation_record, made into an MCAP
# recording by tools/mcap/record-mcap.cjs and read back by live_check.cjs
# (docs/recording.md, "Recorded live"):
#  - the paper mission in lockstep with UAV 6 killed at 20 s: one pose per
#    UAV per alive row of trajectory.csv, at its position, the plans and the
#    planner's figures of every UAV, the threat scenes, the station's stop;
#  - a secure real-time mission (DDS Security), recorded with the keystore's
#    observer identity from its start on: the same, from the first step the
#    recorder heard of each UAV (once its handshake with it completed) to
#    the end;
#  - a recorder stopped by SIGTERM leaves its recording whole; bad input
#    is refused by name (exit 2) and leaves no file.
# Usage: live_test.sh BUILD_DIR SOURCE_DIR
set -uo pipefail
build="$1"; src="$2"
work="$(mktemp -d /tmp/formation-live-record-test.XXXXXX)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  wait 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAILED: $*" >&2; for f in "$work"/*.log; do echo "--- $f"; tail -20 "$f"; done >&2; exit 1; }
export FORMATION_BIN_DIR="$build"
record="$build/tools/formation_record"
scenario="$src/deploy/scenarios/paper-six-uav.yaml"
mission=$(printf '%04x%04x%04x' $RANDOM $RANDOM $RANDOM)

# Lockstep, a kill. The recorder joins first, on a domain of the mission's
# own; a domain another mission holds is refused by the launcher (exit 4).
echo "at 20 kill 6" > "$work/commands.txt"
for attempt in 1 2 3; do
  domain=$("$src/deploy/dds/random-domain.sh")
  "$record" --scenario "$scenario" --out "$work/plain.ndjson" --domain "$domain" --mission "$mission" --seconds 120 \
    > "$work/record-plain.log" 2>&1 &
  recorder=$!; pids+=("$recorder")
  sleep 1
  "$src/deploy/run-local.sh" "$scenario" "$work/plain" --domain "$domain" --mission "$mission" \
    --commands "$work/commands.txt" < /dev/null > "$work/plain.log" 2>&1
  code=$?
  [ "$code" -ne 4 ] && break
  kill "$recorder" 2>/dev/null; wait "$recorder" 2>/dev/null
done
[ "$code" -eq 0 ] || fail "the lockstep mission exited $code"
wait "$recorder" || fail "formation_record exited $?"
grep -q "the station's stop" "$work/record-plain.log" || fail "the recorder did not stop at the station's stop"
node "$src/tools/mcap/record-mcap.cjs" "$work/plain.ndjson" "$work/plain.mcap" || fail "record-mcap exited $?"
node "$src/tests/recording/live_check.cjs" "$src" "$work/plain" "$work/plain.mcap" complete 200 ||
  fail "the lockstep recording does not hold the mission"

# DDS Security, real time (30 s), the observer identity joining the running
# mission, once the station has started it, as docs/recording.md says to.
# A recorder that joins while the others still join has its handshakes
# with some of them lost and resent for 10-30 s, or never completed (Fast
# DDS 2.9); the agents' own handshakes can take 10 s before the start.
"$src/deploy/keystore.sh" create "$work/keys" 1 2 3 4 5 6 > /dev/null || fail "keystore create"
"$src/deploy/keystore.sh" issue "$work/keys" observer > /dev/null || fail "keystore issue observer"
sed "s/duration: 200/duration: 30/" "$scenario" > "$work/paper-30.yaml"
# The recorder is told of a UAV 7 that does not fly: the writer it never
# matches is what a stalled handshake looks like, so it joins again with a
# new participant (every 8 s or so, at most 5 times), and the recording
# must come out whole across each replacement: one pose per step, none
# missing from the first on.
sed '/- {id: 6,/a\  - {id: 7, role: reconnaissance, position: [-2000, -2000, 2000], heading_deg: 0, speed: 40, slot: [-1500, -1500, 0], weight: 0.1}' \
  "$work/paper-30.yaml" > "$work/paper-30-and-7.yaml"
domain=$("$src/deploy/dds/random-domain.sh")
"$src/deploy/run-local.sh" "$work/paper-30.yaml" "$work/secure" --realtime --security "$work/keys" \
  --domain "$domain" --mission "$mission" < /dev/null > "$work/secure.log" 2>&1 &
launcher=$!; pids+=("$launcher")
for _ in $(seq 600); do
  grep -q "mission start" "$work/secure.log" 2>/dev/null && break
  kill -0 "$launcher" 2>/dev/null || break
  sleep 0.1
done
grep -q "mission start" "$work/secure.log" || fail "the secure mission did not start within 60 s"
"$record" --scenario "$work/paper-30-and-7.yaml" --out "$work/secure.ndjson" --domain "$domain" --mission "$mission" \
  --security "$work/keys" --seconds 90 > "$work/record-secure.log" 2>&1 &
recorder=$!; pids+=("$recorder")
wait "$launcher" || fail "the secure mission exited $?"
wait "$recorder" || fail "formation_record (observer) exited $?"
grep -q "DDS Security, identity observer" "$work/record-secure.log" || fail "the recorder did not read as the observer"
grep -q "UAV 7 not matched after 8 s; joining again with a new participant" "$work/record-secure.log" ||
  fail "the recorder did not join again for the UAV it never matched"
node "$src/tools/mcap/record-mcap.cjs" "$work/secure.ndjson" "$work/secure.mcap" || fail "record-mcap exited $?"
node "$src/tests/recording/live_check.cjs" "$src" "$work/secure" "$work/secure.mcap" from-first 8 ||
  fail "the secure recording does not hold the mission"
grep -o "DDS Security: .*" "$work/record-secure.log"

# Stopped by a signal: the recording is whole (header, samples, end line).
domain=$("$src/deploy/dds/random-domain.sh")
"$record" --scenario "$scenario" --out "$work/signal.ndjson" --domain "$domain" --seconds 60 > "$work/record-signal.log" 2>&1 &
recorder=$!; pids+=("$recorder")
sleep 2
kill -TERM "$recorder"
wait "$recorder"; code=$?
[ "$code" -eq 1 ] && [ -f "$work/signal.ndjson" ] && [ ! -e "$work/signal.ndjson.part" ] &&
  tail -1 "$work/signal.ndjson" | grep -q '"reason":"signal"' ||
  fail "a recorder stopped by SIGTERM with nothing heard: exit $code (1 expected), its file whole"
echo "ok: a recorder stopped by SIGTERM leaves its recording whole (and exits 1: nothing heard)"

# Bad input: refused by name, nothing written.
"$record" --scenario "$scenario" --out "$work/no-such-dir/x.ndjson" --domain 1 2> "$work/bad.err"; code=$?
[ "$code" -eq 2 ] && grep -q "no-such-dir" "$work/bad.err" || fail "an --out in a missing directory: exit $code"
echo '{"topic": "uav1/state"' > "$work/broken.ndjson"
node "$src/tools/mcap/record-mcap.cjs" "$work/broken.ndjson" "$work/broken.mcap" 2> "$work/broken.err"; code=$?
[ "$code" -eq 2 ] && [ ! -e "$work/broken.mcap" ] && grep -q "broken.ndjson:1: not JSON" "$work/broken.err" ||
  fail "a broken recording: exit $code, $(cat "$work/broken.err")"
head -3 "$work/plain.ndjson" > "$work/cut.ndjson"
node "$src/tools/mcap/record-mcap.cjs" "$work/cut.ndjson" "$work/cut.mcap" 2> "$work/cut.err"; code=$?
[ "$code" -eq 2 ] && [ ! -e "$work/cut.mcap" ] && grep -q "no end line" "$work/cut.err" ||
  fail "a recording without its end: exit $code, $(cat "$work/cut.err")"
echo "ok: bad input is refused by name and leaves no file"
