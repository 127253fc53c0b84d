#!/usr/bin/env bash
# terramarch-bench --profile end to end: a scene with objects, AO and material textures
# gets a row for each, with a positive cost for the objects (they are most of its frame);
# --uber compares the specialized program with the uber one; a bad scene exits 2 with one
# line and prints no table.
#   tests/bench_profile_test.sh BENCH_BINARY SOURCE_DIR
set -euo pipefail
bench=$1 src=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
# 192x108 and the median of 3: at 96x54 and one round, a loaded machine (CI runs two
# tests at once) measured the objects at -0.7 ms of a 5 ms frame.
"$bench" --profile "$src/scenes/showcase/csg.json" --width 192 --height 108 --reps 3 >"$dir/out.md"
for row in "SDF objects" "ambient occlusion" "material textures" "all of the above"; do
  grep -q "^| $row" "$dir/out.md" || { echo "FAIL: no '$row' row"; cat "$dir/out.md"; exit 1; }
done
grep -q "^| water" "$dir/out.md" && { echo "FAIL: a water row for a scene without water"; exit 1; }
awk -F'|' '/^\| SDF objects/ { cost = $4 + 0 } END { exit !(cost > 0) }' "$dir/out.md" ||
  { echo "FAIL: the objects cost nothing"; cat "$dir/out.md"; exit 1; }
# --uber: the scene's row says the uber program drew the same image (within 1/255) at a
# positive time, and the savings table names water, which the scene does not use.
"$bench" --uber "$src/scenes/showcase/classic.json" --width 64 --height 36 --reps 1 >"$dir/uber.md"
awk -F'|' '/^\| .*classic.json/ { found = 1; ok = ($4 + 0 > 0) && ($5 + 0 > 0) && ($7 + 0 <= 1) }
  END { exit !(found && ok) }' "$dir/uber.md" ||
  { echo "FAIL: no sound row for the uber program"; cat "$dir/uber.md"; exit 1; }
grep -q "^| water" "$dir/uber.md" || { echo "FAIL: no saving for water"; cat "$dir/uber.md"; exit 1; }
set +e
"$bench" --profile "$dir/missing.json" >"$dir/bad.out" 2>"$dir/bad.err"
status=$?
set -e
[[ $status -eq 2 ]] || { echo "FAIL: a missing scene exited $status"; exit 1; }
[[ ! -s "$dir/bad.out" ]] || { echo "FAIL: a missing scene printed a table"; exit 1; }
[[ $(grep -c "" "$dir/bad.err") -eq 1 ]] && grep -q "missing.json" "$dir/bad.err" ||
  { echo "FAIL: the error is not one line naming the file"; cat "$dir/bad.err"; exit 1; }
echo "PASS: the profile lists each feature the scene uses, --uber its row, and a bad scene is refused"
