# A plugin sees only the installed SDK: every quoted #include in a plugin's own sources (its
# tests/, fuzz/ and bench/ excepted: they run its code inside the host's, or beside it, and may
# use the host's headers) must name an SDK
# header ("atoll/...") or a file of that plugin's folder. Run as
#   cmake -DROOT=<source dir> -P cmake/CheckPluginIncludes.cmake
file(GLOB plugin_dirs LIST_DIRECTORIES true "${ROOT}/plugins/*")
set(violations "")
foreach(plugin ${plugin_dirs})
  if(NOT IS_DIRECTORY "${plugin}")
    continue()
  endif()
  file(GLOB_RECURSE sources "${plugin}/*.c" "${plugin}/*.cpp" "${plugin}/*.h" "${plugin}/*.hpp"
       "${plugin}/*.vert" "${plugin}/*.frag" "${plugin}/*.comp" "${plugin}/*.geom" "${plugin}/*.tesc"
       "${plugin}/*.tese" "${plugin}/*.glsl")
  foreach(source ${sources})
    file(RELATIVE_PATH rel "${plugin}" "${source}")
    if(rel MATCHES "^(tests|fuzz|bench)/")
      continue()
    endif()
    file(STRINGS "${source}" lines REGEX "^[ \t]*#[ \t]*include[ \t]*\"")
    get_filename_component(dir "${source}" DIRECTORY)
    foreach(line ${lines})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*\"([^\"]*)\".*" "\\1" name "${line}")
      if(name MATCHES "^atoll/")
        continue()
      endif()
      get_filename_component(target "${dir}/${name}" ABSOLUTE)
      file(RELATIVE_PATH inside "${plugin}" "${target}")
      if(inside MATCHES "^\\.\\." OR NOT EXISTS "${target}")
        file(RELATIVE_PATH shown "${ROOT}" "${source}")
        list(APPEND violations "${shown}: #include \"${name}\" is neither an SDK header (atoll/...) nor a file of its plugin's folder")
      endif()
    endforeach()
  endforeach()
endforeach()
if(violations)
  list(JOIN violations "\n" text)
  message(FATAL_ERROR "plugins reach outside the SDK (put what they share in sdk/include/atoll):\n${text}")
endif()
