#!/usr/bin/env bash
# The bench's run-time-against-error pipeline end to end: a quick bench writes its CSVs,
# tools/plot-bench.sh draws the PNG. Skips (exit 77) when gnuplot is absent.
#   tests/bench_plot_test.sh BENCH_BINARY SOURCE_DIR
set -euo pipefail
bench=$1 src=$2
if ! command -v gnuplot >/dev/null; then
  echo "SKIP: gnuplot is not installed (Debian: gnuplot-nox); the bench plot is not checked"
  exit 77
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$bench" --quick --width 64 --height 36 --reps 1 --csv "$dir/bench.csv" >"$dir/log.md"
for m in cone maxmip relaxed relaxed_binary pom linear; do
  grep -q "^$m," "$dir/bench-summary.csv" || { echo "FAIL: no $m row in the summary"; exit 1; }
done
[[ $(grep -c "" "$dir/bench.csv") -eq 7 ]] || { echo "FAIL: expected a header and 6 rows"; exit 1; }
awk -F, 'NR > 1 && $9 == 1 { front = 1 } END { exit !front }' "$dir/bench-summary.csv" ||
  { echo "FAIL: no configuration on the Pareto front"; exit 1; }
"$src/tools/plot-bench.sh" "$dir/bench-summary.csv" "$dir/plot.png"
head -c 8 "$dir/plot.png" | od -An -c | grep -q "P   N   G" || { echo "FAIL: not a PNG"; exit 1; }
[[ $(stat -c %s "$dir/plot.png") -gt 10000 ]] || { echo "FAIL: the plot is suspiciously small"; exit 1; }
echo "PASS: bench CSV, summary with a Pareto front, and the plot"
