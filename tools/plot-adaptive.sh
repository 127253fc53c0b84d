#!/usr/bin/env bash
# Run time against image error, fixed sample counts against adaptive sampling
# (render.noise_threshold) and edge-adaptive antialiasing (render.aa_contrast 0.01): for
# each scene, a reference at REF_SPP samples, then renders at fixed spp, at noise
# thresholds (capped at CAP_SPP) and by edges at each spp, each one's PSNR against the
# reference (displayed 8-bit images, oiiotool --diff) beside its frame time and the
# samples it took. Writes OUT.txt (the table) and OUT.png (the plot, gnuplot).
#   tools/plot-adaptive.sh [BUILD_DIR] [OUT_PREFIX]     (default: build, docs/adaptive)
# Environment: WIDTH, HEIGHT (640x360), REF_SPP (1024), CAP_SPP (64), SCENES.
# Needs gnuplot (Debian: gnuplot-nox) and oiiotool (openimageio-tools).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
out=${2:-$root/docs/adaptive}
bin="$build/terramarch"
[[ -x $bin ]] || { echo "plot-adaptive: $bin not built" >&2; exit 2; }
for tool in gnuplot oiiotool; do
  command -v $tool >/dev/null || { echo "plot-adaptive: $tool is not installed" >&2; exit 3; }
done
width=${WIDTH:-640} height=${HEIGHT:-360} refSpp=${REF_SPP:-1024} cap=${CAP_SPP:-64}
scenes=${SCENES:-"scenes/default.json scenes/hero.json"}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# One render: prints "frame_ms samples_per_pixel_mean psnr".
measure() {
  local scene=$1 name=$2
  shift 2
  "$bin" render "$root/$scene" -o "$work/$name.png" --width "$width" --height "$height" \
    --stats "$work/$name.json" -q "$@"
  local ms spp psnr
  ms=$(sed -n 's/.*"frame_ms": \([0-9.e+-]*\).*/\1/p' "$work/$name.json")
  spp=$(sed -n 's/.*"samples_per_pixel_mean": \([0-9.e+-]*\).*/\1/p' "$work/$name.json")
  psnr=$(oiiotool "$work/ref.png" "$work/$name.png" --diff 2>&1 |
    sed -n 's/.*Peak SNR = \([0-9.inf]*\).*/\1/p' || true)
  echo "$ms $spp ${psnr:-inf}"
}

{
  echo "# terramarch: frame time against PSNR (dB, displayed 8-bit image) against a"
  echo "# $refSpp-spp reference, ${width}x${height}; fixed spp, edges (aa_contrast 0.01) at each spp, and noise thresholds capped at $cap spp."
  echo "# $(date -u +%Y-%m-%d), $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo '?'), $(nproc) cores"
  echo "# scene mode setting frame_ms samples_per_pixel psnr_db"
} >"$out.txt"
for scene in $scenes; do
  name=$(basename "$scene" .json)
  echo "plot-adaptive: $name: the $refSpp-spp reference" >&2
  "$bin" render "$root/$scene" -o "$work/ref.png" --width "$width" --height "$height" \
    --spp "$refSpp" --set render.aa_contrast=0 --set render.first_sample=100000 -q
  for spp in 1 2 4 8 16 32 64; do
    [[ $spp -le $cap ]] || continue
    echo "$name fixed $spp $(measure "$scene" "fixed$spp" --spp "$spp" --set render.aa_contrast=0)" >>"$out.txt"
    echo "$name edges $spp $(measure "$scene" "edges$spp" --spp "$spp" --set render.aa_contrast=0.01)" >>"$out.txt"
  done
  for t in 0.2 0.1 0.05 0.03 0.02 0.01; do
    echo "$name adaptive $t $(measure "$scene" "adaptive$t" --spp "$cap" \
      --set render.noise_threshold="$t" --set render.aa_contrast=0)" >>"$out.txt"
  done
done

gnuplot <<GNUPLOT
set terminal pngcairo size 1000,480 font ",10" noenhanced
set output "$out.png"
set title "Frame time against PSNR (${width}x${height}, ${refSpp}-spp reference): fixed spp, edges and adaptive sampling"
set logscale x
set grid
set key bottom right
set xlabel "frame time, s"
set ylabel "PSNR, dB (displayed image)"
scenes = "$(for s in $scenes; do basename "$s" .json; done | tr '\n' ' ')"
plot for [s in scenes] "$out.txt" using (strcol(1) eq s && strcol(2) eq "fixed" ? \$4 / 1000 : NaN):6 \
       with linespoints lw 2 pt 7 title s." fixed spp", \
     for [s in scenes] "$out.txt" using (strcol(1) eq s && strcol(2) eq "adaptive" ? \$4 / 1000 : NaN):6 \
       with linespoints lw 2 pt 5 dt 2 title s." adaptive", \
     for [s in scenes] "$out.txt" using (strcol(1) eq s && strcol(2) eq "edges" ? \$4 / 1000 : NaN):6 \
       with linespoints lw 2 pt 9 dt 3 title s." edges (aa_contrast 0.01)"
GNUPLOT
echo "plot-adaptive: wrote $out.txt and $out.png" >&2
