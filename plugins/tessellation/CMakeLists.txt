atoll_add_plugin(NAME tessellation SOURCES tessellation.cpp SHADERS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders
                 STRESS_CASES ${CMAKE_CURRENT_SOURCE_DIR}/stress.json LIBRARIES glm::glm)

if(ATOLL_BUILD_TESTS)
  # terrain: the tessellated terrain variant is tested here, through the SDK contract only.
  # The island's plugins: TessellationMeasureGLTest tessellates the island's terrain.
  atoll_add_plugin_tests(NAME tessellation DEPENDS atoll atoll_plugin_lighting atoll_plugin_terrain
                         test_plugin_org_atoll_test_clear atoll_plugin_sky atoll_plugin_models atoll_plugin_water
                         atoll_plugin_dof atoll_plugin_tonemap)
endif()
