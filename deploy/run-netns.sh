#!/usr/bin/env bash
# Flies a scenario with every process on its own "machine" (a network
# namespace, deploy/netns.sh), over UDP only (no shared memory, no data
# sharing), in real time, each machine started by the multi-machine
# launcher deploy/run-host.sh from one hosts file (OUTDIR/hosts): the ground
# station and discovery server 0 on host 0, UAV k on the next hosts in the
# scenario's order, discovery server 1 beside the first UAV. Optionally cuts
# one UAV off the network mid-mission with nftables and lets it back
# (loss-of-link fault injection). OUTDIR/wire.csv: every host's bytes and
# packets on its link (nftables counters).
#
# Usage: deploy/run-netns.sh SCENARIO OUTDIR [--drop WHO AFTER FOR | --drop-link A B AFTER FOR] [--rounds R]
#                            [--security]
#   --security            DDS Security on every host, with a keystore made for
#                         this run (removed after); discovery by multicast then
#                         (Fast DDS 2.9.1 has no secure discovery server)
#   --drop WHO AFTER FOR  AFTER seconds into the mission, drop every packet of
#                         WHO's host (a UAV id, or "station" for the ground
#                         station's) for FOR seconds, then restore it; the
#                         wall-clock times go to OUTDIR/netfaults.csv
#   --drop-link A B AFTER FOR  the same for the packets between UAV A's and
#                         UAV B's hosts only (dropped on A's host, both ways)
# Needs root (exit 77 otherwise). Every namespace, table and process it
# made is removed on exit, also on failure or Ctrl-C. Exit code: the ground
# station's (0 done, 1 a UAV lost at the end or a failure, 2 bad input).
# FORMATION_JOIN_TIMEOUT_S (default here 120): how long every program waits
# for the others at start; 24 UAVs through the servers took 19-47 s here, and
# more than 60 s in 3 of 13 starts.
set -uo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
export FORMATION_JOIN_TIMEOUT_S="${FORMATION_JOIN_TIMEOUT_S:-120}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${FORMATION_BIN_DIR:-$root/build}"
netns="$root/deploy/netns.sh"
usage() { echo "usage: $0 SCENARIO OUTDIR [--drop UAV|station AFTER FOR | --drop-link A B AFTER FOR] [--rounds R]" >&2; exit 2; }
[ $# -ge 2 ] || usage
scenario="$1"; out="$2"; shift 2
drop=(); rounds=(); peer=""; secure=false
while [ $# -gt 0 ]; do
  case "$1" in
    --drop)
      [[ $# -ge 4 && "$2" =~ ^([0-9]+|station)$ && "$3" =~ ^[0-9]+([.][0-9]+)?$ && "$4" =~ ^[0-9]+([.][0-9]+)?$ ]] ||
        { echo "error: --drop needs WHO AFTER FOR (a UAV id or 'station', and two times in seconds)" >&2; exit 2; }
      drop=("$2" "$3" "$4"); shift 4 ;;
    --drop-link)
      [[ $# -ge 5 && "$2" =~ ^[0-9]+$ && "$3" =~ ^[0-9]+$ && "$2" != "$3" && "$4" =~ ^[0-9]+([.][0-9]+)?$ &&
         "$5" =~ ^[0-9]+([.][0-9]+)?$ ]] ||
        { echo "error: --drop-link needs A B AFTER FOR (two different UAV ids and two times in seconds)" >&2; exit 2; }
      drop=("$2" "$4" "$5"); peer="$3"; shift 5 ;;
    --security) secure=true; shift ;;
    --rounds) [[ $# -ge 2 && "$2" =~ ^[0-9]+$ ]] || { echo "error: --rounds needs an integer" >&2; exit 2; }
      rounds=(--rounds "$2"); shift 2 ;;
    *) echo "unknown option: $1" >&2; usage ;;
  esac
done
[ "$(id -u)" -eq 0 ] || { echo "run-netns: needs root (network namespaces)" >&2; exit 77; }
check=$("$bin/ground_station/ground_station" --scenario "$scenario" --out "$out" --check) || exit $?
ids=($(sed -n 's/^uav_ids: *//p' <<< "$check"))
[ ${#ids[@]} -gt 0 ] || { echo "error: $scenario: no UAV ids" >&2; exit 2; }
drop_host=""
if [ ${#drop[@]} -gt 0 ]; then
  [ "${drop[0]}" = station ] && drop_host=0
  for i in "${!ids[@]}"; do [ "${ids[$i]}" = "${drop[0]}" ] && drop_host=$(( i + 1 )); done
  [ -n "$drop_host" ] || { echo "error: --drop ${drop[0]}: no UAV with that id in $scenario" >&2; exit 2; }
  if [ -n "$peer" ]; then
    peer_host=""
    for i in "${!ids[@]}"; do [ "${ids[$i]}" = "$peer" ] && peer_host=$(( i + 1 )); done
    [ -n "$peer_host" ] || { echo "error: --drop-link: no UAV $peer in $scenario" >&2; exit 2; }
  fi
fi
mkdir -p "$out" 2> /dev/null && [ -w "$out" ] || { echo "error: $out: cannot create or write the output directory" >&2; exit 2; }
rm -f "$out"/{results.json,trajectory.csv,connectivity.csv,events.csv,links.csv,netfaults.csv,hosts,ground_station.log,wire.csv}

name="f$(( $$ % 10000000 ))"
keys=""
cleanup() { "$netns" down "$name" 2> /dev/null || true; [ -z "$keys" ] || rm -rf "$keys"; }
trap cleanup EXIT
trap 'echo "interrupted" >&2; exit 130' INT TERM
"$netns" up "$name" $(( ${#ids[@]} + 1 )) || exit 1
echo "run-netns: hosts $name-0 .. $name-${#ids[@]} (removed at exit)" >&2
# Every host's bytes on the wire, for OUTDIR/wire.csv.
for i in $(seq 0 ${#ids[@]}); do "$netns" meter "$name" "$i" || exit 1; done
domain=$("$root/deploy/dds/random-domain.sh")
mission=$(od -An -N8 -tx8 /dev/urandom | tr -d ' \n')
# The hosts file of this rehearsal, as an operator would write one.
{
  echo "# HOST ADDRESS WHAT (deploy/run-host.sh)"
  echo "h0 $("$netns" addr "$name" 0) station discovery"
  for i in "${!ids[@]}"; do
    echo "h$(( i + 1 )) $("$netns" addr "$name" $(( i + 1 ))) uav:${ids[$i]}$([ "$i" -eq 0 ] && echo " discovery")"
  done
} > "$out/hosts"
security=(--insecure)
if $secure; then
  keys=$(mktemp -d /tmp/formation-keys.XXXXXX)
  rmdir "$keys"
  "$root/deploy/keystore.sh" create "$keys" "${ids[@]}" > /dev/null || exit 1
  security=(--security "$keys")
fi
launch=(env FORMATION_BIN_DIR="$bin" "$root/deploy/run-host.sh" "$out/hosts")
options=("$scenario" "$out" "${security[@]}" --domain "$domain" --mission "$mission" "${rounds[@]}")
"$netns" exec "$name" 0 "${launch[@]}" h0 "${options[@]}" > "$out/host-h0.log" 2>&1 &
gs=$!
for i in "${!ids[@]}"; do
  "$netns" exec "$name" $(( i + 1 )) "${launch[@]}" "h$(( i + 1 ))" "${options[@]}" > "$out/host-h$(( i + 1 )).log" 2>&1 &
done

if [ -n "$drop_host" ]; then
  # The mission starts when the ground station has heard every agent.
  for _ in $(seq 600); do
    grep -q "mission start" "$out/ground_station.log" 2> /dev/null && break
    kill -0 "$gs" 2> /dev/null || break
    sleep 0.1
  done
  sleep "${drop[1]}"
  echo "event,uav,unix_s" > "$out/netfaults.csv"
  "$netns" drop "$name" "$drop_host" ${peer_host:-} && echo "drop,${drop[0]}${peer:+-$peer},$(date +%s.%N)" >> "$out/netfaults.csv"
  sleep "${drop[2]}"
  dropped=$("$netns" count "$name" "$drop_host" | awk '{p += $2; b += $4} END {print p + 0 "," b + 0}')
  "$netns" restore "$name" "$drop_host" && echo "restore,${drop[0]}${peer:+-$peer},$(date +%s.%N)" >> "$out/netfaults.csv"
  echo "run-netns: ${drop[0]}${peer:+–$peer} cut off for ${drop[2]} s (packets,bytes dropped: $dropped)" >&2
fi
status=0
wait "$gs" || status=$?
cat "$out/ground_station.log"
# Agents end on the ground station's stop; netns.sh down stops any left.
sleep 1
# What each host put on its link and took from it, discovery, heartbeats and
# acknowledgements included (UDP and IP headers too).
{
  echo "host,what,bytes_out,bytes_in,packets_out,packets_in"
  for i in $(seq 0 ${#ids[@]}); do
    what=station; [ "$i" -gt 0 ] && what="uav${ids[$(( i - 1 ))]}"
    echo "h$i,$what,$("$netns" traffic "$name" "$i" | tr ' ' ',')"
  done
} > "$out/wire.csv"
exit $status
