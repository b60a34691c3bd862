# A complete third-party plugin, built against an installed Atoll SDK:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<atoll prefix> && cmake --build build && ctest --test-dir build
cmake_minimum_required(VERSION 3.20)
project(hello_plugin VERSION 1.0.0 LANGUAGES C CXX)

find_package(Atoll 0.1 CONFIG REQUIRED)

# Builds build/atoll-plugins/com.example.hello.so and links build/atoll-plugins/com.example.hello/
# to shaders/ and stress.json; `cmake --install` copies them under lib/atoll/plugins.
atoll_add_plugin(NAME hello ID com.example.hello SOURCES hello.cpp
                 SHADERS_DIR shaders STRESS_CASES stress.json)
target_compile_options(atoll_plugin_hello PRIVATE -Wall -Wextra -Werror)

option(HELLO_BUILD_TESTS "Build the plugin's own tests (need GoogleTest)" ON)
if(HELLO_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_executable(hello_tests tests/HelloGLTest.cpp)
  target_link_libraries(hello_tests PRIVATE Atoll::testhost GTest::gtest_main)
  target_compile_definitions(hello_tests PRIVATE HELLO_PLUGIN="$<TARGET_FILE:atoll_plugin_hello>")
  add_dependencies(hello_tests atoll_plugin_hello)
  add_test(NAME HelloGLTest COMMAND hello_tests)
  # The same stress cases from the command line, with the SDK's test host.
  add_test(NAME HelloStress COMMAND ${ATOLL_TEST_HOST_EXECUTABLE} $<TARGET_FILE:atoll_plugin_hello> --stress all)
endif()
