#!/usr/bin/env bash
# The soak runs as a test: tools/soak.sh at its defaults (10,000 viewer frames with 200
# swaps of skies and heightmaps, a third of them broken, then 100 shots in one process),
# failing if the resident memory drifts more than 10% after the warm-up or a broken
# swap goes unreported. Skips (exit 77) without xvfb-run.
#   tests/stress/soak_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 src=$2
if ! command -v xvfb-run >/dev/null; then
  echo "SKIP: xvfb-run is not installed (Debian: xvfb); the viewer's soak is not run"
  exit 77
fi
bash "$src/tools/soak.sh" "$build" | grep -v '^[0-9]\|^shot '
