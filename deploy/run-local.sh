#!/usr/bin/env bash
# Runs a scenario as one ground station plus one uav_agent per UAV on this
# host (lockstep). Forwards Ctrl-C, leaves no orphan process, cleans stale
# Fast DDS shared-memory files with deploy/shm-clean.sh (only files no live
# process holds: another mission's are never touched), exits non-zero if
# any process failed.
# Exit code: the ground station's (0 done, 1 failure, 2 bad input, 3 safety
# violated, 130 interrupted), else the first agent's that was not 0, which
# the launcher names: 128 + N means the agent was killed by signal N (137:
# SIGKILL), also when its UAV came back from a process started outside this
# launcher (uav_agent --rejoin) and the mission ended well.
# The ground station reads operator commands from this script's stdin
# (ground_station/operator_commands.h), or from --commands FILE.
# Usage: deploy/run-local.sh SCENARIO OUTDIR [--domain N] [--realtime] [--commands FILE]
#                            [--rounds R | --max-rounds M] [--round-timeout-ms MS] [--transport default|udp] [--no-reconfigure] [--mission HEX]
#                            [--discovery] [--security DIR] [--join-timeout-s S] [--ros2-names] [--foxglove-port P]
# Every process carries one mission identity (--mission, default: a random
# one per run) and refuses samples of any other; a domain another mission
# uses is refused by the ground station before anything flies, and so is one
# whose discovery port another program holds (docs/deployment.md, "DDS
# domains and ports"); then a new random domain is tried (not when --domain
# was given).
# --rounds R: exactly R exchange rounds per step (default 3); --max-rounds M:
# rounds until each UAV and the neighbours it reads settled, at most M
# (docs/distributed.md, "Rounds that stop on a residual").
# --round-timeout-ms: lockstep, how long an agent waits for a neighbour's
# round before it goes on without it (default 2000; the ground station then
# waits up to (R + 2)·MS for a step's reports, at least 10 s). A lockstep run
# is deterministic as long as no such wait expires: raise it on a slow host
# (sanitizers) when the bytes must match.
# --transport udp: UDPv4 only, no shared memory or data sharing (as between
# machines); --no-reconfigure: the ablation of docs/faults.md.
# --discovery: discovery through two Fast DDS discovery servers on loopback
# (fast-discovery-server, ids 0 and 1, the second with a backup file)
# instead of multicast; every process is their client through
# ROS_DISCOVERY_SERVER. A ROS_DISCOVERY_SERVER already set is used as is.
# ROS_DOMAIN_ID, when set, pins the domain like --domain.
# --join-timeout-s: how long every process waits for the others to be
# discovered before the mission starts (default 60 s up to 24 UAVs, 300 s
# up to 48, 1200 s beyond, said before the wait).
# --security DIR: DDS Security with the keystore DIR (deploy/keystore.sh,
# docs/security.md) for every process; every identity in it is checked
# before anything starts.
# --ros2-names: ROS 2 names on the wire for every process (topics rt/...,
# types formation_msgs::msg::dds_::..._; docs/ros2.md).
# --foxglove-port P: the ground station also serves the Foxglove WebSocket
# protocol on port P (0: any free one; its address is in the log;
# docs/recording.md, "Live").
# --agents-per-process K: K agents in each uav_agent process, on one DDS
# participant (uav_agent --ids; the trajectory is the same). Default: one
# per process up to 12 UAVs; above, one process per core, the UAVs shared
# out among them (docs/deployment.md, "Agents that share a process"). A signal to a process (SIGSTOP, SIGKILL) reaches all its
# agents; the `kill` command still takes out one UAV. --security needs one
# per process (an identity is one UAV's).
set -uo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [ -z "${FORMATION_BIN_DIR:-}" ] && [ -x "$here/uav_agent" ] && [ -x "$here/ground_station" ]; then
  # Installed (cmake --install): bin/formation-run-local beside the programs.
  station_bin="$here/ground_station"; agent_bin="$here/uav_agent"; shm_clean="$here/formation-shm-clean"
  random_domain="$here/formation-random-domain"
else
  root="$(cd "$here/.." && pwd)"
  bin="${FORMATION_BIN_DIR:-$root/build}"
  station_bin="$bin/ground_station/ground_station"; agent_bin="$bin/agent/uav_agent"; shm_clean="$root/deploy/shm-clean.sh"
  random_domain="$root/deploy/dds/random-domain.sh"
