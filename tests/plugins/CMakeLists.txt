set(dir ${ATOLL_TEST_PLUGIN_DIR})

function(atoll_test_plugin id)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEFINES" ${ARGN})
  string(REPLACE "." "_" target "test_plugin_${id}")
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE Atoll::sdk atoll_glad_plugin)
  target_compile_definitions(${target} PRIVATE ${ARG_DEFINES})
  target_compile_options(${target} PRIVATE -Werror)
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME ${id}
    LIBRARY_OUTPUT_DIRECTORY ${dir} C_VISIBILITY_PRESET hidden)
  target_link_options(${target} PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
  set_property(GLOBAL APPEND PROPERTY ATOLL_TEST_PLUGINS ${target})
endfunction()

atoll_test_plugin(org.atoll.test.cplugin SOURCES c_plugin.c)
set_source_files_properties(c_plugin.c PROPERTIES COMPILE_OPTIONS "-std=c99;-pedantic")
atoll_test_plugin(org.atoll.test.strings SOURCES string_plugin.c)
set_source_files_properties(string_plugin.c PROPERTIES COMPILE_OPTIONS "-std=c99;-pedantic")
# The files suite: clears to the grey level written in the file its `path` names.
atoll_test_plugin(org.atoll.test.files SOURCES file_plugin.c)
set_source_files_properties(file_plugin.c PROPERTIES COMPILE_OPTIONS "-std=c99;-pedantic")
# Every name the registry checks, given wrongly: its init fails if the host accepts one.
atoll_test_plugin(org.atoll.test.names SOURCES names_plugin.c)
set_source_files_properties(names_plugin.c PROPERTIES COMPILE_OPTIONS "-std=c99;-pedantic")

foreach(variant abi_old abi_new no_entry info_too_small info_no_optional info_larger null_init
                depends_missing cycle_a cycle_b depends_ok depends_escape crash init_fail)
  string(TOUPPER ${variant} upper)
  atoll_test_plugin(org.atoll.test.${variant} SOURCES variant_plugin.c
    DEFINES VARIANT_${upper} PLUGIN_ID="org.atoll.test.${variant}")
endforeach()
# Two files declaring one id.
atoll_test_plugin(org.atoll.test.dup_a SOURCES variant_plugin.c DEFINES PLUGIN_ID="org.atoll.test.dup")
atoll_test_plugin(org.atoll.test.dup_b SOURCES variant_plugin.c DEFINES PLUGIN_ID="org.atoll.test.dup")

# Creates scene.color (flat grey-blue) and scene.depth (far plane) in place of the sky, so a
# geometry plugin's tests render it alone.
atoll_test_plugin(org.atoll.test.clear SOURCES clear_plugin.c)
# A pass that raises a GL error: the host fails the frame and names the pass.
atoll_test_plugin(org.atoll.test.glerror SOURCES gl_error_plugin.c)
# Passes and a drawable that leave GL state changed (or, the "tidy" one, restore it): the host
# fails the one that leaked, naming the state.
foreach(variant blend depth drawable tidy)
  string(TOUPPER ${variant} upper)
  atoll_test_plugin(org.atoll.test.leak_${variant} SOURCES state_leak_plugin.c
    DEFINES LEAK_${upper} PLUGIN_ID="org.atoll.test.leak_${variant}")
endforeach()
# A depth drawable without bounds: shadow volumes fitted to the casters fall back and name it.
atoll_test_plugin(org.atoll.test.boundless SOURCES boundless_plugin.c)

# Chains of empty passes for the host-overhead benchmark.
foreach(count 1 10 100)
  atoll_test_plugin(org.atoll.test.empty${count} SOURCES empty_passes.c
    DEFINES PASS_COUNT=${count} PLUGIN_ID="org.atoll.test.empty${count}")
endforeach()

# The evaluation harness's test plugin, with its stress catalogue beside it as atoll stress
# expects (<plugin dir>/<id>/stress.json).
atoll_test_plugin(org.atoll.test.harness SOURCES harness_plugin.cpp)
file(MAKE_DIRECTORY ${dir}/org.atoll.test.harness)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/harness_stress.json ${dir}/org.atoll.test.harness/stress.json SYMBOLIC)
set_target_properties(test_plugin_org_atoll_test_harness PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

# A buffer resource and an optional read of it.
atoll_test_plugin(org.atoll.test.bufwriter SOURCES buffer_plugin.c DEFINES WRITER PLUGIN_ID="org.atoll.test.bufwriter")
atoll_test_plugin(org.atoll.test.bufreader SOURCES buffer_plugin.c DEFINES PLUGIN_ID="org.atoll.test.bufreader")

# Entity kinds through the raw C suites (atoll.registry v2, atoll.entities v1).
atoll_test_plugin(org.atoll.test.dots SOURCES entity_plugin.c)
set_source_files_properties(entity_plugin.c PROPERTIES COMPILE_OPTIONS "-std=c99;-pedantic")
# A resource sized from a parameter, written by an instanced pass.
atoll_test_plugin(org.atoll.test.layers SOURCES layers_plugin.c)
set_source_files_properties(layers_plugin.c PROPERTIES COMPILE_OPTIONS "-std=c99;-pedantic")
# Stages of the post-processing chain: post.color (HDR) and display.color (sRGB-encoded RGBA8).
atoll_test_plugin(org.atoll.test.chain_post SOURCES chain_plugin.c DEFINES CHAIN_POST PLUGIN_ID="org.atoll.test.chain_post")
atoll_test_plugin(org.atoll.test.chain_display SOURCES chain_plugin.c DEFINES PLUGIN_ID="org.atoll.test.chain_display")

# A library outside every plugin folder whose constructor writes a marker file: the security
# tests name it in every way an id could escape a plugin folder and check that it never runs.
# Two names: evil.so (reached by paths) and org.atoll.evil.so (reached by a symlink placed in a
# plugin folder).
foreach(name evil org.atoll.evil)
  string(REPLACE "." "_" target "untrusted_${name}")
  add_library(${target} MODULE marker_library.c)
  target_compile_options(${target} PRIVATE -Werror)
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME ${name}
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/untrusted)
  set_property(GLOBAL APPEND PROPERTY ATOLL_TEST_PLUGINS ${target})
