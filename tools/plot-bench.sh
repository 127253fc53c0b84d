#!/usr/bin/env bash
# Plots terramarch-bench's summary CSV: GPU time against error, one curve per method
# over its budgets, on log axes, with the Pareto front of time, holes and depth error
# circled. Two panels: the worst depth error (texels) and holes per megapixel. Errors
# of exactly 0 cannot sit on a log axis: they are drawn on the axis's floor, labelled.
#   tools/plot-bench.sh out/bench-summary.csv out/bench.png
# Needs gnuplot (Debian: gnuplot-nox).
set -euo pipefail
csv=$1 png=$2
command -v gnuplot >/dev/null || { echo "plot-bench: gnuplot is not installed (apt-get install gnuplot-nox)" >&2; exit 3; }
[[ -f $csv ]] || { echo "plot-bench: $csv: no such file" >&2; exit 2; }
tmp="$png.tmp$$.png"
trap 'rm -f "$tmp"' EXIT
gnuplot <<GNUPLOT
set terminal pngcairo size 1200,520 font ",10" noenhanced
set output "$tmp"
set datafile separator ","
set key autotitle columnhead
set multiplot layout 1,2 title "terramarch-bench: GPU time against error (all shots; circles: Pareto front)"
set logscale xy
set format y "%g"
set grid
set xlabel "time over all shots, ms (median of reps, summed)"
errFloor = 1e-5
holeFloor = 0.1
methods = "cone maxmip relaxed relaxed_binary pom linear"
set ylabel "worst depth error, texels (0 drawn at 1e-5)"
plot for [m in methods] "$csv" using 3:(strcol(1) eq m ? (\$6 > errFloor ? \$6 : errFloor) : NaN) \
       with linespoints lw 2 pt 7 title m, \
     "$csv" using 3:(\$9 > 0 ? (\$6 > errFloor ? \$6 : errFloor) : NaN) with points pt 6 ps 3 lc rgb "black" title "Pareto front"
set ylabel "holes per megapixel (0 drawn at 0.1)"
plot for [m in methods] "$csv" using 3:(strcol(1) eq m ? (\$4 > holeFloor ? \$4 : holeFloor) : NaN) \
       with linespoints lw 2 pt 7 title m, \
     "$csv" using 3:(\$9 > 0 ? (\$4 > holeFloor ? \$4 : holeFloor) : NaN) with points pt 6 ps 3 lc rgb "black" title "Pareto front"
unset multiplot
GNUPLOT
mv "$tmp" "$png"
trap - EXIT
echo "plot-bench: wrote $png"
