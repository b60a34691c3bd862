atoll_add_plugin(NAME water SOURCES water.cpp SHADERS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders
                 STRESS_CASES ${CMAKE_CURRENT_SOURCE_DIR}/stress.json LIBRARIES glm::glm)

if(ATOLL_BUILD_TESTS)
  atoll_add_plugin_tests(NAME water DEPENDS atoll atoll_plugin_sky atoll_plugin_terrain atoll_plugin_lighting
                         atoll_plugin_primitives test_plugin_org_atoll_test_clear)
endif()
