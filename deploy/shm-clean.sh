#!/usr/bin/env bash
# Removes Fast DDS shared-memory files that no live process holds: ports,
# segments and their lock and mutex files, the data-sharing segments
# (fast_datasharing_*) and port files left without their lock by a SIGKILL.
# A file is removed only if no process on this host has it open or mapped
# and it has not changed for 2 s, so another mission's live files are
# never touched (its processes hold them) and nor is a file being created
# (shm_open, then mmap: a matter of microseconds).
# Fast DDS's own `fastdds shm clean` is not called: it has no age check,
# removes any port or segment whose lock file it finds unlocked, and takes
# each lock itself for a moment to test it, all beside missions that may
# be starting on this host (agents starting beside other tests' cleanups
# have died of a SIGBUS; the cause is not established, and this removes one
# candidate). The holder and age checks below remove the same stale files.
# Usage: deploy/shm-clean.sh [-v]   (-v: each file removed, then how many)
set -uo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
verbose="${1:-}"
[ $# -eq 0 ] || { [ $# -eq 1 ] && [ "$1" = -v ]; } || { echo "usage: $0 [-v] (unknown: $*)" >&2; exit 2; }
shopt -s nullglob
candidates=(/dev/shm/fast_datasharing_* /dev/shm/fastrtps_* /dev/shm/sem.fastrtps_*)
removed=0
report() { if [ "$verbose" = "-v" ]; then echo "shm-clean: removed $removed stale Fast DDS files no live process holds"; fi; }
if [ ${#candidates[@]} -eq 0 ]; then report; exit 0; fi
# Every /dev/shm file a live process has open or mapped.
held=$( { cat /proc/[0-9]*/maps 2>/dev/null; ls -l /proc/[0-9]*/fd 2>/dev/null; } |
        grep -o '/dev/shm/[^ ]*' | sed 's/ (deleted)$//' | sort -u)
now=$(date +%s)
for f in "${candidates[@]}"; do
  grep -qxF "$f" <<< "$held" && continue
  age=$(( now - $(stat -c %Y "$f" 2>/dev/null || echo "$now") ))
  [ "$age" -ge 2 ] || continue
  rm -f "$f" && removed=$((removed + 1)) && { [ "$verbose" != "-v" ] || echo "shm-clean: removed $f"; }
done
report
exit 0
