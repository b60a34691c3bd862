# atoll_add_plugin_tests(NAME <short name> [INCLUDES dir...] [LIBRARIES lib...] [DEPENDS target...])
# The in-tree plugin <NAME>'s own test executables, by Magnum's tiers:
# - atoll-<NAME>-tests: every tests/*GLTest.cpp beside the plugin's CMakeLists.txt, the GL test
#   main (one surfaceless EGL context per process), GoogleTest discovery under the label `gl`.
#   The plugin's library is a dependency; DEPENDS adds the other plugins its tests load (e.g. the
#   test plugin org.atoll.test.clear, which stands in for the sky so a plugin renders alone).
# - atoll-<NAME>-unit-tests: every other tests/*Test.cpp, with GoogleTest's own main, under the
#   label `unit`. It never opens EGL and links no GL or EGL library, so it runs where no GL
#   driver is (tools/check-gl-free-tests.sh checks the linking).
function(atoll_add_plugin_tests)
  cmake_parse_arguments(ARG "" "NAME" "INCLUDES;LIBRARIES;DEPENDS" ${ARGN})
  if(NOT ARG_NAME OR ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "atoll_add_plugin_tests in ${CMAKE_CURRENT_SOURCE_DIR}: NAME is required and "
                        "'${ARG_UNPARSED_ARGUMENTS}' is not one of NAME INCLUDES LIBRARIES DEPENDS")
  endif()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  set(target atoll-${ARG_NAME}-tests)
  file(GLOB gl_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*GLTest.cpp)
  file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*Test.cpp)
  list(FILTER unit_sources EXCLUDE REGEX "GLTest\\.cpp$")
  if(gl_sources)
    add_executable(${target} ${gl_sources} ${CMAKE_SOURCE_DIR}/tests/gl/main.cpp)
    target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/tests/gl ${CMAKE_CURRENT_SOURCE_DIR}
                               ${ARG_INCLUDES})
    target_link_libraries(${target} PRIVATE Atoll::core GTest::gtest ${ARG_LIBRARIES})
    target_compile_definitions(${target} PRIVATE
      ATOLL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ATOLL_BINARY_DIR="${CMAKE_BINARY_DIR}"
      ATOLL_PLUGIN_DIR="${ATOLL_PLUGIN_OUTPUT_DIR}" ATOLL_TEST_PLUGIN_DIR="${ATOLL_TEST_PLUGIN_DIR}")
    add_dependencies(${target} atoll_plugin_${ARG_NAME} ${ARG_DEPENDS})
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gl)
  endif()
  if(unit_sources)
    atoll_add_unit_tests(atoll-${ARG_NAME}-unit-tests ${unit_sources})
    target_include_directories(atoll-${ARG_NAME}-unit-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${ARG_INCLUDES})
    target_link_libraries(atoll-${ARG_NAME}-unit-tests PRIVATE ${ARG_LIBRARIES})
  endif()
endfunction()

# atoll_add_unit_tests(<target> source...): a GL-free test executable (label `unit`). The host
# library is linked as needed only (-Wl,--as-needed), so the windowing library it links for the
# viewer stays out unless a test calls it; tools/check-gl-free-tests.sh refuses any GL or EGL
# library in what the executable needs.
function(atoll_add_unit_tests target)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(${target} ${ARGN})
  target_link_libraries(${target} PRIVATE Atoll::core GTest::gtest_main)
  target_link_options(${target} PRIVATE -Wl,--as-needed)
  target_compile_definitions(${target} PRIVATE
    ATOLL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ATOLL_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()
