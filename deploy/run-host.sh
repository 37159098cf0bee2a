#!/usr/bin/env bash
# Starts what one machine of a multi-machine mission runs (docs/deployment.md),
# in real time over UDP, from a hosts file naming what runs where:
#
#   # HOST    ADDRESS      WHAT RUNS THERE
#   ground    198.18.0.1   station discovery
#   air-1     198.18.0.2   discovery:11812 uav:1
#   air-2     198.18.0.3   uav:2,3
#
#   station          the ground station (exactly one in the file)
#   discovery[:PORT] a Fast DDS discovery server at ADDRESS:PORT (default 11811);
#                    the first in the file is server 0, the next server 1 (both
#                    with a backup file), and every process is their client
#   uav:ID[,ID...]   the agents of these UAVs (every UAV of the scenario on
#                    exactly one host)
#
# Usage: deploy/run-host.sh HOSTS HOST SCENARIO OUTDIR (--security DIR | --insecure)
#                           [--domain N] [--mission HEX] [--rounds R] [--commands FILE]
#   --security DIR  DDS Security with the keystore DIR (deploy/keystore.sh; the
#                   default a deployment must opt out of with --insecure). Fast DDS
#                   2.9.1 has no secure discovery server: with security on,
#                   participants discover each other by multicast (simple
#                   discovery) and the file's discovery servers are not started.
#   --domain N      the DDS domain (default $ROS_DOMAIN_ID, else 0); --mission the
#                   mission identity (default: from the scenario file's bytes, the
#                   same on every host holding the same file)
#   --commands FILE operator commands for the ground station (default none)
#
# Every host must be started with the same HOSTS, SCENARIO and options. Exit
# code: on the station's host the station's, elsewhere the worst agent's;
# 2 for bad input (the hosts file, the keystore, the options), before
# anything starts. Ctrl-C stops everything this script started.
set -uo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [ -z "${FORMATION_BIN_DIR:-}" ] && [ -x "$here/uav_agent" ] && [ -x "$here/ground_station" ]; then
  station_bin="$here/ground_station"; agent_bin="$here/uav_agent"   # installed: bin/formation-run-host
else
  bin="${FORMATION_BIN_DIR:-$(cd "$here/.." && pwd)/build}"
  station_bin="$bin/ground_station/ground_station"; agent_bin="$bin/agent/uav_agent"
