atoll_add_plugin(NAME tessellation SOURCES tessellation.cpp SHADERS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders
                 STRESS_CASES ${CMAKE_CURRENT_SOURCE_DIR}/stress.json LIBRARIES glm::glm)

if(ATOLL_BUILD_TESTS)
  # terrain: the tessellated terrain variant is tested here, through the SDK contract only.
  atoll_add_plugin_tests(NAME tessellation DEPENDS atoll atoll_plugin_lighting atoll_plugin_terrain
                         test_plugin_org_atoll_test_clear)
endif()
