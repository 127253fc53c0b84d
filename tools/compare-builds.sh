#!/usr/bin/env bash
# Renders every shipped scene with two builds and reports whether their linear EXR
# pixels are bit-identical: the check for a change that must not change any image.
#   tools/compare-builds.sh OLD_CHECKOUT NEW_CHECKOUT [WIDTH HEIGHT SPP]
# Each checkout must hold a built build/terramarch; each renders with its own shaders
# and its own empty cache. Exits 1 when any image differs.
set -euo pipefail
old=$(cd "$1" && pwd)
new=$(cd "$2" && pwd)
w=${3:-160} h=${4:-90} spp=${5:-2}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
while IFS= read -r scene; do
  name=$(echo "$scene" | tr '/' '_' | sed 's/\.json$//')
  for side in old new; do
    root=${!side}
    TERRAMARCH_CACHE_DIR="$work/cache-$side" TERRAMARCH_SHADER_DIR="$root/shaders" \
      "$root/build/terramarch" render "$root/$scene" -o "$work/$side-$name.exr" --quiet \
      --width "$w" --height "$h" --spp "$spp" 2>"$work/$side-$name.err" || true
  done
  if [[ ! -f $work/old-$name.exr && ! -f $work/new-$name.exr ]]; then
    echo "skip   $scene: $(head -c 200 "$work/old-$name.err")"
  elif [[ ! -f $work/new-$name.exr || ! -f $work/old-$name.exr ]]; then
    echo "FAILED $scene: $(head -c 300 "$work/new-$name.err" "$work/old-$name.err" | tr '\n' ' ')"
    status=1
  elif idiff -q -fail 0 -failpercent 0 "$work/old-$name.exr" "$work/new-$name.exr" >/dev/null 2>&1; then
    echo "same   $scene"
  else
    echo "DIFFER $scene: $(idiff -fail 0 "$work/old-$name.exr" "$work/new-$name.exr" 2>&1 | grep -i 'max error' | head -1)"
    status=1
  fi
done < <(cd "$new" && find scenes -name '*.json' | sort)
exit $status
