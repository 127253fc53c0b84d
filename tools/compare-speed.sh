#!/usr/bin/env bash
# Frame times of two builds in alternated runs: for each scene, ROUNDS renders with the
# old checkout and ROUNDS with the new, interleaved, then the median frame_ms (all
# passes, glFinish-bracketed) of each and their ratio.
#   tools/compare-speed.sh OLD_CHECKOUT NEW_CHECKOUT [ROUNDS] [SCENE[:WxH[:SPP]] ...]
# Each checkout must hold a built build/terramarch and renders with its own shaders;
# caches are warmed by one untimed render each, after `terramarch bake`: a map rendered
# again and again ends up with its cone map cached (render.method = auto bakes it once
# the renders' work repays it, src/render/terrain_asset.h), and that steady state is what
# is timed.
set -euo pipefail
old=$(cd "$1" && pwd)
new=$(cd "$2" && pwd)
rounds=${3:-5}
shift $(($# < 3 ? $# : 3))
shots=("$@")
((${#shots[@]})) || shots=(scenes/default.json:640x360:1 scenes/hero.json:480x270:1
  scenes/showcase/fractals.json:480x270:1 scenes/tests/hills_grazing.json:480x270:1)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
render() {  # side scene size spp out
  local root=${!1}
  TERRAMARCH_CACHE_DIR="$work/cache-$1" TERRAMARCH_SHADER_DIR="$root/shaders" \
    "$root/build/terramarch" render "$root/$2" -o "$work/x.png" --quiet \
    --width "${3%x*}" --height "${3#*x}" --spp "$4" --stats "$5"
}
median() { sort -g | awk '{a[NR]=$1} END {print (NR % 2) ? a[(NR+1)/2] : (a[NR/2]+a[NR/2+1])/2}'; }
printf '| scene | size, spp | old median ms | new median ms | new/old |\n|---|---|---|---|---|\n'
for shot in "${shots[@]}"; do
  IFS=: read -r scene size spp <<<"$shot"
  size=${size:-480x270} spp=${spp:-1}
  for side in old new; do
    root=${!side}
    # (A scene on the flat default plane names no heightmap and has nothing to bake.)
    TERRAMARCH_CACHE_DIR="$work/cache-$side" "$root/build/terramarch" bake "$root/$scene" \
      >/dev/null 2>&1 || true
    render $side "$scene" "$size" "$spp" "$work/warm.json"
  done
  : >"$work/old.txt"; : >"$work/new.txt"
  for ((r = 0; r < rounds; ++r)); do
    for side in old new; do
      render $side "$scene" "$size" "$spp" "$work/s.json"
      python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['frame_ms'])" "$work/s.json" >>"$work/$side.txt"
    done
  done
  o=$(median <"$work/old.txt") n=$(median <"$work/new.txt")
  printf '| %s | %s, %s | %.1f | %.1f | %.3f |\n' "$scene" "$size" "$spp" "$o" "$n" "$(awk -v a="$n" -v b="$o" 'BEGIN {print a / b}')"
done
