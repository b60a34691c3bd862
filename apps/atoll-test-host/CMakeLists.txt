# The test host: a shared library plugin authors link from their gtests (Atoll::testhost), and
# the `atoll-test-host` CLI over the same library. The library carries the host (atoll_core,
# static) inside it and exports only atoll/testhost.hpp's API.
file(RELATIVE_PATH shader_rel /${CMAKE_INSTALL_LIBDIR} /${ATOLL_SHADER_INSTALL_DIR})
add_library(atoll_testhost SHARED testhost.cpp canvas.cpp)
add_library(Atoll::testhost ALIAS atoll_testhost)
target_include_directories(atoll_testhost PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(atoll_testhost PRIVATE Atoll::core ${CMAKE_DL_LIBS})
target_compile_definitions(atoll_testhost PRIVATE ATOLL_TESTHOST_SHADER_RELATIVE_DIR="${shader_rel}")
target_compile_features(atoll_testhost INTERFACE cxx_std_17)
# The build tree mirrors the install layout, so the library finds the shared shaders in both.
set_target_properties(atoll_testhost PROPERTIES EXPORT_NAME testhost OUTPUT_NAME atoll_testhost
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
# The host's own symbols (glad's globals among them) stay private to this library.
target_link_options(atoll_testhost PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)

add_executable(atoll-test-host main.cpp)
find_package(CLI11 CONFIG REQUIRED)
target_link_libraries(atoll-test-host PRIVATE atoll_testhost atoll_command_line Atoll::sdk)
target_compile_definitions(atoll-test-host PRIVATE ATOLL_VERSION="${Atoll_VERSION}")
file(RELATIVE_PATH lib_rel /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(atoll-test-host PROPERTIES INSTALL_RPATH "$ORIGIN/${lib_rel}")

install(TARGETS atoll_testhost EXPORT AtollTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS atoll-test-host RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES include/atoll/testhost.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/atoll)
