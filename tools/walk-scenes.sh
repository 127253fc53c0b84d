#!/usr/bin/env bash
# The viewer's walk over every shipped scene (docs/benchmarks.md, "Frames that run out of
# time"): 150 scripted frames under Xvfb, walking forward for 3 s then standing, at
# WIDTHxHEIGHT. Prints a Markdown table of each scene's moving frames (median, 95th
# percentile and worst, ms), its moving resolution scale (median and least), how many
# moving frames stopped tracing early, and its worst still frame. Needs xvfb-run.
#   tools/walk-scenes.sh [BUILD_DIR] [WIDTHxHEIGHT]      (defaults: build 640x360)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
size=${2:-640x360}
[[ $size =~ ^[0-9]+x[0-9]+$ ]] || { echo "walk-scenes: size '$size' is not WIDTHxHEIGHT" >&2; exit 2; }
viewer="$build/terramarch-view"
[[ -x $viewer ]] || { echo "walk-scenes: $viewer not built" >&2; exit 2; }
command -v xvfb-run >/dev/null || { echo "walk-scenes: xvfb-run is not installed" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '0.0 mode walk\n0.0 key W down\n3.0 key W up\n' >"$work/walk.txt"
echo "| scene | moving ms: median, p95, max | scale: median, least | frames cut | still ms, max |"
echo "|---|---|---|---|---|"
cd "$root"
for scene in scenes/default.json scenes/hero.json scenes/objects.json scenes/showcase/*.json \
  scenes/gallery/*.json; do
  if ! xvfb-run -a -s "-screen 0 1280x800x24" "$viewer" "$scene" --script "$work/walk.txt" \
    --frames 150 --width "${size%x*}" --height "${size#*x}" --stats "$work/stats.json" \
    >"$work/log.txt" 2>&1; then
    echo "| $scene | failed: $(tail -1 "$work/log.txt") | | | |"
    continue
  fi
  python3 - "$scene" "$work/stats.json" <<'EOF'
import json, sys
s = json.load(open(sys.argv[2]))
m, r, still = s["moving_frame_ms"], s["resolution_scale_moving"], s["still_frame_ms"]
print("| %s | %.1f, %.1f, %.1f | %.2f, %.2f | %d | %.1f |" % (
    sys.argv[1], m["median"], m["p95"], m["max"], r["median"], r["min"],
    s["moving_frames_cut"], still["max"]))
EOF
done
