#!/usr/bin/env bash
# Installs, with apt-get only, the Debian 12 packages this project builds and
# runs with. Idempotent: when everything is present it prints nothing and
# exits 0. Nothing is downloaded from anywhere but Debian's archive (the npm
# packages come from deploy/install-web-deps.sh).
# --runtime: only what building the programs and flying a mission need
# (deploy/run.sh); without it, the test, benchmark and fuzz tool chains too.
# Usage: deploy/install-deps.sh [--runtime]
set -euo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac

# Building the programs and flying a mission.
runtime=(
  build-essential cmake pkg-config
  libeigen3-dev          # linear algebra
  libsuitesparse-dev     # LDL + AMD (KKT factorization), CHOLMOD
  libfastrtps-dev libfastcdr-dev fastddsgen   # Fast DDS and its IDL generator
  fastdds-tools          # fastdds shm clean (run-local.sh), the discovery server
  libyaml-cpp-dev        # scenario files
  libcli11-dev           # command lines
  libfmt-dev libspdlog-dev    # logs
  nlohmann-json3-dev     # results.json
  libcpp-httplib-dev     # the ground station's dashboard (HTTP on 127.0.0.1)
  libwebsocketpp-dev libasio-dev   # the ground station's Foxglove WebSocket bridge
  nodejs                 # npm: uPlot and Foxglove's schemas compiled in, run.mcap (deploy/install-web-deps.sh)
)
# Testing, benchmarking and fuzzing it (deploy/test.sh, deploy/fuzz.sh).
testing=(
  libgtest-dev libgmock-dev   # unit tests
  libbenchmark-dev       # benchmarks
  coinor-libipopt-dev    # the peer solver the benchmark compares against
  iproute2 nftables      # network-namespace fault-injection tests
  gnuplot-nox            # the plots in docs/ (deploy/coordination-study.sh)
  clang libclang-rt-14-dev    # libFuzzer targets (deploy/fuzz.sh)
  chromium               # the dashboard and report tests (headless)
  cyclonedds-dev cyclonedds-tools   # a second DDS vendor: the ROS 2 names test reads the mission with it
)
packages=("${runtime[@]}")
case "${1:-}" in
  --runtime) ;;
  "") packages+=("${testing[@]}") ;;
  *) echo "install-deps: unknown option $1 (--runtime or nothing)" >&2; exit 2 ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
# Debian's nodejs comes without npm (NodeSource's carries its own): ask for
# Debian's npm only where no npm is on the PATH.
if ! command -v npm >/dev/null && ! dpkg-query -W -f='${Status}' npm 2>/dev/null | grep -q "install ok installed"; then
  missing+=(npm)
fi
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
