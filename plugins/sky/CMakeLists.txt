atoll_add_plugin(NAME sky SOURCES sky.cpp SHADERS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders
                 STRESS_CASES ${CMAKE_CURRENT_SOURCE_DIR}/stress.json LIBRARIES glm::glm)

if(ATOLL_BUILD_TESTS)
  atoll_add_plugin_tests(NAME sky DEPENDS atoll atoll_plugin_lighting atoll_plugin_primitives
                         test_plugin_org_atoll_test_envprobe test_plugin_org_atoll_test_badcube)
endif()
