# The test host on the in-tree plugins, as plugin authors use it, and the install test.
if(NOT ATOLL_STATIC_PLUGINS)
  # Linked-in plugins have no library file to hand to the test host.
  add_test(NAME TestHostSkyStress COMMAND atoll-test-host $<TARGET_FILE:atoll_plugin_sky> --stress all)
  add_test(NAME TestHostTerrain COMMAND atoll-test-host $<TARGET_FILE:atoll_plugin_terrain>
           --size 96x64 --frames 2 -o ${CMAKE_CURRENT_BINARY_DIR}/terrain.exr)
  # Water only draws onto the scene: the test host's canvas stands in for the sky.
  add_test(NAME TestHostWaterStress COMMAND atoll-test-host $<TARGET_FILE:atoll_plugin_water> --stress all)
  add_test(NAME TestHostNoCanvas COMMAND atoll-test-host $<TARGET_FILE:atoll_plugin_water> --no-canvas)
  set_tests_properties(TestHostNoCanvas PROPERTIES PASS_REGULAR_EXPRESSION "no pass creates it")
  set_tests_properties(TestHostSkyStress TestHostTerrain TestHostWaterStress TestHostNoCanvas PROPERTIES LABELS gl)

  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_executable(atoll-testhost-tests TestHostGLTest.cpp)
  target_link_libraries(atoll-testhost-tests PRIVATE Atoll::testhost GTest::gtest_main)
  target_compile_definitions(atoll-testhost-tests PRIVATE
    ATOLL_TERRAIN_PLUGIN="$<TARGET_FILE:atoll_plugin_terrain>" ATOLL_SKY_PLUGIN="$<TARGET_FILE:atoll_plugin_sky>"
    ATOLL_PRIMITIVES_PLUGIN="$<TARGET_FILE:atoll_plugin_primitives>")
  add_dependencies(atoll-testhost-tests atoll_plugin_terrain atoll_plugin_sky atoll_plugin_primitives)
  gtest_discover_tests(atoll-testhost-tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS gl)
endif()
add_test(NAME SettingsMemberOfTheWrongTypeIsRefused
         COMMAND atoll-test-host $<TARGET_FILE:test_plugin_org_atoll_test_settings_mismatch>)
set_tests_properties(SettingsMemberOfTheWrongTypeIsRefused PROPERTIES LABELS gl PASS_REGULAR_EXPRESSION
  "setting 'exposure': the member's C\\+\\+ type does not hold the parameter's type")
add_test(NAME SettingsStringMembersReadTheirParameters
         COMMAND atoll-test-host $<TARGET_FILE:test_plugin_org_atoll_test_settings_text> --set label=beach
                 --add "item[a]" --set "item[a].file=b.gltf")
set_tests_properties(SettingsStringMembersReadTheirParameters PROPERTIES LABELS gl PASS_REGULAR_EXPRESSION
  "label: beach, item a: b\\.gltf")
add_test(NAME SettingsOfTextAreDeclaredAndRead
         COMMAND atoll check-plugin $<TARGET_FILE:test_plugin_org_atoll_test_settings_text>)
set_tests_properties(SettingsOfTextAreDeclaredAndRead PROPERTIES LABELS gl PASS_REGULAR_EXPRESSION
  "file +string +default \"a\\.gltf\": A file\\."
  FAIL_REGULAR_EXPRESSION "error")
add_test(NAME TestHostUsage COMMAND atoll-test-host --frames 0)
set_tests_properties(TestHostUsage PROPERTIES PASS_REGULAR_EXPRESSION "--frames: Value 0 not in range 1 to 16384")
add_test(NAME TestHostUnknownOption COMMAND atoll-test-host plugin.so --sett a=1)
set_tests_properties(TestHostUnknownOption PROPERTIES PASS_REGULAR_EXPRESSION "--sett")

if(ATOLL_TEST_INSTALL)
  # Python reads the rendered PNGs (run.cmake) and follows the walkthrough.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME SdkInstallTest COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
    -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install-test
    -DGENERATOR=${CMAKE_GENERATOR} -DSTATIC=${ATOLL_STATIC_PLUGINS} -DPYTHON=${Python3_EXECUTABLE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run.cmake)
  # It compiles a project of its own: give it both cores, and no more than two minutes.
  set_tests_properties(SdkInstallTest PROPERTIES LABELS sdk TIMEOUT 480 PROCESSORS 2
    FIXTURES_SETUP atoll_prefix)
  # docs/writing-a-plugin.md, followed block by block against the same prefix.
  add_test(NAME SdkDocWalkthrough COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/walkthrough.py
    ${CMAKE_SOURCE_DIR}/docs/writing-a-plugin.md ${CMAKE_CURRENT_BINARY_DIR}/install-test/prefix
    ${CMAKE_CURRENT_BINARY_DIR}/walkthrough)
  set_tests_properties(SdkDocWalkthrough PROPERTIES LABELS sdk TIMEOUT 240 PROCESSORS 2
    FIXTURES_REQUIRED atoll_prefix)
  if(ATOLL_SANITIZE)
    # The installed test host library is instrumented, so the consumers' test programs must be
    # too (the ASan runtime has to come first); CMake reads these at their first configure.
    set(flags "-fsanitize=address,undefined -fno-omit-frame-pointer")
    set_tests_properties(SdkInstallTest SdkDocWalkthrough PROPERTIES
      ENVIRONMENT "CFLAGS=${flags};CXXFLAGS=${flags};LDFLAGS=-fsanitize=address,undefined")
  endif()
endif()

# Every loaded plugin's stress catalogue on a composed scene (sky, terrain, lighting,
# primitives), as a user runs it; small, so it stays quick on llvmpipe.
add_test(NAME StressEveryPluginOfTheLightingScene
         COMMAND atoll stress ${CMAKE_SOURCE_DIR}/scenes/lighting.json --case all --size 160x90)
set_tests_properties(StressEveryPluginOfTheLightingScene PROPERTIES LABELS gl TIMEOUT 600)
