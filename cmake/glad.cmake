# Generates a GL 4.5 core loader with glad2 (Debian package python3-glad).
find_program(GLAD_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT GLAD_PYTHON)
  find_program(GLAD_PYTHON NAMES python3 REQUIRED)
endif()
set(GLAD_OUT ${CMAKE_BINARY_DIR}/glad)
set(GLAD_EXTENSIONS GL_ARB_texture_filter_anisotropic,GL_EXT_texture_filter_anisotropic,GL_KHR_debug)
if(NOT EXISTS ${GLAD_OUT}/src/gl.c)
  execute_process(
    COMMAND ${GLAD_PYTHON} -m glad --quiet --reproducible --api gl:core=4.5
            --extensions ${GLAD_EXTENSIONS} --out-path ${GLAD_OUT} c
    RESULT_VARIABLE GLAD_RESULT OUTPUT_VARIABLE GLAD_LOG ERROR_VARIABLE GLAD_LOG)
  if(NOT GLAD_RESULT EQUAL 0 OR NOT EXISTS ${GLAD_OUT}/src/gl.c)
    message(FATAL_ERROR "glad generation failed (is python3-glad installed? run tools/install-deps.sh):\n${GLAD_LOG}")
  endif()
endif()
add_library(glad_gl STATIC ${GLAD_OUT}/src/gl.c)
target_include_directories(glad_gl SYSTEM PUBLIC ${GLAD_OUT}/include)
set_target_properties(glad_gl PROPERTIES POSITION_INDEPENDENT_CODE ON)