endforeach()

# One program from its own shader files, built at init: `check-plugin --shaders` passes the
# first and names the missing #include of the second.
foreach(shader lit missing_include)
  atoll_test_plugin(org.atoll.test.shader_${shader} SOURCES shader_plugin.cpp
    DEFINES PLUGIN_ID="org.atoll.test.shader_${shader}" SHADER="${shader}")
  file(MAKE_DIRECTORY ${dir}/org.atoll.test.shader_${shader})
  file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/shader_check ${dir}/org.atoll.test.shader_${shader}/shaders SYMBOLIC)
endforeach()

# A settings struct whose member cannot hold its parameter: refused at init (tests/sdk).
atoll_test_plugin(org.atoll.test.settings_mismatch SOURCES settings_plugin.cpp
  DEFINES PLUGIN_ID="org.atoll.test.settings_mismatch")
# std::string members bound to STRING parameters, the plugin's and an entity kind's (tests/sdk).
atoll_test_plugin(org.atoll.test.settings_text SOURCES settings_text_plugin.cpp
  DEFINES PLUGIN_ID="org.atoll.test.settings_text")

# Reads the environment contract (atoll/environment.hpp) and draws its parts for the sky's
# tests; its shaders sit in its resource folder. badcube: the same, declaring a cube map the
# host refuses.
foreach(id envprobe badcube)
  set(defines PLUGIN_ID="org.atoll.test.${id}")
  if(id STREQUAL "badcube")
    list(APPEND defines BAD_CUBE)
  endif()
  atoll_test_plugin(org.atoll.test.${id} SOURCES environment_probe.cpp DEFINES ${defines})
  target_link_libraries(test_plugin_org_atoll_test_${id} PRIVATE glm::glm)
  set_target_properties(test_plugin_org_atoll_test_${id} PROPERTIES
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
endforeach()
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/environment_probe ${dir}/org.atoll.test.envprobe SYMBOLIC)
