#!/usr/bin/env bash
# Installs the front-end packages of common/report/web/package.json (uPlot
# and three.js, bundled into report.html and the dashboard at build time with
# esbuild; @mcap/core and @foxglove/schemas, which write run.mcap; the test
# packages, playwright-core among them, which drives Debian's chromium in the
# page tests) from the npm registry,
# exactly as package-lock.json pins them, into build-web/node_modules: never
# into the source tree. Idempotent: nothing happens while the installed lock
# matches. --runtime: the dependencies only (npm ci --omit=dev: what the
# build compiles in and run.mcap is written with), not the test packages.
# Usage: deploy/install-web-deps.sh [--runtime]
set -euo pipefail
# --help: this header, and nothing else is done.
case "${1:-}" in -h|--help) sed -n '2,/^set -/{/^#/s/^# \{0,1\}//p}' "$0"; exit 0 ;; esac
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
src="$root/common/report/web"
dest="$root/build-web"
omit=(); wanted="$dest/node_modules/playwright-core/package.json"   # a test package: all were installed
case "${1:-}" in
  --runtime) omit=(--omit=dev); wanted="$dest/node_modules/uplot/dist/uPlot.iife.min.js" ;;
  "") ;;
  *) echo "install-web-deps: unknown option $1 (--runtime or nothing)" >&2; exit 2 ;;
esac
if [ -f "$dest/package-lock.json" ] && cmp -s "$src/package-lock.json" "$dest/package-lock.json" &&
   [ -f "$dest/node_modules/uplot/dist/uPlot.iife.min.js" ] && [ -f "$wanted" ]; then
  exit 0
fi
command -v npm >/dev/null || { echo "install-web-deps: npm not found (deploy/install-deps.sh installs it)" >&2; exit 1; }
mkdir -p "$dest"
cp "$src/package.json" "$src/package-lock.json" "$dest/"
echo "install-web-deps: npm ci ${omit[*]} in $dest"
# No browser download: playwright-core drives /usr/bin/chromium.
(cd "$dest" && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci "${omit[@]}" --no-audit --no-fund --loglevel=error >/dev/null)
