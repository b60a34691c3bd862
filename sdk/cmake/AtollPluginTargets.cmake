# atoll_add_plugin(NAME <short name> SOURCES ... [SHADERS_DIR dir]) builds one plugin library
# `<id>.so` into the plugin folder. The id is org.atoll.<NAME> unless ID is given.
function(atoll_add_plugin)
  cmake_parse_arguments(ARG "" "NAME;ID;SHADERS_DIR" "SOURCES;LIBRARIES" ${ARGN})
  if(NOT ARG_NAME)
    message(FATAL_ERROR "atoll_add_plugin: NAME is required")
  endif()
  if(NOT ARG_ID)
    set(ARG_ID org.atoll.${ARG_NAME})
  endif()
  set(target atoll_plugin_${ARG_NAME})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE Atoll::sdk atoll_glad_plugin ${ARG_LIBRARIES})
  # Hidden symbols, no GNU unique symbols: an unloaded plugin really leaves (hot reload), and
  # its inline statics never bind to another library's.
  set_target_properties(${target} PROPERTIES
    PREFIX "" OUTPUT_NAME ${ARG_ID}
    LIBRARY_OUTPUT_DIRECTORY ${ATOLL_PLUGIN_OUTPUT_DIR}
    C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(${target} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-gnu-unique>)
  endif()
  target_link_options(${target} PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
  if(ARG_SHADERS_DIR)
    file(MAKE_DIRECTORY ${ATOLL_PLUGIN_OUTPUT_DIR}/${ARG_ID})
    get_filename_component(shaders ${ARG_SHADERS_DIR} ABSOLUTE)
    file(CREATE_LINK ${shaders} ${ATOLL_PLUGIN_OUTPUT_DIR}/${ARG_ID}/shaders SYMBOLIC)
    install(DIRECTORY ${ARG_SHADERS_DIR}/ DESTINATION ${ATOLL_PLUGIN_INSTALL_DIR}/${ARG_ID}/shaders)
  endif()
  install(TARGETS ${target} LIBRARY DESTINATION ${ATOLL_PLUGIN_INSTALL_DIR})
endfunction()
