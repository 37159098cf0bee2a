#!/usr/bin/env bash
# Removes Fast DDS shared-memory files that no live process holds: first
# Fast DDS's own `fastdds shm clean` (ports and segments with their locks),
# then what it does not look at, the data-sharing segments
# (fast_datasharing_*) and port files left without their lock by a SIGKILL.
# A file is removed only if no process on this host has it open or mapped
# and it has not changed for 2 s, so another mission's live files are
# never touched (its processes hold them) and nor is a file being created
# (shm_open, then mmap: a matter of microseconds).
# Usage: deploy/shm-clean.sh [-v]   (-v: each file removed, then how many)
set -uo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
verbose="${1:-}"
[ $# -eq 0 ] || { [ $# -eq 1 ] && [ "$1" = -v ]; } || { echo "usage: $0 [-v] (unknown: $*)" >&2; exit 2; }
if command -v fastdds > /dev/null; then fastdds shm clean > /dev/null 2>&1 || true; fi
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
