# glad is generated at configure time by Debian's python3-glad, offline and reproducibly.
# Two static libraries come out of the same sources: `atoll_glad` for the host, and
# `atoll_glad_plugin` with hidden symbols, so every plugin carries a private GL loader that
# cannot bind to the host's copy.
find_program(GLAD_EXECUTABLE glad REQUIRED)
set(ATOLL_GLAD_DIR ${CMAKE_BINARY_DIR}/glad)
if(NOT EXISTS ${ATOLL_GLAD_DIR}/src/gl.c)
  execute_process(
    COMMAND ${GLAD_EXECUTABLE} --api gl:core=4.5,egl=1.5 --reproducible --quiet
            --out-path ${ATOLL_GLAD_DIR} c
    RESULT_VARIABLE glad_result OUTPUT_QUIET ERROR_VARIABLE glad_error)
  if(NOT glad_result EQUAL 0)
    message(FATAL_ERROR "glad generation failed (${glad_result}): ${glad_error}")
  endif()
endif()

add_library(atoll_glad STATIC ${ATOLL_GLAD_DIR}/src/gl.c ${ATOLL_GLAD_DIR}/src/egl.c)
target_include_directories(atoll_glad SYSTEM PUBLIC $<BUILD_INTERFACE:${ATOLL_GLAD_DIR}/include>)
target_compile_options(atoll_glad PRIVATE -w)

add_library(atoll_glad_plugin STATIC ${ATOLL_GLAD_DIR}/src/gl.c)
target_include_directories(atoll_glad_plugin SYSTEM PUBLIC $<BUILD_INTERFACE:${ATOLL_GLAD_DIR}/include>)
target_compile_options(atoll_glad_plugin PRIVATE -w)
set_target_properties(atoll_glad_plugin PROPERTIES C_VISIBILITY_PRESET hidden)
