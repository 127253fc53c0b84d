#!/usr/bin/env bash
# The exact methods against the exact CPU reference (terramarch accuracy) on the shipped
# scenes, the shared real DEMs and terragen's adversarial maps (1 m grid; walls 9000 m
# high), from above, oblique, grazing at pitch 0, from outside the map and from low
# down: a markdown table of holes, false hits, ambiguous rays, depth error, steps and
# rays out of budget, at default settings.
#   tools/accuracy-battery.sh [BUILD_DIR] [WIDTHxHEIGHT]
#   METHODS="relaxed relaxed_binary" tools/accuracy-battery.sh    (default: cone maxmip)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
size=${2:-320x180}
w=${size%x*} h=${size#*x}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export TERRAMARCH_CACHE_DIR=${TERRAMARCH_CACHE_DIR:-$work/cache}
echo "| scene | view | method | holes | false hits | ambiguous | max err (texel) | steps/ray | steps max | out of budget | ms |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
row() {  # scene-file label view
  for m in ${METHODS:-cone maxmip}; do
    if ! "$build/terramarch" accuracy "$1" --json "$work/a.json" --method "$m" --width "$w" \
      --height "$h" --quiet 2>"$work/err"; then
      echo "| $2 | $3 | $m | skipped: $(tail -c 200 "$work/err" | tr -d '\n|') | | | | | | | |"
      continue
    fi
    python3 - "$work/a.json" "$2" "$3" "$m" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
print(f"| {sys.argv[2]} | {sys.argv[3]} | {sys.argv[4]} | {d['holes']} | {d['false_hits']} | "
      f"{d['grazing_ambiguous']} | {d['depth_error_max_texels']:.3g} | {d['steps_mean']:.1f} | "
      f"{d['steps_max']} | {d['budget_exhausted']} | {d['frame_ms']:.0f} |")
PY
  done
}
for s in scenes/default.json scenes/tests/hills_grazing.json scenes/tests/alpine_topdown.json \
  scenes/tests/alpine_cliff.json scenes/tests/alpine_overview.json scenes/tests/puget_sound.json \
  scenes/tests/st_helens_closeup.json; do
  row "$root/$s" "$s" "its camera"
done
for style in walls noise needles terraces; do
  "$build/terramarch-terragen" -o "$work/$style.png" --style "$style" --seed 3 >/dev/null
  top=9000
  [[ $style == walls ]] || top=600
  views=(
    "from above|[20, $((top + 3000)), 30]|[0, 0, 0]"
    "oblique|[-700, $((top + 100)), -700]|[0, $((top / 2)), 0]"
    "grazing, pitch 0|[-700, $((top / 2)), -650]|[500, $((top / 2)), 500]"
    "from outside the map|[0, $((top / 2 + 40)), -900]|[0, $((top / 2)), 0]"
    "low down|[3, 2, 3]|[100, $((top / 3)), 60]"
  )
  for v in "${views[@]}"; do
    IFS='|' read -r label eye target <<<"$v"
    cat >"$work/s.json" <<JSON
{"terrain": {"heightmap": "$work/$style.png", "size": [1024, 1024], "height_range": [0, $top]},
 "camera": {"position": $eye, "look_at": $target, "fov": 50}, "sun": {"shadows": false}}
JSON
    row "$work/s.json" "$style (1025², 0-$top m)" "$label"
  done
done
