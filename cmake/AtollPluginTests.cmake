# atoll_add_plugin_tests(NAME <short name> [INCLUDES dir...] [LIBRARIES lib...] [DEPENDS target...])
# The in-tree plugin <NAME>'s own test executable, atoll-<NAME>-tests: every tests/*.cpp beside
# the plugin's CMakeLists.txt, the GL test main (one surfaceless EGL context per process), and
# GoogleTest discovery under the label `gl`. The plugin's library is a dependency; DEPENDS adds
# the other plugins its tests load (e.g. the test plugin org.atoll.test.clear, which stands in
# for the sky so a plugin renders alone).
function(atoll_add_plugin_tests)
  cmake_parse_arguments(ARG "" "NAME" "INCLUDES;LIBRARIES;DEPENDS" ${ARGN})
  if(NOT ARG_NAME OR ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "atoll_add_plugin_tests in ${CMAKE_CURRENT_SOURCE_DIR}: NAME is required and "
                        "'${ARG_UNPARSED_ARGUMENTS}' is not one of NAME INCLUDES LIBRARIES DEPENDS")
  endif()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  set(target atoll-${ARG_NAME}-tests)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  add_executable(${target} ${sources} ${CMAKE_SOURCE_DIR}/tests/gl/main.cpp)
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/tests/gl ${CMAKE_CURRENT_SOURCE_DIR}
                             ${ARG_INCLUDES})
  target_link_libraries(${target} PRIVATE Atoll::core GTest::gtest ${ARG_LIBRARIES})
  target_compile_definitions(${target} PRIVATE
    ATOLL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ATOLL_BINARY_DIR="${CMAKE_BINARY_DIR}"
    ATOLL_PLUGIN_DIR="${ATOLL_PLUGIN_OUTPUT_DIR}" ATOLL_TEST_PLUGIN_DIR="${ATOLL_TEST_PLUGIN_DIR}")
  add_dependencies(${target} atoll_plugin_${ARG_NAME} ${ARG_DEPENDS})
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gl)
endfunction()
