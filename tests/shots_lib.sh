# Shared by the shot-list sharding tests (shots_parallel_test.sh, shots_slurm_test.sh):
# one small shot list, and the check that a sharded run wrote exactly the whole run's
# images. Source it; set -euo pipefail is the caller's.

# write_shot_list FILE SOURCE_DIR: five 48x27 shots of the default scene, written to
# whole/{index:02d}_{shot}.png unless -o says otherwise.
write_shot_list() {
  cat >"$1" <<JSON
{
  "scene": "$2/scenes/default.json",
  "output": "whole/{index:02d}_{shot}.png",
  "set": ["render.width=48", "render.height=27", "render.spp=1"],
  "shots": [
    {"name": "north", "set": ["camera.position=[0,900,1800]"]},
    {"name": "east", "set": ["camera.position=[1800,900,0]"]},
    {"name": "south", "set": ["camera.position=[0,900,-1800]"]},
    {"name": "west", "set": ["camera.position=[-1800,900,0]"]},
    {"name": "above", "set": ["camera.position=[10,3000,10]"]}
  ]
}
JSON
}

# expect_same_images WHOLE_DIR SHARDED_DIR LABEL: the same five file names, byte for
# byte the same images, and each with its stats.
expect_same_images() {
  local whole sharded f
  whole=$(cd "$1" && ls *.png | sort) sharded=$(cd "$2" && ls *.png | sort)
  [[ "$whole" == "$sharded" ]] || { echo "FAIL: $3 wrote $sharded, the whole run $whole"; exit 1; }
  [[ $(echo "$whole" | wc -l) -eq 5 ]] || { echo "FAIL: expected 5 images, got: $whole"; exit 1; }
  for f in $whole; do
    cmp -s "$1/$f" "$2/$f" || { echo "FAIL: $f differs between $3 and the whole run"; exit 1; }
    [[ -s "$2/${f%.png}.json" ]] || { echo "FAIL: no stats for $f from $3"; exit 1; }
  done
}
