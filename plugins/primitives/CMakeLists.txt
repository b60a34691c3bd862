atoll_add_plugin(NAME primitives SOURCES primitives.cpp SHADERS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders
                 LIBRARIES glm::glm)
# lit_variants.hpp (plugins/lighting) and the shared GLSL as C++.
target_include_directories(atoll_plugin_primitives PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/plugins/lighting)

if(ATOLL_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB primitives_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  add_executable(atoll-primitives-tests ${primitives_tests} ${CMAKE_SOURCE_DIR}/tests/gl/main.cpp)
  target_include_directories(atoll-primitives-tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/gl)
  target_link_libraries(atoll-primitives-tests PRIVATE Atoll::core GTest::gtest)
  # The clear plugin of the terrain's tests creates scene.color/depth without the sky.
  target_compile_definitions(atoll-primitives-tests PRIVATE
    ATOLL_SOURCE_DIR="${CMAKE_SOURCE_DIR}" ATOLL_BINARY_DIR="${CMAKE_BINARY_DIR}"
    ATOLL_PLUGIN_DIR="${ATOLL_PLUGIN_OUTPUT_DIR}" ATOLL_TEST_PLUGIN_DIR="${CMAKE_BINARY_DIR}/terrain-test-plugins")
  add_dependencies(atoll-primitives-tests atoll_plugin_primitives atoll_plugin_lighting terrain_test_clear)
  gtest_discover_tests(atoll-primitives-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gl)
endif()
