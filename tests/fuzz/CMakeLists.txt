# libFuzzer targets (clang only): cmake -S . -B build-fuzz -G Ninja
#   -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DTERRAMARCH_FUZZ=ON
#   -DTERRAMARCH_SANITIZE=address,undefined && ninja -C build-fuzz fuzz_scene fuzz_image
# then build-fuzz/tests/fuzz/fuzz_scene -max_total_time=600 CORPUS_COPY/ (tests/fuzz_smoke.sh).
foreach(target fuzz_scene fuzz_image)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${target} PRIVATE terramarch_core)
endforeach()
