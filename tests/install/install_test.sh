#!/usr/bin/env bash
# cmake --install into a fresh prefix, then the paper mission flown from the
# prefix alone: every program answers --version, no installed file names the
# source or build tree, and (as root) the mission is flown with the source
# checkout hidden under an empty tmpfs in a private mount namespace, so that
# nothing can be read from it. Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$1"; src="$2"
work="$(mktemp -d /tmp/formation-install-test.XXXXXX)"
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
fail() { echo "FAILED: $*" >&2; exit 1; }
for p in uav_agent ground_station formation_reference formation_report formation_scenario formation_compare formation_rounds formation_record; do
  [ -x "$prefix/bin/$p" ] || fail "$p not installed"
  v=$("$prefix/bin/$p" --version) || fail "$p --version exited $?"
  [[ "$v" =~ ^uav_formation\ [0-9]+\.[0-9]+\.[0-9]+$ ]] || fail "$p --version printed '$v'"
done
echo "ok: every program installed and answers --version ($v)"
for f in share/uav_formation/dds/formation_qos.xml share/uav_formation/scenarios/paper-six-uav.yaml bin/formation-run-local bin/formation-shm-clean bin/formation-random-domain bin/formation-run-host bin/formation-keystore; do
  [ -e "$prefix/$f" ] || fail "$f not installed"
done
# No installed file names the source tree or the build tree.
real_src="$(cd "$src" && pwd -P)"; real_build="$(cd "$build" && pwd -P)"
if grep -rlaF -e "$real_src/" -e "$real_build/" "$prefix" > "$work/named.txt"; then
  fail "installed files name the source or build tree: $(tr '\n' ' ' < "$work/named.txt")"
fi
echo "ok: no installed file names $real_src or $real_build"
fly() {  # fly OUTDIR: the paper mission, 30 s, from the prefix; prints the launcher's exit code
  sed 's/duration: 200/duration: 30/' "$prefix/share/uav_formation/scenarios/paper-six-uav.yaml" > "$work/paper-30.yaml"
  (cd "$work" && env -u FORMATION_BIN_DIR "$prefix/bin/formation-run-local" "$work/paper-30.yaml" "$1" < /dev/null \
     > "$1.log" 2>&1; echo $?)
}
if [ "$(id -u)" -eq 0 ] && command -v unshare > /dev/null; then
  # The source tree (and the build tree, when it is inside it) hidden: an
  # empty tmpfs over it, seen only by this mount namespace.
  code=$(unshare -m --propagation private bash -c "mount -t tmpfs formation-hidden '$real_src' && \
    [ -z \"\$(ls -A '$real_src')\" ] && $(declare -f fly); prefix='$prefix'; work='$work'; fly '$work/out'")
  where="with $real_src hidden"
else
  code=$(fly "$work/out")
  where="(not root: the source tree was not hidden)"
fi
[ "$code" = "0" ] || { cat "$work/out.log" >&2; fail "the mission from the prefix exited $code $where"; }
[ -f "$work/out/results.json" ] && [ -f "$work/out/report.html" ] || fail "no results.json or report.html"
grep -q '"ok": true' "$work/out/results.json" || fail "results.json: not safe"
echo "ok: the paper mission (30 s) flew from $prefix $where: exit 0, results.json and report.html written"
# The installed keystore script makes a keystore the installed agent accepts.
"$prefix/bin/formation-keystore" create "$work/keys" 1 2 3 4 5 6 > /dev/null || fail "formation-keystore create"
"$prefix/bin/uav_agent" --scenario "$work/paper-30.yaml" --id 3 --security "$work/keys" --check ||
  fail "the installed agent refused the installed keystore script's keystore"
echo "ok: formation-keystore made a keystore the installed uav_agent accepts"
# The example environment file names this prefix's scenario.
env_scenario=$(sed -n 's/^FORMATION_SCENARIO=//p' "$prefix/share/uav_formation/systemd/formation.env.example")
[ "$env_scenario" = "$prefix/share/uav_formation/scenarios/paper-six-uav.yaml" ] && [ -f "$env_scenario" ] ||
  fail "formation.env.example names the scenario '$env_scenario', not this prefix's"
echo "ok: formation.env.example names $env_scenario"
# The systemd units, as installed (ExecStart in this prefix), pass systemd-analyze verify.
if command -v systemd-analyze > /dev/null; then
  units="$work/units"; mkdir -p "$units"
  cp "$prefix/share/uav_formation/systemd/"*.service "$units/"
  ln -s uav-agent@.service "$units/uav-agent@3.service"
  ln -s uav-agent-rejoin@.service "$units/uav-agent-rejoin@3.service"
  grep -q "ExecStart=$prefix/bin/ground_station " "$units/ground-station.service" || fail "ground-station.service: ExecStart not in $prefix/bin"
  if ! SYSTEMD_UNIT_PATH="$units:" systemd-analyze verify "$units/formation-discovery.service" \
       "$units/ground-station.service" "$units/uav-agent@3.service" "$units/uav-agent-rejoin@3.service" > "$work/verify.log" 2>&1 ||
     grep -E "formation|ground-station|uav-agent" "$work/verify.log"; then
    cat "$work/verify.log" >&2; fail "systemd-analyze verify"
  fi
  echo "ok: systemd-analyze verify passes on formation-discovery, ground-station, uav-agent@3 and uav-agent-rejoin@3"
else
  echo "skipped: systemd-analyze not installed (the units were not verified)"
fi
# FASTRTPS_DEFAULT_PROFILES_FILE is honoured (a missing file is refused by name).
if FASTRTPS_DEFAULT_PROFILES_FILE="$work/no-such.xml" "$prefix/bin/ground_station" \
     --scenario "$work/paper-30.yaml" --out "$work/x" --check > "$work/env.log" 2>&1; then
  fail "a missing FASTRTPS_DEFAULT_PROFILES_FILE was accepted"
fi
grep -q "FASTRTPS_DEFAULT_PROFILES_FILE=$work/no-such.xml: no such file" "$work/env.log" || { cat "$work/env.log" >&2; fail "no clear error"; }
echo "ok: FASTRTPS_DEFAULT_PROFILES_FILE is read (a missing one is refused by name)"
