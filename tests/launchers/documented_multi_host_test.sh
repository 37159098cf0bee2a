#!/usr/bin/env bash
# docs/deployment.md's multi-machine example, run as the page writes it:
# its hosts file and its command line, taken from the page, on one network
# namespace per machine at the file's addresses (deploy/netns.sh), each
# machine with its own checkout of this tree as its working directory and
# a copy of the keystore. The command is run on every host the file names
# (the page shows two and says "and so on"). The mission is the paper
# scenario shortened to 30 s. Every host must exit 0, the ground host's
# console show the dashboard, progress and the summary, and the station
# log the whole mission. Needs root (exit 77, the ctest skip code).
# Usage: documented_multi_host_test.sh SOURCE_DIR BUILD_DIR
set -uo pipefail
src="$(cd "$1" && pwd)"; build="$(cd "$2" && pwd)"
[ "$(id -u)" -eq 0 ] || { echo "skipped: needs root (network namespaces)"; exit 77; }
doc="$src/docs/deployment.md"
name="doc$((RANDOM % 10000))"
work="$(mktemp -d /tmp/formation-doc-multihost.XXXXXX)"
cleanup() { "$src/deploy/netns.sh" down "$name" > /dev/null 2>&1; rm -rf "$work"; }
trap cleanup EXIT
fail() { echo "FAILED: $*" >&2; for f in "$work"/*.console; do echo "--- $f"; tail -15 "$f"; done >&2; exit 1; }

# The page's two code blocks after "Each machine names itself:".
awk '/Each machine names itself:/ { on = 1 } on && /^```/ { n++; next } on && n == 1 { print > "/dev/stdout" } n >= 2 && on { exit }' "$doc" > "$work/hosts"
awk '/Each machine names itself:/ { on = 1 } on && /^```/ { n++; next } on && n == 3 { print } n >= 4 { exit }' "$doc" > "$work/commands"
grep -q '^ground ' "$work/hosts" || fail "no hosts file in $doc after 'Each machine names itself:'"
template=$(grep -m1 '^deploy/run-host.sh hosts ground ' "$work/commands" | sed 's/ *#.*$//')
[ -n "$template" ] || fail "no 'deploy/run-host.sh hosts ground ...' command in $doc"
echo "hosts file (from the page):"; cat "$work/hosts"
echo "command (from the page): $template"
hosts=($(awk '!/^#/ && NF { print $1 }' "$work/hosts"))
addresses=($(awk '!/^#/ && NF { print $2 }' "$work/hosts"))
"$src/deploy/netns.sh" up "$name" "${#hosts[@]}" > /dev/null || fail "netns up"
for i in "${!hosts[@]}"; do
  [ "$("$src/deploy/netns.sh" addr "$name" "$i")" = "${addresses[$i]}" ] ||
    fail "host $i is at $("$src/deploy/netns.sh" addr "$name" "$i"), the page says ${addresses[$i]}"
done

# Each machine: a checkout, the hosts file, mission.yaml and the keystore.
sed 's/duration: 200/duration: 30/' "$src/deploy/scenarios/paper-six-uav.yaml" > "$work/mission.yaml"
(cd "$work" && "$src/deploy/keystore.sh" create keys 1 2 3 4 5 6 > keystore.log) || fail "keystore create"
for h in "${hosts[@]}"; do
  mkdir -p "$work/$h"
  (cd "$src" && git ls-files -z deploy | xargs -0 cp --parents -t "$work/$h") || fail "a checkout for $h"
  cp "$work/hosts" "$work/mission.yaml" "$work/$h/"; cp -r "$work/keys" "$work/$h/keys"
done
pids=()
for i in "${!hosts[@]}"; do
  h="${hosts[$i]}"
  command="${template/ hosts ground / hosts $h }"
  FORMATION_BIN_DIR="$build" "$src/deploy/netns.sh" exec "$name" "$i" \
    bash -c "cd '$work/$h' && $command" > "$work/$h.console" 2>&1 < /dev/null &
  pids+=($!)
done
for i in "${!pids[@]}"; do
  wait "${pids[$i]}"; code=$?
  [ "$code" -eq 0 ] || fail "${hosts[$i]}: exit $code"
  echo "ok: ${hosts[$i]} exit 0"
done
for what in "dashboard http" "progress: step" "30 steps in" "safety ok"; do
  grep -q "$what" "$work/ground.console" || fail "the ground host's console does not show '$what'"
done
rows=$(($(wc -l < "$work/ground/out/trajectory.csv") - 1))
[ "$rows" -eq 180 ] || fail "trajectory.csv has $rows rows, 6 UAVs x 30 steps expected"
echo "ok: the page's multi-machine example flies (${#hosts[@]} hosts, 30 steps, safety ok)"
