# The island heightmap is generated at build time by the project's own tool (deterministic
# seed), into the plugin's resource folder, so no binary asset is committed.
add_executable(atoll-island-heightmap tools/island_heightmap.cpp)
target_link_libraries(atoll-island-heightmap PRIVATE PkgConfig::OIIO)
set(terrain_assets ${ATOLL_PLUGIN_OUTPUT_DIR}/org.atoll.terrain/assets)
add_custom_command(OUTPUT ${terrain_assets}/island.png
  COMMAND ${CMAKE_COMMAND} -E make_directory ${terrain_assets}
  COMMAND atoll-island-heightmap ${terrain_assets}/island.png 513 7
  DEPENDS atoll-island-heightmap COMMENT "Generating the island heightmap (513x513, 16-bit)")
add_custom_target(atoll_terrain_assets DEPENDS ${terrain_assets}/island.png)

atoll_add_plugin(NAME terrain SOURCES terrain.cpp SHADERS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders
                 LIBRARIES glm::glm)
# heightmap.hpp compiles the shared GLSL (shaders/atoll/*.glsl) as C++.
target_include_directories(atoll_plugin_terrain PRIVATE ${CMAKE_SOURCE_DIR})
add_dependencies(atoll_plugin_terrain atoll_terrain_assets)
install(FILES ${terrain_assets}/island.png DESTINATION ${ATOLL_PLUGIN_INSTALL_DIR}/org.atoll.terrain/assets)

if(ATOLL_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  # A creator of scene.color/scene.depth, so the terrain can be tested without the sky.
  set(terrain_test_plugins ${CMAKE_BINARY_DIR}/terrain-test-plugins)
  add_library(terrain_test_clear MODULE tests/clear_plugin.c)
  target_link_libraries(terrain_test_clear PRIVATE Atoll::sdk atoll_glad_plugin)
  set_target_properties(terrain_test_clear PROPERTIES PREFIX "" OUTPUT_NAME org.atoll.test.clear
    LIBRARY_OUTPUT_DIRECTORY ${terrain_test_plugins} C_VISIBILITY_PRESET hidden)

  file(GLOB terrain_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  add_executable(atoll-terrain-tests ${terrain_tests} ${CMAKE_SOURCE_DIR}/tests/gl/main.cpp)
  target_include_directories(atoll-terrain-tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/gl ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(atoll-terrain-tests PRIVATE Atoll::core GTest::gtest)
  target_compile_definitions(atoll-terrain-tests PRIVATE
    ATOLL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ATOLL_BINARY_DIR="${CMAKE_BINARY_DIR}"
    ATOLL_PLUGIN_DIR="${ATOLL_PLUGIN_OUTPUT_DIR}" ATOLL_TEST_PLUGIN_DIR="${terrain_test_plugins}")
  # atoll: the sweep test runs the CLI as run.sh does.
  add_dependencies(atoll-terrain-tests atoll atoll_plugin_terrain atoll_plugin_sky terrain_test_clear)
  gtest_discover_tests(atoll-terrain-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gl)
endif()
