#!/usr/bin/env bash
# Every launcher in deploy/ answers --help (and -h) with its usage and does
# nothing else: run with a PATH that holds only bash and sed, from an empty
# directory, it must exit 0, print a usage line, say nothing on stderr and
# leave the directory empty. A launcher that went on to install, build or
# start anything would find none of its tools and fail, or leave files.
# Usage: tests/launchers/help_test.sh SOURCE_DIR
set -uo pipefail
src="${1:?usage: $0 SOURCE_DIR}"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
mkdir -p "$work/bin" "$work/cwd"
ln -s "$(command -v bash)" "$work/bin/bash"; ln -s "$(command -v sed)" "$work/bin/sed"
failed=0; n=0
for script in "$src"/deploy/*.sh; do
  for flag in --help -h; do
    n=$((n + 1))
    out=$(cd "$work/cwd" && env -i PATH="$work/bin" HOME="$work" bash "$script" "$flag" 2> "$work/err")
    rc=$?
    why=""
    [ "$rc" -eq 0 ] || why="exit $rc"
    grep -qi "usage" <<< "$out" || why="${why:+$why; }no usage line"
    [ ! -s "$work/err" ] || why="${why:+$why; }stderr: $(head -c 200 "$work/err")"
    [ -z "$(ls -A "$work/cwd")" ] || why="${why:+$why; }left files: $(ls -A "$work/cwd" | head -3 | tr '\n' ' ')"
    if [ -n "$why" ]; then echo "FAIL $(basename "$script") $flag: $why"; failed=$((failed + 1)); rm -rf "$work/cwd"/* "$work/cwd"/.[!.]* 2>/dev/null; fi
  done
done
echo "$((n - failed)) of $n launcher --help calls printed their usage and did nothing else"
[ "$failed" -eq 0 ]