fi
die() { echo "run-host: $*" >&2; exit 2; }
[ $# -ge 4 ] || die "usage: $0 HOSTS HOST SCENARIO OUTDIR (--security DIR | --insecure) [--domain N] [--mission HEX] [--rounds R] [--commands FILE]"
hosts="$1"; me="$2"; scenario="$3"; out="$4"; shift 4
security=(); insecure=false; domain="${ROS_DOMAIN_ID:-0}"; mission=(); rounds=(); commands=""
while [ $# -gt 0 ]; do
  case "$1" in
    --security) [ $# -ge 2 ] || die "--security needs a keystore directory"; security=(--security "$2"); shift 2 ;;
    --insecure) insecure=true; shift ;;
    --domain) [[ $# -ge 2 && "$2" =~ ^[0-9]+$ && "$2" -le 232 ]] || die "--domain needs an integer in [0, 232]"
      domain="$2"; shift 2 ;;
    --mission) [[ $# -ge 2 && "$2" =~ ^[0-9a-fA-F]{1,16}$ ]] || die "--mission needs 1 to 16 hex digits"
      mission=(--mission "$2"); shift 2 ;;
    --rounds) [[ $# -ge 2 && "$2" =~ ^[0-9]+$ && "$2" -ge 1 && "$2" -le 50 ]] || die "--rounds needs an integer in [1, 50]"
      rounds=(--rounds "$2"); shift 2 ;;
    --commands) [[ $# -ge 2 && -f "$2" ]] || die "--commands ${2:-}: cannot open file"; commands="$2"; shift 2 ;;
    *) die "unknown option $1" ;;
  esac
done
[[ "$domain" =~ ^[0-9]+$ && "$domain" -le 232 ]] || die "ROS_DOMAIN_ID=$domain: expected an integer in [0, 232]"
# Paths as given, made absolute before anything changes directory (each
# discovery server runs in its own).
out="$(realpath -m -- "$out")"; hosts="$(realpath -m -- "$hosts")"; scenario="$(realpath -m -- "$scenario")"
[ -z "$commands" ] || commands="$(realpath -m -- "$commands")"
[ ${#security[@]} -eq 0 ] || security=(--security "$(realpath -m -- "${security[1]}")")
if [ ${#security[@]} -eq 0 ] && ! $insecure; then
  die "say --security DIR (a keystore from deploy/keystore.sh) or --insecure: a multi-machine mission runs with DDS Security unless told not to"
fi
[ ${#security[@]} -gt 0 ] && $insecure && die "--security and --insecure exclude each other"
[ -f "$hosts" ] && [ -r "$hosts" ] || die "$hosts: cannot read the hosts file"
check=$("$station_bin" --scenario "$scenario" --out "$out" "${security[@]}" --check) || exit $?
declare -A in_scenario=()
for id in $(sed -n 's/^uav_ids: *//p' <<< "$check"); do in_scenario[$id]=1; done
[ ${#in_scenario[@]} -gt 0 ] || die "$scenario: no UAV ids"

# The hosts file: every line checked, every UAV on exactly one host.
declare -A host_line=() uav_line=() uav_host=()
station_host=""; station_line=""; servers=(); server_hosts=(); server_addrs=(); server_ports=()
mine_uavs=(); mine_servers=(); mine_station=false; my_address=""
n=0
while IFS= read -r line || [ -n "$line" ]; do
  n=$((n + 1))
  line="${line%%#*}"
  read -ra f <<< "$line"
  [ ${#f[@]} -eq 0 ] && continue
  where="$hosts:$n"
  [ ${#f[@]} -ge 3 ] || die "$where: expected HOST ADDRESS WHAT..., got '${f[*]}'"
  host="${f[0]}"; addr="${f[1]}"
  [[ "$host" =~ ^[A-Za-z0-9][A-Za-z0-9._-]*$ ]] || die "$where: '$host' is not a host name"
  [ -z "${host_line[$host]:-}" ] || die "$where: host $host is also on line ${host_line[$host]}"
  host_line[$host]=$n
  [[ "$addr" =~ ^([0-9]{1,3})\.([0-9]{1,3})\.([0-9]{1,3})\.([0-9]{1,3})$ ]] &&
    [ "${BASH_REMATCH[1]}" -le 255 ] && [ "${BASH_REMATCH[2]}" -le 255 ] && [ "${BASH_REMATCH[3]}" -le 255 ] &&
    [ "${BASH_REMATCH[4]}" -le 255 ] || die "$where: '$addr' is not an IPv4 address"
  [ "$host" = "$me" ] && my_address="$addr"
  for item in "${f[@]:2}"; do
    case "$item" in
      station)
        [ -z "$station_host" ] || die "$where: a second station (the first is on line $station_line)"
        station_host="$host"; station_line=$n
        [ "$host" = "$me" ] && mine_station=true ;;
      discovery|discovery:*)
        port=11811
        if [ "$item" != discovery ]; then
          port="${item#discovery:}"
          [[ "$port" =~ ^[0-9]+$ && "$port" -ge 1024 && "$port" -le 65535 ]] || die "$where: '$item': a port in [1024, 65535]"
        fi
        [ "${#servers[@]}" -lt 2 ] || die "$where: a third discovery server (servers 0 and 1 are enough: each backs the other)"
        [ "$host" = "$me" ] && mine_servers+=("${#servers[@]}")
        servers+=("$addr:$port"); server_hosts+=("$host"); server_addrs+=("$addr"); server_ports+=("$port") ;;
      uav:*)
        list="${item#uav:}"
        [[ "$list" =~ ^[0-9]+(,[0-9]+)*$ ]] || die "$where: '$item': expected uav:ID or uav:ID,ID,..."
        IFS=, read -ra ids <<< "$list"
        for id in "${ids[@]}"; do
          id=$((10#$id))
          [ -n "${in_scenario[$id]:-}" ] || die "$where: uav:$id: $scenario has no UAV $id (it has ${!in_scenario[*]})"
          [ -z "${uav_line[$id]:-}" ] || die "$where: UAV $id is also on line ${uav_line[$id]}"
          uav_line[$id]=$n; uav_host[$id]="$host"
          [ "$host" = "$me" ] && mine_uavs+=("$id")
        done ;;
      *) die "$where: '$item' is not station, discovery[:PORT] or uav:ID[,ID...]" ;;
    esac
  done
done < "$hosts"
[ -n "${host_line[$me]:-}" ] || die "$hosts: no host named $me"
[ -n "$station_host" ] || die "$hosts: no host runs the station"
missing=""
for id in "${!in_scenario[@]}"; do [ -n "${uav_line[$id]:-}" ] || missing+=" $id"; done
[ -z "$missing" ] || die "$hosts: UAVs$missing of $scenario run on no host"
if [ ${#security[@]} -eq 0 ]; then
  [ ${#servers[@]} -gt 0 ] || die "$hosts: no discovery server (say discovery on one or two hosts)"
else
  # No secure discovery server in Fast DDS 2.9.1 (docs/security.md).
  [ ${#servers[@]} -eq 0 ] || echo "run-host: DDS Security: discovery by multicast; the hosts file's discovery servers are not used" >&2
  servers=(); mine_servers=()
fi
# Every identity this host uses must be valid before anything starts.
if [ ${#security[@]} -gt 0 ]; then
  for id in "${mine_uavs[@]}"; do "$agent_bin" --scenario "$scenario" --id "$id" "${security[@]}" --check || exit $?; done
fi
mkdir -p "$out" 2> /dev/null && [ -w "$out" ] || die "$out: cannot create or write the output directory"

pids=(); server_pids=()
stop_everything() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2> /dev/null || true; done
  for p in "${pids[@]}"; do
    for _ in $(seq 30); do kill -0 "$p" 2> /dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2> /dev/null || true
  done
  # A discovery server ends on SIGINT (it ignores SIGTERM).
  for p in "${server_pids[@]}"; do kill -INT "$p" 2> /dev/null || true; done
  for p in "${server_pids[@]}"; do
    for _ in $(seq 30); do kill -0 "$p" 2> /dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2> /dev/null || true
  done
  wait 2> /dev/null
}
trap 'echo "run-host: interrupted" >&2; stop_everything; exit 130' INT TERM

for i in "${mine_servers[@]}"; do
  command -v fast-discovery-server > /dev/null || { echo "run-host: fast-discovery-server not found (deploy/install-deps.sh)" >&2; exit 1; }
  # A new mission starts with an empty server: a backup file left in OUTDIR
  # by an earlier mission would bring back its participants (seen: the
  # station then refused the domain as another mission's).
  d="$out/discovery-$i"; rm -rf "$d"; mkdir -p "$d"
  # The server over UDP only, as every client, with the clients' 4 MiB socket
  # buffers (the default 208 KiB dropped 30 000 datagrams on each server host
  # while 24 agents discovered each other): with Fast DDS's builtin
  # transports it would also listen on shared memory, which crosses network
  # namespaces, where any process on the machine could reach it. A profile given with -x replaces the command line's settings,
  # so it names them all: server id i (its GUID prefix, the one
  # ROS_DISCOVERY_SERVER's position i stands for), address, port, backup.
  cat > "$d/server.xml" << XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns="http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles">
  <profiles>
    <transport_descriptors>
      <transport_descriptor>
        <transport_id>udp</transport_id><type>UDPv4</type>
        <sendBufferSize>4194304</sendBufferSize><receiveBufferSize>4194304</receiveBufferSize>
      </transport_descriptor>
    </transport_descriptors>
    <participant profile_name="formation_discovery_server_$i" is_default_profile="true">
      <rtps>
        <prefix>44.53.$(printf '%02x' "$i").5f.45.50.52.4f.53.49.4d.41</prefix>
        <userTransports><transport_id>udp</transport_id></userTransports>
        <useBuiltinTransports>false</useBuiltinTransports>
        <builtin>
          <discovery_config><discoveryProtocol>BACKUP</discoveryProtocol></discovery_config>
          <metatrafficUnicastLocatorList>
            <locator><udpv4><address>${server_addrs[$i]}</address><port>${server_ports[$i]}</port></udpv4></locator>
          </metatrafficUnicastLocatorList>
        </builtin>
      </rtps>
    </participant>
  </profiles>
</dds>
XML
  (cd "$d" && exec fast-discovery-server -x "$d/server.xml") > "$d/server.log" 2>&1 &
  pid=$!; server_pids+=("$pid")
  # Announced only once it has bound its UDP port itself (ss: this host's
  # sockets with their processes; a port another process holds is not it),
  # and only while it runs: up to 5 s.
  listening=false
  for _ in $(seq 50); do
    kill -0 "$pid" 2> /dev/null || break
    if ss -Hlunp "sport = :${server_ports[$i]}" 2> /dev/null | grep -q "pid=$pid,"; then listening=true; break; fi
    sleep 0.1
  done
  $listening ||
    { echo "run-host: discovery server $i is not listening at ${servers[$i]}: $(cat "$d/server.log")" >&2; stop_everything; exit 1; }
  echo "run-host: discovery server $i at ${servers[$i]}" >&2
done
if [ ${#servers[@]} -gt 0 ]; then
  export ROS_DISCOVERY_SERVER="$(IFS=';'; echo "${servers[*]}")"
fi
common=(--scenario "$scenario" --realtime --transport udp --domain "$domain" "${mission[@]}" "${security[@]}")
what=""; $mine_station && what="the station, "
[ ${#mine_uavs[@]} -gt 0 ] && what+="UAVs ${mine_uavs[*]}, "
echo "run-host: $me ($my_address): ${what}on DDS domain $domain${ROS_DISCOVERY_SERVER:+, discovery through $ROS_DISCOVERY_SERVER}${security:+, DDS Security}" >&2
station_pid=""
if $mine_station; then
  # Its log goes to the file and to this console too: the dashboard's
  # address, progress, events and the summary are the operator's to see.
  "$station_bin" "${common[@]}" --out "$out" --commands "$commands" < /dev/null \
    > >(tee "$out/ground_station.log" >&2) 2>&1 &
  station_pid=$!; pids+=("$station_pid")
fi
for id in "${mine_uavs[@]}"; do
  "$agent_bin" "${common[@]}" --id "$id" "${rounds[@]}" < /dev/null > "$out/uav$id.log" 2>&1 &
  pids+=("$!")
done
status=0
if [ -n "$station_pid" ]; then
  wait "$station_pid" || status=$?
  # The agents here end on the station's stop; a moment, then the rest.
  for p in "${pids[@]:1}"; do
    for _ in $(seq 50); do kill -0 "$p" 2> /dev/null || break; sleep 0.1; done
  done
else
  for p in "${pids[@]}"; do wait "$p" || { rc=$?; [ "$rc" -gt "$status" ] && status=$rc; }; done
fi
trap - INT TERM
stop_everything
exit $status
