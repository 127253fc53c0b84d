cmake_minimum_required(VERSION 3.25)
project(terramarch VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TERRAMARCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TERRAMARCH_WERROR "Treat warnings as errors" OFF)
# Sanitizers for every target, e.g. -DTERRAMARCH_SANITIZE=address,undefined (GCC or
# Clang): cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
# -DTERRAMARCH_SANITIZE=address,undefined && ninja -C build-asan && ctest --test-dir
# build-asan -L 'cpu|cli' (LSAN_OPTIONS=suppressions=tests/lsan.supp: Mesa's and OIIO's leaks)
set(TERRAMARCH_SANITIZE "" CACHE STRING "Comma-separated -fsanitize= list, empty for none")
# libFuzzer targets for the parsers and loaders (clang; tests/fuzz/CMakeLists.txt). The
# library they call is instrumented for coverage too, or the fuzzer is blind inside it.
option(TERRAMARCH_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
if(TERRAMARCH_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(TERRAMARCH_SANITIZE)
  add_compile_options(-fsanitize=${TERRAMARCH_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${TERRAMARCH_SANITIZE})
endif()

find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(glm REQUIRED)
find_package(GDAL REQUIRED)  # DEMs: GeoTIFF, USGS DEM, SRTM, ESRI grids (terrain/dem.h)
# Debian 12's OpenImageIO CMake config references opencv4 and PyImath paths that are not
# installed; its pkg-config file is sound.
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
# OpenEXR directly only for its header limits (core/image_io.cpp); OIIO reads EXR through it.
pkg_check_modules(OPENEXR REQUIRED IMPORTED_TARGET OpenEXR)
find_package(nlohmann_json 3.10 REQUIRED)
pkg_check_modules(OSMESA_HDR REQUIRED IMPORTED_TARGET osmesa)
find_path(EGL_INCLUDE_DIR EGL/egl.h REQUIRED)
find_library(EGL_LIBRARY EGL REQUIRED)

# --- GL loader: glad2 generated at configure time from Debian's python3-glad.
# glad takes a caller-supplied getProcAddress, which is what lets one binary load
# GL from OSMesa (invisible to libepoxy) and from EGL alike.
include(cmake/glad.cmake)

set(TERRAMARCH_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(TERRAMARCH_WERROR)
  list(APPEND TERRAMARCH_WARNINGS -Werror)
endif()

# --- Core: no GL headers here, so it builds and tests without a context.
# Layers, lowest first; each includes only from its own and lower ones (checked by the
# test "Layers.IncludesPointDown"): core; scene; terrain, sky, sdf; gl (shader text
# only here, no GL headers); render. The fronts (cli, viewer, bench) sit on top.
add_library(terramarch_core STATIC
  src/core/atomic_file.cpp
  src/core/data_dir.cpp
  src/core/error.cpp
  src/core/input_file.cpp
  src/core/image_io.cpp
  src/core/mip_chain.cpp
  src/core/parallel.cpp
  src/core/hash.cpp
  src/core/progress.cpp
  src/core/memory.cpp
  src/core/tonemap.cpp
  src/scene/scene.cpp
  src/scene/scene_reader.cpp
  src/scene/shot_list.cpp
  src/scene/camera_path.cpp
  src/scene/scene_writer.cpp
  src/scene/json_reader.cpp
  src/terrain/dem.cpp
  src/terrain/heightfield.cpp
  src/terrain/masks.cpp
  src/terrain/sun_shadow.cpp
  src/terrain/scatter.cpp
  src/terrain/cone_map.cpp
  src/terrain/max_mip.cpp
  src/terrain/erosion.cpp
  src/terrain/reference.cpp
  src/sky/atmosphere.cpp
  src/sky/clouds.cpp
  src/sky/cubemap.cpp
  src/sky/dfg.cpp
  src/sky/sky_asset.cpp
  src/sky/specular_cache.cpp
  src/sdf/sdf_scene.cpp
  src/gl/shader_source.cpp
  src/render/features.cpp
  src/render/camera.cpp
  src/render/frame_setup.cpp
  src/render/accuracy.cpp
  src/render/adaptive.cpp
  src/render/render_stats.cpp
  src/render/terrain_asset.cpp
  src/render/prepare_scene.cpp
)
target_include_directories(terramarch_core PUBLIC src)
target_compile_options(terramarch_core PRIVATE ${TERRAMARCH_WARNINGS})
target_compile_definitions(terramarch_core PUBLIC GLM_FORCE_XYZW_ONLY GLM_ENABLE_EXPERIMENTAL
  TERRAMARCH_SHADER_DIR="${CMAKE_SOURCE_DIR}/shaders"
  TERRAMARCH_TEXTURE_DIR="${CMAKE_SOURCE_DIR}/textures"
  TERRAMARCH_VERSION="${PROJECT_VERSION}")
target_link_libraries(terramarch_core PUBLIC glm::glm GDAL::GDAL PkgConfig::OIIO PkgConfig::OPENEXR nlohmann_json::nlohmann_json Threads::Threads)

# --- GL-facing renderer library, linked by the CLI and the viewer.
add_library(terramarch_render STATIC
  src/gl/context.cpp
  src/gl/context_osmesa.cpp
  src/gl/context_egl.cpp
  src/gl/program.cpp
  src/gl/debug.cpp
  src/render/renderer.cpp
  src/render/reprojection.cpp
  src/render/session.cpp
)
target_include_directories(terramarch_render PRIVATE ${EGL_INCLUDE_DIR})
target_compile_options(terramarch_render PRIVATE ${TERRAMARCH_WARNINGS})
target_link_libraries(terramarch_render PUBLIC terramarch_core glad_gl PRIVATE ${EGL_LIBRARY} ${CMAKE_DL_LIBS})
# Only the header of OSMesa: the library itself is opened at run time, so the binary
# still starts (and uses EGL) on a Mesa without OSMesa (removed in 25.1).
target_include_directories(terramarch_render PRIVATE ${OSMESA_HDR_INCLUDE_DIRS})

add_executable(terramarch src/cli/main.cpp src/cli/commands.cpp)
target_compile_options(terramarch PRIVATE ${TERRAMARCH_WARNINGS})
target_link_libraries(terramarch PRIVATE terramarch_render)

add_executable(terramarch-terragen tools/terragen.cpp)
target_compile_options(terramarch-terragen PRIVATE ${TERRAMARCH_WARNINGS})
target_link_libraries(terramarch-terragen PRIVATE terramarch_core)

if(TERRAMARCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(TERRAMARCH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

add_executable(terramarch-bench bench/terrain_bench.cpp bench/profile.cpp bench/scaling.cpp)
target_compile_options(terramarch-bench PRIVATE ${TERRAMARCH_WARNINGS})
target_compile_definitions(terramarch-bench PRIVATE TERRAMARCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(terramarch-bench PRIVATE terramarch_render)

# --- The explorer: GLFW window + Dear ImGui (Debian's libimgui-dev ships the GLFW and
# OpenGL 3 backends in libimgui.a).
find_package(glfw3 REQUIRED)
find_library(IMGUI_LIBRARY imgui REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)  # libimgui.a leaves stb_truetype/stb_rect_pack to libstb
find_path(IMGUI_INCLUDE_DIR imgui.h PATH_SUFFIXES imgui REQUIRED)
# The viewer's window-free parts (camera controller, script interpreter, frame pacing), unit-tested
# in test_core; GLFW's header only, for its key codes.
add_library(terramarch_viewer_core STATIC src/viewer/camera_controller.cpp src/viewer/script.cpp
  src/viewer/pacing.cpp)
target_compile_options(terramarch_viewer_core PRIVATE ${TERRAMARCH_WARNINGS})
target_link_libraries(terramarch_viewer_core PUBLIC terramarch_core)

add_executable(terramarch-view src/viewer/main.cpp src/viewer/viewer.cpp)
target_compile_options(terramarch-view PRIVATE ${TERRAMARCH_WARNINGS})
target_compile_definitions(terramarch-view PRIVATE GLFW_INCLUDE_NONE)
target_include_directories(terramarch-view SYSTEM PRIVATE ${IMGUI_INCLUDE_DIR} ${IMGUI_INCLUDE_DIR}/backends)
target_link_libraries(terramarch-view PRIVATE terramarch_render terramarch_viewer_core ${IMGUI_LIBRARY} ${STB_LIBRARY} glfw ${CMAKE_DL_LIBS})

# --- Install in FHS places: binaries in bin, their data in share/terramarch (found there
# by core/data_dir.h, with no source tree), docs in share/doc/terramarch. And a .deb:
#   cmake --install build --prefix /tmp/tm      (tests/install_test.sh does this)
#   cd build && cpack -G DEB                    (dependencies from dpkg-shlibdeps)
include(GNUInstallDirs)
install(TARGETS terramarch terramarch-view terramarch-bench terramarch-terragen
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY shaders/ DESTINATION ${CMAKE_INSTALL_DATADIR}/terramarch/shaders)
install(DIRECTORY textures/ DESTINATION ${CMAKE_INSTALL_DATADIR}/terramarch/textures)
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/terramarch/scenes)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
# Bash completion, found by bash-completion under the command's name.
install(FILES tools/completion/terramarch.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME terramarch)
foreach(alias terramarch-view terramarch-bench)
  install(FILES tools/completion/terramarch.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
          RENAME ${alias})
endforeach()
# Man pages from each binary's --help and --version (Debian's help2man), gzipped as
# Debian wants them, where help2man is installed.
find_program(HELP2MAN help2man)
if(HELP2MAN)
  foreach(bin terramarch terramarch-view terramarch-bench terramarch-terragen)
    add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/man/${bin}.1.gz
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/man
      COMMAND ${HELP2MAN} --no-info --no-discard-stderr --name "part of terramarch, heightmap landscapes by cone stepping"
              --output ${CMAKE_BINARY_DIR}/man/${bin}.1 $<TARGET_FILE:${bin}>
      COMMAND gzip -9nf ${CMAKE_BINARY_DIR}/man/${bin}.1
      DEPENDS ${bin} VERBATIM)
    list(APPEND TERRAMARCH_MAN_PAGES ${CMAKE_BINARY_DIR}/man/${bin}.1.gz)
  endforeach()
  add_custom_target(man ALL DEPENDS ${TERRAMARCH_MAN_PAGES})
  install(FILES ${TERRAMARCH_MAN_PAGES} DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
endif()

set(CPACK_PACKAGE_NAME terramarch)
set(CPACK_PACKAGE_VENDOR "terramarch")
set(CPACK_PACKAGE_CONTACT "terramarch maintainers <terramarch@example.org>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "heightmap landscapes by cone stepping, rendered with OpenGL 4.5")
set(CPACK_DEBIAN_PACKAGE_SECTION graphics)
set(CPACK_DEBIAN_PACKAGE_DESCRIPTION "terramarch renders heightmap terrain exactly, by cone stepping or a
max-mip traversal, with SDF objects, image-based lighting, fog, shadows
and AO, headless through OSMesa or EGL (llvmpipe is enough), in
batches sharded over a cluster.")
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Opened at run time, so dpkg-shlibdeps cannot see them: OSMesa, and Mesa's drivers
# (llvmpipe) behind EGL and OSMesa.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libosmesa6, libgl1-mesa-dri")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
