#!/usr/bin/env bash
# Regenerates tests/references/NAME.png from scenes/tests/NAME.json, and
# showcase_NAME.png from scenes/showcase/NAME.json (and showcase_hero.png from
# scenes/hero.json), with the current build. Run after an intended change to the look,
# then inspect the PNGs and commit.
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
# The showcases, at the size tests/test_reference_images.cpp renders them.
for scene in "$root"/scenes/showcase/*.json "$root"/scenes/hero.json; do
  name=showcase_$(basename "$scene" .json)
  if "$bin" render "$scene" -o "$root/tests/references/$name.png" --quiet \
    --width 240 --height 135 --spp 4; then
    echo "updated tests/references/$name.png"
  else
    echo "update-references: $name failed; left as it was" >&2
  fi
done
