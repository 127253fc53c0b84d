#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) and runs each for SECONDS
# (default 30) on a copy of its committed corpus (tests/fuzz/corpus): any crash, leak,
# sanitizer report or hang fails. Skips (exit 77) without clang and libFuzzer.
#   tests/fuzz_smoke.sh SOURCE_DIR BUILD_DIR [SECONDS]
# For a long run: tests/fuzz_smoke.sh . build 600
set -euo pipefail
src=$1 build=$2 seconds=${3:-30}
cxx=$(command -v clang++ || command -v clang++-14 || true)
cc=$(command -v clang || command -v clang-14 || true)
if [[ -z $cxx || -z $cc ]]; then
  echo "SKIP: clang is not installed (Debian: clang libfuzzer-14-dev); the fuzzers are not run"
  exit 77
fi
if ! echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' |
  "$cxx" -x c++ -fsanitize=fuzzer -o /dev/null - 2>/dev/null; then
  echo "SKIP: clang cannot link -fsanitize=fuzzer (Debian: libfuzzer-14-dev); the fuzzers are not run"
  exit 77
fi
fuzz="$build/fuzz"
cmake -S "$src" -B "$fuzz" -G Ninja -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTERRAMARCH_FUZZ=ON -DTERRAMARCH_SANITIZE=address,undefined \
  -DTERRAMARCH_BUILD_TESTS=OFF >/dev/null
ninja -C "$fuzz" fuzz_scene fuzz_image >/dev/null
export ASAN_OPTIONS=detect_leaks=1 LSAN_OPTIONS="suppressions=$src/tests/lsan.supp"
export TERRAMARCH_CACHE_DIR="$fuzz/cache"
for target in scene image; do
  corpus=$(mktemp -d)
  cp "$src/tests/fuzz/corpus/$target/"* "$corpus/"
  log="$fuzz/fuzz_$target.log"
  if ! "$fuzz/tests/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=60 -rss_limit_mb=4096 \
    -artifact_prefix="$fuzz/crash-$target-" "$corpus" >"$log" 2>&1; then
    echo "FAIL: fuzz_$target found a problem; the input is in $fuzz/crash-$target-*; log: $log"
    tail -30 "$log"
    exit 1
  fi
  echo "fuzz_$target: $(grep -o 'Done [0-9]* runs in [0-9]* second(s)' "$log" | tail -1), 0 crashes"
  rm -rf "$corpus"
done
echo "PASS: the fuzzers ran ${seconds} s each with no crash, leak, sanitizer report or hang"
