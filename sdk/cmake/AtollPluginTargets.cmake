# atoll_add_plugin: one plugin library `<id>.so`, used both in the Atoll tree and, installed,
# by third parties through find_package(Atoll). The two differ only in these variables, set by
# the root CMakeLists.txt in-tree and by AtollConfig.cmake for an installed SDK:
#   ATOLL_PLUGIN_OUTPUT_DIR   where the build puts <id>.so and <id>/ (shaders, stress.json)
#   ATOLL_PLUGIN_INSTALL_DIR  where `cmake --install` puts them, relative to the prefix
#   ATOLL_SDK_INSTALLED       ON for an installed SDK: plugins are always loadable modules,
#                             since they cannot be linked into an already built host
# and the targets Atoll::sdk (headers) and Atoll::glad_plugin (a private GL loader).
#
# atoll_add_plugin(NAME <short name> SOURCES ... [ID <reverse-dns id>] [SHADERS_DIR dir]
#                  [STRESS_CASES file] [LIBRARIES ...] [OUTPUT_DIR dir] [NO_INSTALL])
# The id is org.atoll.<NAME> unless ID is given; the target is atoll_plugin_<NAME>.
# SHADERS_DIR becomes <id>/shaders, the plugin's resource_dir-relative "shaders/...".
# STRESS_CASES (a stress.json for `atoll stress` and atoll-test-host --stress) becomes
# <id>/stress.json. OUTPUT_DIR overrides ATOLL_PLUGIN_OUTPUT_DIR for this plugin; NO_INSTALL
# keeps it out of `cmake --install` (benchmark and test plugins).
function(atoll_add_plugin)
  cmake_parse_arguments(ARG "NO_INSTALL" "NAME;ID;SHADERS_DIR;STRESS_CASES;OUTPUT_DIR" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_NAME OR NOT ARG_SOURCES)
    message(FATAL_ERROR "atoll_add_plugin in ${CMAKE_CURRENT_SOURCE_DIR}: NAME and SOURCES are required, "
                        "e.g. atoll_add_plugin(NAME hello ID com.example.hello SOURCES hello.cpp)")
  endif()
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "atoll_add_plugin(${ARG_NAME}): unknown arguments '${ARG_UNPARSED_ARGUMENTS}'; "
                        "the known ones: NAME ID SOURCES SHADERS_DIR STRESS_CASES LIBRARIES OUTPUT_DIR NO_INSTALL")
  endif()
  if(NOT ARG_ID)
    set(ARG_ID org.atoll.${ARG_NAME})
  endif()
  set(out ${ATOLL_PLUGIN_OUTPUT_DIR})
  if(ARG_OUTPUT_DIR)
    set(out ${ARG_OUTPUT_DIR})
  endif()
  if(NOT out OR NOT ATOLL_PLUGIN_INSTALL_DIR)
    message(FATAL_ERROR "atoll_add_plugin(${ARG_NAME}): ATOLL_PLUGIN_OUTPUT_DIR or ATOLL_PLUGIN_INSTALL_DIR is "
                        "empty; call find_package(Atoll CONFIG REQUIRED) before atoll_add_plugin")
  endif()
  set(target atoll_plugin_${ARG_NAME})

  # The plugin's resource folder, <id>/ beside the library, static build or not. Build-tree
  # entries are links to the sources, so shader edits are live; install copies the files.
  set(res ${out}/${ARG_ID})
  set(install_res ${ATOLL_PLUGIN_INSTALL_DIR}/${ARG_ID})
  if(ARG_SHADERS_DIR OR ARG_STRESS_CASES)
    file(MAKE_DIRECTORY ${res})
  endif()
  if(ARG_SHADERS_DIR)
    get_filename_component(shaders ${ARG_SHADERS_DIR} ABSOLUTE)
    if(NOT IS_DIRECTORY ${shaders})
      message(FATAL_ERROR "atoll_add_plugin(${ARG_NAME}): SHADERS_DIR '${shaders}' is not a folder")
    endif()
    file(CREATE_LINK ${shaders} ${res}/shaders SYMBOLIC)
    if(NOT ARG_NO_INSTALL)
      install(DIRECTORY ${shaders}/ DESTINATION ${install_res}/shaders)
    endif()
  endif()
  if(ARG_STRESS_CASES)
    get_filename_component(cases ${ARG_STRESS_CASES} ABSOLUTE)
    file(CREATE_LINK ${cases} ${res}/stress.json SYMBOLIC)
    if(NOT ARG_NO_INSTALL)
      install(FILES ${cases} DESTINATION ${install_res} RENAME stress.json)
    endif()
  endif()

  if(ATOLL_STATIC_PLUGINS AND NOT ATOLL_SDK_INSTALLED)
    # Linked into the host: a unique entry symbol, listed in the host's static table, and the
    # host's own glad (two copies of glad's globals cannot share one binary).
    string(MAKE_C_IDENTIFIER ${ARG_ID} symbol)
    set(symbol atoll_static_negotiate_${symbol})
    add_library(${target} STATIC ${ARG_SOURCES})
    target_link_libraries(${target} PRIVATE Atoll::sdk atoll_glad ${ARG_LIBRARIES})
    target_compile_definitions(${target} PRIVATE ATOLL_PLUGIN_ENTRY_NAME=${symbol})
    set_property(GLOBAL APPEND PROPERTY ATOLL_STATIC_PLUGIN_ENTRIES "${ARG_ID}|${symbol}|${target}")
    return()
  endif()

  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE Atoll::sdk Atoll::glad_plugin ${ARG_LIBRARIES})
  # Hidden symbols, no GNU unique symbols: an unloaded plugin really leaves (hot reload), and
  # its inline statics never bind to another library's.
  set_target_properties(${target} PROPERTIES
    PREFIX "" OUTPUT_NAME ${ARG_ID}
    LIBRARY_OUTPUT_DIRECTORY ${out}
    C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-gnu-unique>)
  endif()
  target_link_options(${target} PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
  if(NOT ARG_NO_INSTALL)
    install(TARGETS ${target} LIBRARY DESTINATION ${ATOLL_PLUGIN_INSTALL_DIR})
  endif()
endfunction()
