find_package(GTest REQUIRED)
include(GoogleTest)

# Tiers (Magnum's naming): *Test needs no GL (label `unit`, never opens EGL, links no GL or EGL
# library: cmake/AtollPluginTests.cmake), *GLTest needs a headless EGL context (label `gl`).
file(GLOB ATOLL_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
atoll_add_unit_tests(atoll-unit-tests ${ATOLL_UNIT_TEST_SOURCES})
target_include_directories(atoll-unit-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/gl) # golden.hpp
target_compile_definitions(atoll-unit-tests PRIVATE ATOLL_SHADER_SOURCE_DIR="${CMAKE_SOURCE_DIR}/shaders")

# plugin.h compiled as C99 and as C++ with -Werror: a build failure is the test.
add_library(atoll_abi_header_check OBJECT abi/header_c.c abi/header_cxx.cpp)
target_link_libraries(atoll_abi_header_check PRIVATE Atoll::sdk)
target_compile_options(atoll_abi_header_check PRIVATE -Werror -Wpedantic
  $<$<COMPILE_LANGUAGE:C>:-std=c99>)

# The usage snippet of atoll/lighting.hpp's top comment, compiled as written there: a build
# failure is the test.
file(READ ${CMAKE_SOURCE_DIR}/sdk/include/atoll/lighting.hpp lighting_header)
string(REGEX MATCH "then each frame[^\n]*\n((//     [^\n]*\n)+)" _ "${lighting_header}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "atoll/lighting.hpp: its top comment lost the per-frame usage snippet the tests compile")
endif()
string(REGEX REPLACE "(^|\n)//     " "\\1" lighting_snippet "${CMAKE_MATCH_1}")
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/lighting_snippet.cpp CONTENT [[
#include <glad/gl.h>
#include "atoll/lighting.hpp"
namespace {
GLuint build(const std::string &) { return 0; }
} // namespace
void lighting_snippet(const atl::PassContext &ctx, atl::lighting::Variants &variants, atl::lighting::Bindings &bindings) {
@lighting_snippet@}
]] @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/sdk/include/atoll/lighting.hpp)
add_library(atoll_doc_snippets OBJECT ${CMAKE_CURRENT_BINARY_DIR}/lighting_snippet.cpp)
target_link_libraries(atoll_doc_snippets PRIVATE Atoll::sdk atoll_glad_plugin)
target_compile_options(atoll_doc_snippets PRIVATE -Werror)

# A plugin sees only the SDK: the check passes on the tree and refuses a fixture plugin that
# includes the host and another plugin (naming both lines).
add_test(NAME PluginIncludeCheck COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/cmake/CheckPluginIncludes.cmake)
add_test(NAME PluginIncludeCheckRefusesTheHost
         COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/data/include_check -P ${CMAKE_SOURCE_DIR}/cmake/CheckPluginIncludes.cmake)
set_tests_properties(PluginIncludeCheckRefusesTheHost PROPERTIES PASS_REGULAR_EXPRESSION
  "leaky.cpp: #include \"core/host/host.hpp\" is neither.*leaky.cpp: #include \"../other/other.hpp\" is neither")
add_test(NAME ImageModuleLoadsOnlyForImages
         COMMAND ${CMAKE_COMMAND} -DATOLL=$<TARGET_FILE:atoll> -DPNG=${CMAKE_CURRENT_SOURCE_DIR}/data/pngsuite/basn2c08.png
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/image-module-check -P ${CMAKE_SOURCE_DIR}/cmake/CheckImageModuleLoading.cmake)

add_subdirectory(plugins)

file(GLOB ATOLL_GL_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gl/*.cpp)
add_executable(atoll-gl-tests ${ATOLL_GL_TEST_SOURCES})
target_link_libraries(atoll-gl-tests PRIVATE Atoll::core GTest::gtest)
target_compile_definitions(atoll-gl-tests PRIVATE
  ATOLL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ATOLL_BINARY_DIR="${CMAKE_BINARY_DIR}"
  ATOLL_PLUGIN_DIR="${ATOLL_PLUGIN_OUTPUT_DIR}" ATOLL_TEST_PLUGIN_DIR="${ATOLL_TEST_PLUGIN_DIR}"
  ATOLL_VERSION="${Atoll_VERSION}")
get_property(test_plugins GLOBAL PROPERTY ATOLL_TEST_PLUGINS)
add_dependencies(atoll-gl-tests ${test_plugins} atoll atoll_plugin_sky atoll_plugin_primitives
  atoll_plugin_lighting atoll_plugin_terrain atoll_plugin_tessellation atoll_plugin_models atoll_plugin_water
  atoll_plugin_dof atoll_plugin_tonemap)
gtest_discover_tests(atoll-gl-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gl)

# Window tests need a display: CTest starts them under xvfb-run.
find_program(XVFB_RUN xvfb-run)
add_executable(atoll-window-tests window/WindowGLTest.cpp)
target_link_libraries(atoll-window-tests PRIVATE Atoll::core GTest::gtest_main)
if(XVFB_RUN)
  add_test(NAME WindowGLTest COMMAND ${XVFB_RUN} -a -s "-screen 0 1024x768x24" $<TARGET_FILE:atoll-window-tests>)
else()
  add_test(NAME WindowGLTest COMMAND atoll-window-tests)
endif()
set_tests_properties(WindowGLTest PROPERTIES LABELS window)

# The viewer under Xvfb (tests/viewer/CMakeLists.txt): golden screenshot, save round trip, hot reload.
add_subdirectory(viewer)
