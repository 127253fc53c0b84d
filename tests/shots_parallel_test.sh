#!/usr/bin/env bash
# A shot list sharded over GNU parallel: two shards at once must write exactly the
# images of one unsharded run, byte for byte, and a rerun skips the complete shots (the
# Slurm job array is tests/shots_slurm_test.sh).
# Skips (exit 77) when GNU parallel is absent.
#   tests/shots_parallel_test.sh TERRAMARCH_BINARY SOURCE_DIR
set -euo pipefail
bin=$1 src=$2
if ! command -v parallel >/dev/null; then
  echo "SKIP: GNU parallel is not installed (Debian: parallel); sharding is not checked"
  exit 77
fi
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
source "$(dirname "$0")/shots_lib.sh"
write_shot_list "$dir/shots.json" "$src"
cd "$dir"
"$bin" render --shots shots.json -q
parallel --will-cite -j 2 "$bin" render --shots shots.json --shard {}/2 -o "sharded/{index:02d}_{shot}.png" -q ::: 0 1
expect_same_images whole sharded "the shards over GNU parallel"
# A rerun renders nothing: every shot is complete.
before=$(stat -c %Y sharded/*.png | md5sum)
out=$(parallel --will-cite -j 2 "$bin" render --shots shots.json --shard {}/2 -o "sharded/{index:02d}_{shot}.png" ::: 0 1)
[[ $(grep -c "complete, skipped" <<<"$out") -eq 5 ]] || { echo "FAIL: rerun did not skip all 5: $out"; exit 1; }
[[ $(stat -c %Y sharded/*.png | md5sum) == "$before" ]] || { echo "FAIL: a rerun rewrote an image"; exit 1; }
echo "PASS: 2 shards over GNU parallel equal the whole run byte for byte; a rerun skips all"
