# The host loads OpenImageIO (and the ~260 libraries behind it) only for image files, from its
# module in LIBDIR/atoll (core/image/image_module.hpp). Run as
#   cmake -DATOLL=<the atoll program> -DPNG=<a PNG file> -DWORK=<scratch folder> -P cmake/CheckImageModuleLoading.cmake
# 1. `atoll --help` loads no OpenImageIO library: a program that touches no image pays nothing.
# 2. `atoll compare PNG PNG` does load it (so the first check can see a load when there is one).
# 3. A copy of the program without its LIBDIR/atoll folder fails with exit status 1, naming the
#    module and where it looked.
function(run_with_ld_debug out)
  execute_process(COMMAND ${CMAKE_COMMAND} -E env LD_DEBUG=libs ${ARGN}
                  RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE log)
  set(${out} "${log}" PARENT_SCOPE)
  set(${out}_status "${status}" PARENT_SCOPE)
endfunction()

run_with_ld_debug(help ${ATOLL} --help)
if(NOT help_status EQUAL 0)
  message(FATAL_ERROR "atoll --help failed (${help_status})")
endif()
if(help MATCHES "calling init: [^\n]*libOpenImageIO")
  message(FATAL_ERROR "atoll --help loaded OpenImageIO; the host must load it only through its image module")
endif()

run_with_ld_debug(compare ${ATOLL} compare ${PNG} ${PNG})
if(NOT compare_status EQUAL 0)
  message(FATAL_ERROR "atoll compare of a PNG with itself failed (${compare_status}):\n${compare}")
endif()
if(NOT compare MATCHES "calling init: [^\n]*libOpenImageIO")
  message(FATAL_ERROR "atoll compare did not load OpenImageIO, so check 1 proves nothing (is LD_DEBUG honoured?)")
endif()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/bin)
file(COPY ${ATOLL} DESTINATION ${WORK}/bin)
get_filename_component(name ${ATOLL} NAME)
execute_process(COMMAND ${WORK}/bin/${name} compare ${PNG} ${PNG} RESULT_VARIABLE status OUTPUT_QUIET ERROR_VARIABLE err)
if(NOT status EQUAL 1 OR NOT err MATCHES "the module atoll_image_oiio.so is missing \\(looked in [^)]*${WORK}")
  message(FATAL_ERROR "without its module, atoll compare should exit 1 naming the module and where it looked; "
                      "it exited ${status} with:\n${err}")
endif()
message(STATUS "atoll --help loads no OpenImageIO, compare does, and a missing module is named: ${err}")
