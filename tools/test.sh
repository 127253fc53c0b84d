#!/usr/bin/env bash
# Builds terramarch (Release) and runs the whole test suite with CTest.
#   tools/test.sh [BUILD_DIR]     (default: build)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --parallel
# A private cone-map cache, so the suite never depends on what an earlier run left.
export TERRAMARCH_CACHE_DIR="$build/test-cache"
rm -rf "$TERRAMARCH_CACHE_DIR"
ctest --test-dir "$build" --output-on-failure --parallel 2 --timeout 600
