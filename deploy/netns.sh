#!/usr/bin/env bash
# "Machines" on this host for multi-host and loss-of-link tests: one network
# namespace per process, each with one veth link into a switch namespace
# that bridges them. Nothing touches the host's own network namespace.
#
#   deploy/netns.sh up NAME N         hosts NAME-0 .. NAME-(N-1), 198.18.0.1 .. 198.18.0.N/24
#   deploy/netns.sh down NAME         their processes killed, namespaces (and so veths,
#                                     the bridge and every nft table) removed
#   deploy/netns.sh exec NAME I CMD…  runs CMD on host I
#   deploy/netns.sh addr NAME I       host I's address
#   deploy/netns.sh drop NAME I [J]   host I drops every packet in and out (or only
#                                     those to and from host J), with nftables
#   deploy/netns.sh restore NAME I    host I passes everything again
#   deploy/netns.sh count NAME I      bytes and packets host I dropped so far
#   deploy/netns.sh meter NAME I      count host I's traffic on its link from now on
#   deploy/netns.sh traffic NAME I    "BYTES_OUT BYTES_IN PACKETS_OUT PACKETS_IN" host I
#                                     put on and took from its link since `meter` (UDP
#                                     and IP headers included; counted before any drop)
#
# Addresses come from 198.18.0.0/15 (RFC 2544, benchmarking) only; traffic
# never leaves this machine. Needs root (exit 77 otherwise, the ctest skip
# code). NAME: letters, digits and '-', at most 8 characters.
# Usage: deploy/netns.sh up|down|exec|addr|drop|restore|count|meter|traffic NAME ...
set -euo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac

die() { echo "netns: $*" >&2; exit 2; }
[ $# -ge 2 ] || die "usage: $0 up NAME N | down NAME | exec NAME I CMD... | addr NAME I | drop NAME I [J] | restore NAME I | count NAME I | meter NAME I | traffic NAME I"
verb="$1"; name="$2"; shift 2
[[ "$name" =~ ^[A-Za-z0-9-]{1,8}$ ]] || die "NAME must be 1-8 letters, digits or '-', got '$name'"
[ "$(id -u)" -eq 0 ] || { echo "netns: needs root (network namespaces)" >&2; exit 77; }
command -v ip > /dev/null || die "ip (iproute2) not found"

switch="$name-sw"
host() { echo "$name-$1"; }
address() { echo "198.18.0.$(( $1 + 1 ))"; }
index() {
  [[ "$1" =~ ^[0-9]+$ ]] || die "host index must be a number, got '$1'"
  ip netns list | grep -qw "$(host "$1")" || die "no host $(host "$1") (netns.sh up first)"
}

case "$verb" in
  up)
    [ $# -eq 1 ] && [[ "$1" =~ ^[0-9]+$ ]] && [ "$1" -ge 1 ] && [ "$1" -le 250 ] || die "up NAME N: N in [1, 250]"
    ip netns list | grep -qw "$switch" && die "$name is already up (netns.sh down $name first)"
    ip netns add "$switch"
    ip -n "$switch" link add br0 type bridge mcast_snooping 0
    ip -n "$switch" link set br0 up
    for i in $(seq 0 $(( $1 - 1 ))); do
      h="$(host "$i")"
      ip netns add "$h"
      ip link add eth0 netns "$h" type veth peer name "p$i" netns "$switch"
      ip -n "$switch" link set "p$i" master br0
      ip -n "$switch" link set "p$i" up
      ip -n "$h" link set lo up
      ip -n "$h" addr add "$(address "$i")/24" dev eth0
      ip -n "$h" link set eth0 up
      # DDS discovery is multicast: send it out of the one real interface.
      ip -n "$h" route add 224.0.0.0/4 dev eth0
    done
    ;;
  down)
    for ns in $(ip netns list | awk '{print $1}' | grep -E "^$name-([0-9]+|sw)$" || true); do
      pids=$(ip netns pids "$ns" 2> /dev/null || true)
      [ -n "$pids" ] && kill -TERM $pids 2> /dev/null || true
    done
    sleep 0.3
    for ns in $(ip netns list | awk '{print $1}' | grep -E "^$name-([0-9]+|sw)$" || true); do
      pids=$(ip netns pids "$ns" 2> /dev/null || true)
      [ -n "$pids" ] && kill -KILL $pids 2> /dev/null || true
      ip netns delete "$ns"
    done
    ;;
  exec)
    [ $# -ge 2 ] || die "exec NAME I CMD..."
    index "$1"; h="$(host "$1")"; shift
    exec ip netns exec "$h" "$@"
    ;;
  addr)
    [ $# -eq 1 ] || die "addr NAME I"
    index "$1"; address "$1"
    ;;
  drop)
    [ $# -ge 1 ] && [ $# -le 2 ] || die "drop NAME I [J]"
    index "$1"; h="$(host "$1")"
    match=""
    if [ $# -eq 2 ]; then index "$2"; match="ip saddr $(address "$2")"; fi
    out_match=""; [ $# -eq 2 ] && out_match="ip daddr $(address "$2")"
    ip netns exec "$h" nft delete table inet formation_fault 2> /dev/null || true
    ip netns exec "$h" nft -f - << EOF
table inet formation_fault {
  chain in { type filter hook input priority 0; policy accept; iifname "eth0" $match counter drop; }
  chain out { type filter hook output priority 0; policy accept; oifname "eth0" $out_match counter drop; }
}
EOF
    ;;
  restore)
    [ $# -eq 1 ] || die "restore NAME I"
    index "$1"
    ip netns exec "$(host "$1")" nft delete table inet formation_fault 2> /dev/null || true
    ;;
  count)
    [ $# -eq 1 ] || die "count NAME I"
    index "$1"
    ip netns exec "$(host "$1")" nft list table inet formation_fault 2> /dev/null | grep -o 'packets [0-9]* bytes [0-9]*' || true
    ;;
  meter)
    [ $# -eq 1 ] || die "meter NAME I"
    index "$1"; h="$(host "$1")"
    ip netns exec "$h" nft delete table inet formation_meter 2> /dev/null || true
    # Before the fault table (priority 0): what the host offers and what reaches it.
    ip netns exec "$h" nft -f - << EOF
table inet formation_meter {
  chain in { type filter hook input priority -10; policy accept; iifname "eth0" counter; }
  chain out { type filter hook output priority -10; policy accept; oifname "eth0" counter; }
}
EOF
    ;;
  traffic)
    [ $# -eq 1 ] || die "traffic NAME I"
    index "$1"
    ip netns exec "$(host "$1")" nft list table inet formation_meter 2> /dev/null |
      awk '/chain in/ {c = "in"} /chain out/ {c = "out"}
           /counter packets/ {for (i = 1; i <= NF; i++) { if ($i == "packets") p[c] = $(i + 1); if ($i == "bytes") b[c] = $(i + 1) }}
           END {print b["out"] + 0, b["in"] + 0, p["out"] + 0, p["in"] + 0}'
    ;;
  *) die "unknown verb '$verb' (up, down, exec, addr, drop, restore, count, meter, traffic)" ;;
esac
