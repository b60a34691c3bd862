atoll_add_plugin(NAME lighting SOURCES lighting.cpp LIBRARIES glm::glm)
# lights_layout.hpp compiles shaders/atoll/lighting.glsl as C++.
target_include_directories(atoll_plugin_lighting PRIVATE ${CMAKE_SOURCE_DIR})

if(ATOLL_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB lighting_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  add_executable(atoll-lighting-tests ${lighting_tests} ${CMAKE_SOURCE_DIR}/tests/gl/main.cpp)
  target_include_directories(atoll-lighting-tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/gl ${CMAKE_CURRENT_SOURCE_DIR}
                             ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/core)
  target_link_libraries(atoll-lighting-tests PRIVATE Atoll::core GTest::gtest glm::glm)
  # The clear plugin of the terrain's tests creates scene.color/depth without the sky.
  target_compile_definitions(atoll-lighting-tests PRIVATE
    ATOLL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ATOLL_BINARY_DIR="${CMAKE_BINARY_DIR}"
    ATOLL_PLUGIN_DIR="${ATOLL_PLUGIN_OUTPUT_DIR}" ATOLL_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/terrain-test-plugins")
  add_dependencies(atoll-lighting-tests atoll_plugin_lighting atoll_plugin_primitives atoll_plugin_terrain
                   atoll_plugin_sky terrain_test_clear)
  gtest_discover_tests(atoll-lighting-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gl)
endif()
