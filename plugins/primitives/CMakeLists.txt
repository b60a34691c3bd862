atoll_add_plugin(NAME primitives SOURCES primitives.cpp SHADERS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders
                 LIBRARIES glm::glm)
# lit_variants.hpp (plugins/lighting) and the shared GLSL as C++.
target_include_directories(atoll_plugin_primitives PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/plugins/lighting)

if(ATOLL_BUILD_TESTS)
  atoll_add_plugin_tests(NAME primitives DEPENDS atoll_plugin_lighting test_plugin_org_atoll_test_clear)
endif()
