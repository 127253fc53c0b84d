#!/usr/bin/env bash
# The sanitizer run: builds terramarch with AddressSanitizer and UndefinedBehaviorSanitizer
# (-DTERRAMARCH_SANITIZE=address,undefined, RelWithDebInfo) and runs the CPU tests, the
# CLI tests (which drive the instrumented terramarch through OSMesa, bad-input catalogue
# included) and the GL smoke tests (the flat plane's analytic hits and the white
# furnace, in an instrumented test process). UBSan stops at its first error
# (-fno-sanitize-recover); LeakSanitizer reports leaks, less those tests/lsan.supp lists
# (Mesa's and OpenImageIO's allocations kept for the process's life).
#   tools/sanitize.sh [BUILD_DIR]     (default: build-asan)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build-asan}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DTERRAMARCH_SANITIZE=address,undefined >/dev/null
cmake --build "$build" --parallel
export TERRAMARCH_CACHE_DIR="$build/test-cache"
rm -rf "$TERRAMARCH_CACHE_DIR"
export LSAN_OPTIONS="suppressions=$root/tests/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0"
ctest --test-dir "$build" --output-on-failure --parallel 2 --timeout 1800 -L 'cpu|cli'
ctest --test-dir "$build" --output-on-failure --timeout 1800 -R 'FlatPlane\.|WhiteFurnace\.'
