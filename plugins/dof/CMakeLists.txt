atoll_add_plugin(NAME dof SOURCES dof.cpp SHADERS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders
                 STRESS_CASES ${CMAKE_CURRENT_SOURCE_DIR}/stress.json)

if(ATOLL_BUILD_TESTS)
  # Colour and depth patterns with known blurs, beside the other test plugins.
  atoll_add_plugin(NAME dof_pattern ID org.atoll.test.dof_pattern SOURCES tests/pattern/pattern_plugin.cpp
                   OUTPUT_DIR ${ATOLL_TEST_PLUGIN_DIR} NO_INSTALL)
  atoll_add_plugin_tests(NAME dof INCLUDES ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/core ${CMAKE_CURRENT_SOURCE_DIR}/shaders
                         LIBRARIES glm::glm
                         DEPENDS atoll_plugin_dof_pattern atoll_plugin_sky atoll_plugin_primitives atoll_plugin_lighting
                                 atoll_plugin_tonemap)
endif()
