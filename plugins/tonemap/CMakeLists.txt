atoll_add_plugin(NAME tonemap SOURCES tonemap.cpp SHADERS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders
                 STRESS_CASES ${CMAKE_CURRENT_SOURCE_DIR}/stress.json)

if(ATOLL_BUILD_TESTS)
  atoll_add_plugin_tests(NAME tonemap INCLUDES ${CMAKE_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/shaders
                         LIBRARIES glm::glm
                         DEPENDS atoll_plugin_sky atoll_plugin_primitives atoll_plugin_lighting
                                 test_plugin_org_atoll_test_harness test_plugin_org_atoll_test_chain_post)
endif()
