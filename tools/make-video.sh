#!/usr/bin/env bash
# Frames to a video with Debian's ffmpeg: H.264 in MP4, yuv420p so that every player
# plays it. The frames are a printf pattern, as a shot list's {frame:04d} writes them.
#   tools/make-video.sh 'out/flythrough_%04d.png' out/flythrough.mp4 [FPS, default 24]
set -euo pipefail
[[ $# -ge 2 ]] || { echo "usage: tools/make-video.sh FRAME_PATTERN OUT.mp4 [FPS]" >&2; exit 2; }
pattern=$1 out=$2 fps=${3:-24}
command -v ffmpeg >/dev/null || { echo "make-video: ffmpeg is not installed (apt-get install ffmpeg)" >&2; exit 3; }
[[ $fps =~ ^[0-9]+([.][0-9]+)?$ ]] || { echo "make-video: FPS '$fps' is not a number" >&2; exit 2; }
first=$(printf "$pattern" 0)
[[ -f $first ]] || { echo "make-video: $first: no first frame (frame 0 of $pattern)" >&2; exit 2; }
tmp="$out.tmp$$.mp4"
trap 'rm -f "$tmp"' EXIT
# Even sizes for yuv420p; -y replaces only the temporary file.
ffmpeg -hide_banner -loglevel error -y -framerate "$fps" -i "$pattern" \
  -vf "scale=trunc(iw/2)*2:trunc(ih/2)*2" -c:v libx264 -pix_fmt yuv420p -movflags +faststart "$tmp"
mv "$tmp" "$out"
trap - EXIT
echo "make-video: wrote $out"
