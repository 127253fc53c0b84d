#!/usr/bin/env bash
# Sets everything up on a fresh Debian 12 machine and renders the default scene:
# installs the dependencies, builds, renders scenes/default.json to out/default.png.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/tools/install-deps.sh"
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$root/build" --parallel
mkdir -p "$root/out"
# Transparent huge pages for malloc's large blocks (glibc 2.35 on; older ones ignore the
# tunable): a sixth of the page faults and about 0.2-0.45 s less a render here
# (docs/batch.md).
export GLIBC_TUNABLES="${GLIBC_TUNABLES:+$GLIBC_TUNABLES:}glibc.malloc.hugetlb=1"
"$root/build/terramarch" render "$root/scenes/default.json" -o "$root/out/default.png" --stats "$root/out/default.stats.json"