fi
if [ $# -lt 2 ]; then
  echo "usage: $0 SCENARIO OUTDIR [--domain N] [--realtime] [--commands FILE] [--rounds R | --max-rounds M] [--round-timeout-ms MS]" \
       "[--transport default|udp] [--no-reconfigure] [--mission HEX] [--discovery] [--security DIR] [--join-timeout-s S]" \
       "[--ros2-names] [--foxglove-port P] [--agents-per-process K]" \
       "(--help: all of them)" >&2
  exit 2
fi
scenario="$1"; out="$2"; shift 2
domain="${ROS_DOMAIN_ID:-}"; discovery=false; mission=""; mode=--lockstep; commands=-; rounds=(); round_count=3
agent_timeout=(); station_timeout=(); transport=(); station_extra=(); security=(); join_s=""; naming=(); per_process=""
while [ $# -gt 0 ]; do
  case "$1" in
    --domain)
      [[ $# -ge 2 && "$2" =~ ^[0-9]+$ && "$2" -le 232 ]] || { echo "error: --domain needs an integer in [0, 232]" >&2; exit 2; }
      domain="$2"; shift 2 ;;
    --join-timeout-s)
      [[ $# -ge 2 && "$2" =~ ^[0-9]+$ && "$2" -ge 1 && "$2" -le 3600 ]] ||
        { echo "error: --join-timeout-s needs an integer in [1, 3600]" >&2; exit 2; }
      join_s="$2"; shift 2 ;;
    --mission)
      [[ $# -ge 2 && "$2" =~ ^[0-9a-fA-F]{1,16}$ ]] || { echo "error: --mission needs 1 to 16 hex digits" >&2; exit 2; }
      mission="$2"; shift 2 ;;
    --realtime) mode=--realtime; shift ;;
    --discovery) discovery=true; shift ;;
    --transport)
      [[ $# -ge 2 && ( "$2" == default || "$2" == udp ) ]] ||
        { echo "error: --transport needs default or udp" >&2; exit 2; }
      transport=(--transport "$2"); shift 2 ;;
    --no-reconfigure) station_extra+=(--no-reconfigure); shift ;;
    --ros2-names) naming=(--ros2-names); shift ;;
    --agents-per-process)
      [[ $# -ge 2 && "$2" =~ ^[0-9]+$ && "$2" -ge 1 && "$2" -le 10000 ]] ||
        { echo "error: --agents-per-process needs an integer in [1, 10000]" >&2; exit 2; }
      per_process="$2"; shift 2 ;;
    --foxglove-port)
      [[ $# -ge 2 && "$2" =~ ^[0-9]+$ && "$2" -le 65535 ]] || { echo "error: --foxglove-port needs a port in [0, 65535]" >&2; exit 2; }
      station_extra+=(--foxglove-port "$2"); shift 2 ;;
    --security)
      [ $# -ge 2 ] || { echo "error: --security needs a keystore directory" >&2; exit 2; }
      security=(--security "$2"); shift 2 ;;
    --rounds)
      [[ $# -ge 2 && "$2" =~ ^[0-9]+$ && "$2" -ge 1 && "$2" -le 50 ]] ||
        { echo "error: --rounds needs an integer in [1, 50]" >&2; exit 2; }
      [ ${#rounds[@]} -eq 0 ] || { echo "error: give --rounds or --max-rounds, once" >&2; exit 2; }
      rounds=(--rounds "$2"); round_count="$2"; shift 2 ;;
    --max-rounds)
      [[ $# -ge 2 && "$2" =~ ^[0-9]+$ && "$2" -ge 1 && "$2" -le 50 ]] ||
        { echo "error: --max-rounds needs an integer in [1, 50]" >&2; exit 2; }
      [ ${#rounds[@]} -eq 0 ] || { echo "error: give --rounds or --max-rounds, once" >&2; exit 2; }
      rounds=(--max-rounds "$2"); round_count="$2"; shift 2 ;;
    --round-timeout-ms)
      [[ $# -ge 2 && "$2" =~ ^[0-9]+$ && "$2" -ge 1 && "$2" -le 600000 ]] ||
        { echo "error: --round-timeout-ms needs an integer in [1, 600000]" >&2; exit 2; }
      agent_timeout=(--timeout-ms "$2"); round_ms="$2"; shift 2 ;;
    --commands)
      [ $# -ge 2 ] || { echo "--commands needs a file" >&2; exit 2; }
      [ -f "$2" ] || { echo "error: --commands $2: cannot open file" >&2; exit 2; }
      commands="$2"; shift 2 ;;
    *) echo "unknown option: $1" >&2; exit 2 ;;
  esac
done
if [ ${#security[@]} -gt 0 ] && [ -n "$per_process" ] && [ "$per_process" -gt 1 ]; then
  echo "error: --agents-per-process $per_process with --security: every agent needs its own participant under DDS Security" \
       "(its identity is one UAV's)" >&2
  exit 2
fi
[ -f "$scenario" ] || { echo "error: $scenario: cannot open file" >&2; exit 2; }
[[ -z "$domain" || ( "$domain" =~ ^[0-9]+$ && "$domain" -le 232 ) ]] ||
  { echo "error: ROS_DOMAIN_ID=$domain: expected an integer in [0, 232]" >&2; exit 2; }
if [ ${#agent_timeout[@]} -gt 0 ]; then
  step_ms=$(( (round_count + 2) * round_ms )); [ "$step_ms" -ge 10000 ] || step_ms=10000
  [ "$step_ms" -le 600000 ] || step_ms=600000
  station_timeout=(--timeout-ms "$step_ms")
fi
# Refuse a bad scenario before anything starts or is written; the UAV ids
# come from the scenario parser (ground_station --check), not from the text.
check=$("$station_bin" --scenario "$scenario" --out "$out" "${security[@]}" --check) || exit $?
ids=$(sed -n 's/^uav_ids: *//p' <<< "$check")
[ -n "$ids" ] || { echo "error: $scenario: uavs: no UAV ids found" >&2; exit 2; }
if [ ${#security[@]} -gt 0 ]; then
  for id in $ids; do "$agent_bin" --scenario "$scenario" --id "$id" "${security[@]}" --check || exit $?; done
fi
# OUTDIR must be writable before anything starts; a previous run's outputs
# are moved aside to OUTDIR/previous-run/ so they are never taken for this
# run's (nor lost).
mkdir -p "$out" 2>/dev/null && [ -d "$out" ] && [ -w "$out" ] ||
  { echo "error: $out: cannot create or write the output directory" >&2; exit 2; }
outputs=(results.json trajectory.csv connectivity.csv events.csv links.csv scenario.yaml threats.json solver.csv report.html)
for f in "${outputs[@]}"; do
  if [ -e "$out/$f" ]; then
    mkdir -p "$out/previous-run" && rm -f "${outputs[@]/#/$out/previous-run/}" &&
      for g in "${outputs[@]}"; do [ -e "$out/$g" ] && mv "$out/$g" "$out/previous-run/$g"; done
    echo "run-local: the previous run's outputs moved to $out/previous-run/" >&2
    break
  fi
done

[ -n "$mission" ] || mission=$(od -An -N8 -tx8 /dev/urandom | tr -d ' \n')
# A large formation is waited for long enough (docs/results.md, "Discovery
# on one host").
n_agents=$(wc -w <<< "$ids")
if [ -z "$join_s" ]; then
  if [ "$n_agents" -le 24 ]; then join_s=60; elif [ "$n_agents" -le 48 ]; then join_s=300; else join_s=1200; fi
fi
pinned_domain=$domain
# The agents' processes: groups of K ids, "3" or "1,2,3".
if [ -z "$per_process" ]; then
  # One process per core above 12 UAVs: with a participant's send buffers
  # allowed to grow (formation_qos.xml), the larger the share the faster on
  # 2 cores (docs/results.md, "Agents that share a process").
  per_process=1
  if [ ${#security[@]} -eq 0 ] && [ "$n_agents" -gt 12 ]; then
    cores=$(nproc 2>/dev/null || echo 1)
    per_process=$(( (n_agents + cores - 1) / cores ))
  fi
fi
groups=()
group=""; in_group=0
for id in $ids; do
  group="${group:+$group,}$id"; in_group=$((in_group + 1))
  if [ "$in_group" -eq "$per_process" ]; then groups+=("$group"); group=""; in_group=0; fi
done
[ -z "$group" ] || groups+=("$group")
[ ${#groups[@]} -eq "$n_agents" ] ||
  echo "run-local: $n_agents agents in ${#groups[@]} processes (up to $per_process each, one DDS participant per process)" >&2
# Discovery's time grows with the participants, not the agents: many
# processes are told so (100 agents in two processes are all heard within
# a second).
if [ ${#groups[@]} -gt 24 ]; then
  echo "run-local: $n_agents agents on one host: DDS discovery takes long at this size (measured on 2 cores:" \
       "24 agents, one process each, 1.1-1.9 s; 100 agents in 25 processes, 4 s; docs/results.md); waiting up" \
       "to $join_s s for all to join (--join-timeout-s S to change)" >&2
fi

pids=()
ds_pids=(); ds_dir=""
stop_discovery() {
  # The server ends on SIGINT (it ignores SIGTERM); SIGKILL after 3 s.
  for p in "${ds_pids[@]}"; do kill -INT "$p" 2>/dev/null || true; done
  for p in "${ds_pids[@]}"; do
    for _ in $(seq 30); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2>/dev/null || true
    wait "$p" 2>/dev/null || true
  done
  [ -z "$ds_dir" ] || rm -rf "$ds_dir"
}
# Two discovery servers on free loopback ports, both named in
# ROS_DISCOVERY_SERVER (position = server id), so that either can fail.
start_discovery() {
  if [ -n "${ROS_DISCOVERY_SERVER:-}" ]; then
    echo "run-local: discovery through ROS_DISCOVERY_SERVER=$ROS_DISCOVERY_SERVER (as set)" >&2; return 0
  fi
  command -v fast-discovery-server >/dev/null ||
    { echo "error: --discovery: fast-discovery-server not found (deploy/install-deps.sh installs fastdds-tools)" >&2; exit 1; }
  ds_dir=$(mktemp -d /tmp/formation-discovery.XXXXXX)
  local servers=() id port
  for id in 0 1; do
    for _ in 1 2 3 4 5 6 7 8; do
      port=$(( 20000 + RANDOM % 30000 ))
      local args=(-i "$id" -l 127.0.0.1 -p "$port"); [ "$id" -eq 1 ] && args+=(-b)
      (cd "$ds_dir" && exec fast-discovery-server "${args[@]}") > "$ds_dir/server$id.log" 2>&1 &
      local pid=$!
      sleep 0.3
      if kill -0 "$pid" 2>/dev/null; then ds_pids+=("$pid"); servers+=("127.0.0.1:$port"); break; fi
    done
    [ ${#servers[@]} -gt "$id" ] || { echo "error: --discovery: server $id did not start ($(cat "$ds_dir/server$id.log"))" >&2; stop_discovery; exit 1; }
  done
  export ROS_DISCOVERY_SERVER="${servers[0]};${servers[1]}"
  echo "run-local: discovery servers 0 and 1 (backup) at ROS_DISCOVERY_SERVER=$ROS_DISCOVERY_SERVER" >&2
}
stop_all() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  sleep 0.5
  for p in "${pids[@]}"; do kill -KILL "$p" 2>/dev/null || true; done
  # (Only these: the discovery servers, also children, outlive a retry.)
  [ ${#pids[@]} -eq 0 ] || wait "${pids[@]}" 2>/dev/null
  pids=()
}
cleanup() {
  stop_all
  # Ports, segments and data-sharing segments of processes that died
  # without closing them (a SIGKILL); only files no live process holds and
  # none younger than 2 s (deploy/shm-clean.sh): another mission's files
  # are never touched, nor one another mission is creating.
  "$shm_clean"
}
# Interrupted: the ground station first, and given time to write results.json
# for the steps flown (marked "interrupted"); then the agents.
interrupted() {
  echo "interrupted: stopping the ground station, then the agents" >&2
  if [ -n "${gs:-}" ]; then
    kill -TERM "$gs" 2>/dev/null || true
    for _ in $(seq 100); do kill -0 "$gs" 2>/dev/null || break; sleep 0.1; done
  fi
  cleanup
  stop_discovery
  exit 130
}
# A closed terminal (HUP) stops the mission as Ctrl-C does; a closed pipe
# on stdout or stderr (`run-local.sh ... | head`) must not kill the
# launcher and orphan its agents: its messages are then lost, not fatal.
trap interrupted INT TERM HUP
trap '' PIPE
if $discovery; then start_discovery; fi

for attempt in 1 2 3 4 5; do
  [ -n "$pinned_domain" ] || domain=$("$random_domain")
  echo "run-local: mission $mission on DDS domain $domain" >&2
  # Explicit stdin: a background job would otherwise read /dev/null.
  "$station_bin" --scenario "$scenario" --out "$out" $mode --domain "$domain" \
    --mission "$mission" --commands "$commands" --join-timeout-s "$join_s" "${station_timeout[@]}" "${transport[@]}" "${naming[@]}" \
    "${station_extra[@]}" "${security[@]}" 0<&0 &
  gs=$!; pids+=("$gs")
  for g in "${groups[@]}"; do
    if [[ "$g" == *,* ]]; then who=(--ids "$g"); else who=(--id "$g"); fi
    "$agent_bin" --scenario "$scenario" "${who[@]}" $mode --domain "$domain" --mission "$mission" \
      --join-timeout-s "$join_s" "${rounds[@]}" "${agent_timeout[@]}" "${transport[@]}" "${naming[@]}" "${security[@]}" </dev/null &
    pids+=("$!")
  done
  status=0
  wait "$gs" || status=$?
  # Real time: a ground station that died of a signal it was not sent (a
  # crash, SIGKILL, the OOM killer) is started again after 3 s, as systemd's
  # Restart=on-failure would, and takes the flying mission back (--resume,
  # docs/faults.md); three times at most.
  restarts=0
  while [ "$mode" = --realtime ] && [ "$status" -gt 128 ] && [ "$status" -ne 130 ] && [ "$restarts" -lt 3 ]; do
    restarts=$((restarts + 1))
    echo "run-local: the ground station was killed by signal $((status - 128)); starting it again in 3 s to take the mission back (--resume)" >&2
    sleep 3
    "$station_bin" --scenario "$scenario" --out "$out" $mode --resume --domain "$domain" \
      --mission "$mission" --commands "$commands" --join-timeout-s "$join_s" "${station_timeout[@]}" "${transport[@]}" "${naming[@]}" \
      "${station_extra[@]}" "${security[@]}" 0<&0 &
    gs=$!; pids[0]=$gs
    status=0
    wait "$gs" || status=$?
  done
  # 4: the domain is another mission's and nothing was flown: its agents
  # never started flying, stop them now; try another domain unless pinned.
  if [ "$status" -eq 4 ]; then
    stop_all
    if [ -z "$pinned_domain" ] && [ "$attempt" -lt 5 ]; then
      echo "run-local: DDS domain $domain cannot be used (above); trying another" >&2
      continue
    fi
    break
  fi
  agent_ids=("${groups[@]}")
  agents=("${pids[@]:1}")
  any_alive() { for p in "${agents[@]}"; do kill -0 "$p" 2>/dev/null && return 0; done; return 1; }
  # Agents end on the ground station's stop command, or by themselves when
  # it is gone: at once when it ended (its participant left); when it died
  # of a signal, once its writers' liveliness lapsed and their 5 s grace
  # passed (about 15 s here; an agent that missed the lapse would wait for
  # 60 s of silence). Give them that long, together, then stop the ones
  # left all at once.
  grace=50
  [ "$status" -gt 128 ] && grace=200
  for _ in $(seq "$grace"); do any_alive || break; sleep 0.1; done
  if any_alive; then
    for p in "${agents[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
    # A process that does not end on SIGTERM (hung inside its DDS library)
    # is killed: the launcher never waits forever.
    for _ in $(seq 50); do any_alive || break; sleep 0.1; done
    for p in "${agents[@]}"; do
      kill -0 "$p" 2>/dev/null && { echo "run-local: pid $p did not end on SIGTERM; killed" >&2; kill -KILL "$p" 2>/dev/null; }
    done
  fi
  for i in "${!agents[@]}"; do
    p=${agents[$i]}
    rc=0
    wait "$p" || rc=$?
    if [ "$rc" -ne 0 ]; then
      why="exited $rc"
      [ "$rc" -gt 128 ] && why="was killed by signal $((rc - 128)) (exit $rc)"
      label="uav ${agent_ids[$i]}"; [[ "${agent_ids[$i]}" == *,* ]] && label="uavs ${agent_ids[$i]}"
      echo "run-local: $label (pid $p) $why" >&2
      [ "$status" -eq 0 ] && status=$rc
    fi
  done
  break
done
trap - INT TERM
cleanup
stop_discovery
exit $status
