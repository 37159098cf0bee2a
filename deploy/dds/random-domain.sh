#!/usr/bin/env bash
# Prints a random DDS domain for a launch that was not given one: in 1..80,
# where every RTPS port of the domain (7400 + 250 × domain, and the 250
# after it) lies below this host's ephemeral port range (32768 on Linux by
# default), so no socket the kernel hands out can take a discovery port
# (docs/deployment.md, "DDS domains"). 81..100 are left for domains given
# by hand (the test suite pins its own there).
set -euo pipefail
low=$(cut -f1 /proc/sys/net/ipv4/ip_local_port_range 2>/dev/null || echo 32768)
top=$(( (low - 7400) / 250 - 1 ))
[ "$top" -le 80 ] || top=80
# A host whose ephemeral range starts low leaves no such domain: any will do.
[ "$top" -ge 10 ] || top=200
echo $(( (RANDOM % top) + 1 ))
