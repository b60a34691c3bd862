# ABI stability against the frozen header of the first release (plugin_v1.h): its layout table,
# and a C99 plugin built from it with -pedantic -Werror, loaded by today's host.
find_package(GTest REQUIRED)
include(GoogleTest)
set(abi_dir ${CMAKE_BINARY_DIR}/test-plugins-abi)
add_library(abi_v1_plugin MODULE abi_v1_plugin.c)
# Only the frozen header is visible: no Atoll::sdk, no glad.
target_compile_options(abi_v1_plugin PRIVATE -std=c99 -pedantic -Werror)
set_target_properties(abi_v1_plugin PROPERTIES PREFIX "" OUTPUT_NAME org.atoll.test.abi_v1
  LIBRARY_OUTPUT_DIRECTORY ${abi_dir} C_VISIBILITY_PRESET hidden)
target_link_options(abi_v1_plugin PRIVATE -Wl,--no-undefined)

add_library(abi_layout_v1 OBJECT layout_v1.c)
target_compile_options(abi_layout_v1 PRIVATE -std=c99 -pedantic -Werror)
add_library(abi_layout_current OBJECT layout_current.c)
target_link_libraries(abi_layout_current PRIVATE Atoll::sdk)
target_compile_options(abi_layout_current PRIVATE -std=c99 -pedantic -Werror)

add_executable(atoll-abi-tests AbiV1GLTest.cpp $<TARGET_OBJECTS:abi_layout_v1> $<TARGET_OBJECTS:abi_layout_current>)
target_include_directories(atoll-abi-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(atoll-abi-tests PRIVATE Atoll::testhost GTest::gtest_main)
target_compile_definitions(atoll-abi-tests PRIVATE ATOLL_ABI_V1_PLUGIN="$<TARGET_FILE:abi_v1_plugin>")
add_dependencies(atoll-abi-tests abi_v1_plugin)
gtest_discover_tests(atoll-abi-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gl)
