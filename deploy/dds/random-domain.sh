#!/usr/bin/env bash
# Prints a random DDS domain for a launch that was not given one: in 1..80,
# where every RTPS port of the domain (7400 + 250 × domain, and the 250
# after it) lies below this host's ephemeral port range (32768 on Linux by
# default), so no socket the kernel hands out can take a discovery port
# (docs/deployment.md, "DDS domains"). 81..100 are left for domains given
# by hand (the test suite pins its own there). A domain whose shared-memory
# ports are in use on this host is passed over (below).
set -euo pipefail
low=$(cut -f1 /proc/sys/net/ipv4/ip_local_port_range 2>/dev/null || echo 32768)
top=$(( (low - 7400) / 250 - 1 ))
[ "$top" -le 80 ] || top=80
# A host whose ephemeral range starts low leaves no such domain: any will do.
[ "$top" -ge 10 ] || top=200
# A domain with Fast DDS shared-memory ports on this host (/dev/shm/
# fastrtps_port<P>, P among the domain's ports) is in use by participants
# still alive, or holds what a killed one left: a mission started there
# beside them can lose a reader's samples. Such domains are passed over.
in_use() {
  local f p
  for f in /dev/shm/fastrtps_port*; do
    [ -e "$f" ] || continue
    p=${f#/dev/shm/fastrtps_port}; p=${p%%[!0-9]*}
    [ -n "$p" ] && [ "$p" -ge $(( 7400 + 250 * $1 )) ] && [ "$p" -lt $(( 7650 + 250 * $1 )) ] && return 0
  done
  return 1
}
for _ in $(seq 50); do
  d=$(( (RANDOM % top) + 1 ))
  in_use "$d" || { echo "$d"; exit 0; }
done
echo "$d"
