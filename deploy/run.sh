#!/usr/bin/env bash
# The main job. Installs missing Debian packages, builds, and runs it.
# For now that is the closed-loop solver demo: one UAV flying the benchmark
# scenario with the interior-point solver warm-started every step. The
# six-UAV mission over Fast DDS replaces it (issue #4).
# Usage: deploy/run.sh [OUTDIR]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="${1:-$root/out/solver-demo}"
"$root/deploy/build.sh"
"$root/build/tests/receding_horizon_demo" --steps 40 --out "$out"
