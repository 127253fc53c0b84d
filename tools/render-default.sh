#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine and renders the default scene:
# installs the dependencies, builds, renders scenes/default.json to out/default.png.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/tools/install-deps.sh"
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" --parallel
mkdir -p "$root/out"
"$root/build/terramarch" render "$root/scenes/default.json" -o "$root/out/default.png" --stats "$root/out/default.stats.json"
