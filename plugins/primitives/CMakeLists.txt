atoll_add_plugin(NAME primitives SOURCES primitives.cpp SHADERS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders
                 STRESS_CASES ${CMAKE_CURRENT_SOURCE_DIR}/stress.json
                 LIBRARIES glm::glm)

if(ATOLL_BUILD_TESTS)
  atoll_add_plugin_tests(NAME primitives DEPENDS atoll_plugin_lighting test_plugin_org_atoll_test_clear)
endif()
