#!/usr/bin/env bash
# Regenerates tests/references/NAME.png from scenes/tests/NAME.json with the current
# build. Run after an intended change to the look, then inspect the PNGs and commit.
#   tools/update-references.sh [BUILD_DIR]        (default: build)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
bin="$build/terramarch"
[[ -x $bin ]] || { echo "update-references: $bin not built" >&2; exit 2; }
for scene in "$root"/scenes/tests/*.json; do
  name=$(basename "$scene" .json)
  if "$bin" render "$scene" -o "$root/tests/references/$name.png" --quiet; then
    echo "updated tests/references/$name.png"
  else
    echo "update-references: $name failed (shared asset missing?); left as it was" >&2
  fi
done
