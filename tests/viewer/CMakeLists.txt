# The viewer in a real window under Xvfb: golden screenshot, save round trip, hot reloads, entities.
if(NOT TARGET atoll-viewer)
  return() # no Dear ImGui: apps/atoll-viewer said why
endif()

# Two builds of one test plugin, so a test can swap the second in under a running viewer.
foreach(version 1 2)
  set(target test_plugin_viewer_reload_v${version})
  add_library(${target} MODULE reload_plugin/reload_plugin.c)
  target_link_libraries(${target} PRIVATE Atoll::sdk atoll_glad_plugin)
  target_compile_definitions(${target} PRIVATE RELOAD_VERSION=${version})
  target_compile_options(${target} PRIVATE -Werror)
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME org.atoll.test.reload
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test-plugins/viewer-reload/v${version}
    C_VISIBILITY_PRESET hidden)
  target_link_options(${target} PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
endforeach()

# Keys and clicks reach the viewer as X events on its window (x_input.hpp), as a user's do.
find_package(X11 REQUIRED)
add_executable(atoll-viewer-tests ViewerGLTest.cpp x_input.cpp)
target_link_libraries(atoll-viewer-tests PRIVATE Atoll::core GTest::gtest_main X11::X11)
target_include_directories(atoll-viewer-tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/gl) # golden.hpp
target_compile_definitions(atoll-viewer-tests PRIVATE
  ATOLL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ATOLL_BINARY_DIR="${CMAKE_BINARY_DIR}"
  ATOLL_VIEWER="$<TARGET_FILE:atoll-viewer>"
  ATOLL_CLI="$<TARGET_FILE:atoll>"
  RELOAD_V1="$<TARGET_FILE:test_plugin_viewer_reload_v1>"
  RELOAD_V2="$<TARGET_FILE:test_plugin_viewer_reload_v2>")
add_dependencies(atoll-viewer-tests atoll-viewer atoll atoll_plugin_sky atoll_plugin_lighting atoll_plugin_primitives atoll_plugin_models atoll_plugin_water
  atoll_plugin_terrain atoll_plugin_tessellation atoll_plugin_dof atoll_plugin_tonemap
  test_plugin_viewer_reload_v1 test_plugin_viewer_reload_v2)

# Every viewer the tests start inherits the Xvfb display of the test binary.
if(XVFB_RUN)
  add_test(NAME ViewerGLTest COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:atoll-viewer-tests>)
else()
  add_test(NAME ViewerGLTest COMMAND atoll-viewer-tests)
endif()
# Alone: its keys and clicks go through a real X server to a viewer rendering on the same
# cores, and a press timed against frames is only as steady as the machine is idle.
set_tests_properties(ViewerGLTest PROPERTIES LABELS window TIMEOUT 300 RUN_SERIAL TRUE)

# Command-line mistakes are refused before any window opens: exit 2, naming the argument.
add_test(NAME ViewerUsageBadNumber COMMAND atoll-viewer scene.json --frames x)
set_tests_properties(ViewerUsageBadNumber PROPERTIES PASS_REGULAR_EXPRESSION "--frames = x")
add_test(NAME ViewerUsageUnknownOption COMMAND atoll-viewer scene.json --framez 2)
set_tests_properties(ViewerUsageUnknownOption PROPERTIES PASS_REGULAR_EXPRESSION "--framez")
add_test(NAME ViewerVersion COMMAND atoll-viewer --version)
set_tests_properties(ViewerVersion PROPERTIES PASS_REGULAR_EXPRESSION "atoll-viewer [0-9.]+ \\(plugin ABI [0-9]+\\.\\.[0-9]+\\)")
