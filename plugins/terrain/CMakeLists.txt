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
                 STRESS_CASES ${CMAKE_CURRENT_SOURCE_DIR}/stress.json
                 LIBRARIES glm::glm)
add_dependencies(atoll_plugin_terrain atoll_terrain_assets)
install(FILES ${terrain_assets}/island.png DESTINATION ${ATOLL_PLUGIN_INSTALL_DIR}/org.atoll.terrain/assets)

if(ATOLL_BUILD_TESTS)
  # atoll: the sweep test runs the CLI as plugins/terrain/sweep/run.sh does.
  atoll_add_plugin_tests(NAME terrain DEPENDS atoll atoll_plugin_sky test_plugin_org_atoll_test_clear)
endif()
