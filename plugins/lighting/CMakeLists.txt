atoll_add_plugin(NAME lighting SOURCES lighting.cpp STRESS_CASES ${CMAKE_CURRENT_SOURCE_DIR}/stress.json LIBRARIES glm::glm)

if(ATOLL_BUILD_TESTS)
  atoll_add_plugin_tests(NAME lighting INCLUDES ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/core LIBRARIES glm::glm
                         DEPENDS atoll_plugin_primitives atoll_plugin_terrain atoll_plugin_sky test_plugin_org_atoll_test_clear
                                 test_plugin_org_atoll_test_boundless)
endif()
