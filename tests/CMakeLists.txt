find_package(GTest REQUIRED)
include(GoogleTest)

set(TEST_DEFS
  TERRAMARCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  TERRAMARCH_BINARY="$<TARGET_FILE:terramarch>"
  TERRAMARCH_SHARED_ASSETS="${CMAKE_SOURCE_DIR}/../shared/assets")

# CPU only: no GL context needed.
add_executable(test_core
  test_scene.cpp test_image_io.cpp test_dem.cpp test_reference.cpp test_cone_map.cpp test_shader_source.cpp test_sky.cpp
  test_camera_controller.cpp test_sdf.cpp test_structure.cpp test_viewer_script.cpp test_shot_list.cpp test_camera_path.cpp
  test_adaptive.cpp test_sun_shadow.cpp test_scatter.cpp test_pacing.cpp test_erosion.cpp)
target_link_libraries(test_core PRIVATE terramarch_core terramarch_viewer_core GTest::gtest_main)
target_compile_definitions(test_core PRIVATE ${TEST_DEFS})
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST PROPERTIES LABELS cpu)

# Needs a headless GL context (OSMesa, and EGL where tested).
add_executable(test_gl test_gpu_known_answers.cpp test_gpu_vs_reference.cpp test_reference_images.cpp
  test_render_checks.cpp test_landscape.cpp test_adaptive_sampling.cpp test_reprojection.cpp)
target_link_libraries(test_gl PRIVATE terramarch_render GTest::gtest_main)
target_compile_definitions(test_gl PRIVATE ${TEST_DEFS})
gtest_discover_tests(test_gl DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST PROPERTIES LABELS gl TIMEOUT 300)

# The stress suite (tests/stress/): the march and the scene at the ends of every range,
# against the exact references; the bad-input catalogue; the soak runs.
add_executable(test_stress stress/test_march_stress.cpp stress/test_scene_stress.cpp)
target_include_directories(test_stress PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_stress PRIVATE terramarch_render GTest::gtest_main)
target_compile_definitions(test_stress PRIVATE ${TEST_DEFS})
gtest_discover_tests(test_stress DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST PROPERTIES LABELS stress TIMEOUT 600)
add_executable(test_bad_input stress/test_bad_input.cpp)
target_include_directories(test_bad_input PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(test_bad_input PRIVATE terramarch_core GTest::gtest_main)
target_compile_definitions(test_bad_input PRIVATE ${TEST_DEFS})
add_dependencies(test_bad_input terramarch)
gtest_discover_tests(test_bad_input DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST PROPERTIES LABELS cli TIMEOUT 600)

# The soak: the viewer's 10,000 scripted frames with 200 swaps, then 100 shots in one
# process; resident memory must stay flat (skips without xvfb-run).
add_test(NAME Soak.ViewerAndShotListMemoryStaysFlat
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/stress/soak_test.sh ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR})
set_tests_properties(Soak.ViewerAndShotListMemoryStaysFlat PROPERTIES SKIP_RETURN_CODE 77
  LABELS stress TIMEOUT 900)

# The command line as a user drives it: exit codes, messages, no partial output.
add_executable(test_cli test_cli.cpp)
target_link_libraries(test_cli PRIVATE terramarch_core GTest::gtest_main)
target_compile_definitions(test_cli PRIVATE ${TEST_DEFS}
  TERRAMARCH_TERRAGEN="$<TARGET_FILE:terramarch-terragen>")
add_dependencies(test_cli terramarch terramarch-terragen)
gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST PROPERTIES LABELS cli TIMEOUT 300)

# The explorer in a real window under Xvfb (xvfb-run from tools/install-deps.sh).
add_executable(test_viewer test_viewer.cpp)
target_link_libraries(test_viewer PRIVATE terramarch_core GTest::gtest_main)
target_compile_definitions(test_viewer PRIVATE ${TEST_DEFS} TERRAMARCH_VIEWER="$<TARGET_FILE:terramarch-view>")
add_dependencies(test_viewer terramarch-view terramarch)
gtest_discover_tests(test_viewer DISCOVERY_TIMEOUT 60 DISCOVERY_MODE PRE_TEST PROPERTIES LABELS viewer TIMEOUT 300)

# The bench's CSV, Pareto front and gnuplot plot, end to end (skips without gnuplot).
add_test(NAME Bench.PlotIsProduced
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_plot_test.sh $<TARGET_FILE:terramarch-bench> ${CMAKE_SOURCE_DIR})
set_tests_properties(Bench.PlotIsProduced PROPERTIES SKIP_RETURN_CODE 77 LABELS bench TIMEOUT 300)

# The bench's profile: one row per feature the scene uses, bad scenes refused.
add_test(NAME Bench.ProfileListsEachFeature
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bench_profile_test.sh $<TARGET_FILE:terramarch-bench> ${CMAKE_SOURCE_DIR})
set_tests_properties(Bench.ProfileListsEachFeature PROPERTIES LABELS bench TIMEOUT 300)

# A shot list sharded over GNU parallel equals the unsharded run (skips without parallel).
add_test(NAME Shots.ShardedOverGnuParallelEqualsOneRun
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shots_parallel_test.sh $<TARGET_FILE:terramarch> ${CMAKE_SOURCE_DIR})
set_tests_properties(Shots.ShardedOverGnuParallelEqualsOneRun PROPERTIES SKIP_RETURN_CODE 77 LABELS cli TIMEOUT 300)

# A shot list as a job array on a private single-node Slurm that the script starts
# (skips without slurm-wlm and munge, or without root).
add_test(NAME Shots.ASlurmJobArrayEqualsOneRun
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shots_slurm_test.sh $<TARGET_FILE:terramarch> ${CMAKE_SOURCE_DIR})
set_tests_properties(Shots.ASlurmJobArrayEqualsOneRun PROPERTIES SKIP_RETURN_CODE 77 LABELS cli TIMEOUT 300)

# Bash completion against the binary it completes.
add_test(NAME Completion.CommandsOptionsAndMethodsComplete
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/completion_test.sh $<TARGET_FILE:terramarch> ${CMAKE_SOURCE_DIR})
set_tests_properties(Completion.CommandsOptionsAndMethodsComplete PROPERTIES LABELS cli TIMEOUT 60)

# cmake --install into a temporary prefix; the installed binary renders from it.
add_test(NAME Install.RendersFromThePrefix
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${CMAKE_BINARY_DIR})
set_tests_properties(Install.RendersFromThePrefix PROPERTIES LABELS cli TIMEOUT 300)

# A camera path rendered as frames and made into a video (skips without ffmpeg).
add_test(NAME Video.CameraPathFramesMakeAnMp4
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/video_test.sh $<TARGET_FILE:terramarch> ${CMAKE_SOURCE_DIR})
set_tests_properties(Video.CameraPathFramesMakeAnMp4 PROPERTIES SKIP_RETURN_CODE 77 LABELS cli TIMEOUT 300)

# libFuzzer smoke runs of the scene parser and the image loaders (skips without clang).
add_test(NAME Fuzz.SmokeRunsFindNothing
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_smoke.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} 30)
set_tests_properties(Fuzz.SmokeRunsFindNothing PROPERTIES SKIP_RETURN_CODE 77 LABELS fuzz TIMEOUT 900)
