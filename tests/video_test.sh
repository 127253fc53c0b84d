#!/usr/bin/env bash
# A camera path rendered as frames by a shot list, made into an MP4 by
# tools/make-video.sh: the video has every frame, and the frames differ (the camera
# moved). Skips (exit 77) when ffmpeg is absent.
#   tests/video_test.sh TERRAMARCH_BINARY SOURCE_DIR
set -euo pipefail
bin=$1 src=$2
if ! command -v ffmpeg >/dev/null || ! command -v ffprobe >/dev/null; then
  echo "SKIP: ffmpeg is not installed (Debian: ffmpeg); tools/make-video.sh is not checked"
  exit 77
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat >"$dir/shots.json" <<JSON
{
  "scene": "$src/scenes/default.json",
  "output": "frames/fly_{frame:04d}.png",
  "set": ["render.width=64", "render.height=36", "render.spp=1",
          "camera.path=[{\"time\": 0, \"position\": [-1700, 520, 1700], \"look_at\": [300, 180, -300]}, {\"time\": 1, \"position\": [900, 500, 1500], \"look_at\": [0, 200, -500]}]"],
  "shots": [{"name": "fly", "frames": 6, "seconds": [0, 1]}]
}
JSON
cd "$dir"
"$bin" render --shots shots.json -q
cmp -s frames/fly_0000.png frames/fly_0005.png && { echo "FAIL: the first and last frames are the same"; exit 1; }
bash "$src/tools/make-video.sh" 'frames/fly_%04d.png' fly.mp4 12 >/dev/null
frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 fly.mp4)
[[ $frames -eq 6 ]] || { echo "FAIL: the video has $frames frames, expected 6"; exit 1; }
echo "PASS: 6 frames along the camera path, and an MP4 of all 6"
