# What a plugin author gets: the C ABI and C++ wrapper headers (Atoll::sdk), a private GL
# loader (Atoll::glad_plugin), and atoll_add_plugin (cmake/AtollPluginTargets.cmake). The same
# names work in-tree and, through find_package(Atoll), against an installed SDK.
add_library(atoll_sdk INTERFACE)
add_library(Atoll::sdk ALIAS atoll_sdk)
# The shared GLSL library (shaders/atoll/*.glsl) is part of it: atoll/glsl.hpp and
# atoll/lighting.hpp compile it as C++, by the same names ("atoll/lighting.glsl") in-tree and
# installed, where it sits beside the headers.
target_include_directories(atoll_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/shaders>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(atoll_sdk INTERFACE cxx_std_17)
# atoll/glsl.hpp (and so atoll/lighting.hpp) compiles the GLSL library with GLM's vector types.
target_link_libraries(atoll_sdk INTERFACE glm::glm)
set_target_properties(atoll_sdk PROPERTIES EXPORT_NAME sdk)
install(DIRECTORY include/atoll DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${CMAKE_SOURCE_DIR}/shaders/atoll DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.glsl")

# Third-party plugins get the glad this SDK was generated with, prebuilt as a static PIC
# archive with hidden symbols (cmake/Glad.cmake), and its headers under include/atoll/glad so
# they cannot shadow another glad on the consumer's include path. `#include <glad/gl.h>` works
# the same in-tree and out.
add_library(Atoll::glad_plugin ALIAS atoll_glad_plugin)
target_include_directories(atoll_glad_plugin SYSTEM PUBLIC
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/atoll/glad>)
set_target_properties(atoll_glad_plugin PROPERTIES EXPORT_NAME glad_plugin)
install(DIRECTORY ${ATOLL_GLAD_DIR}/include/glad ${ATOLL_GLAD_DIR}/include/KHR
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/atoll/glad FILES_MATCHING PATTERN "gl.h" PATTERN "khrplatform.h")
install(TARGETS atoll_sdk atoll_glad_plugin EXPORT AtollTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES cmake/AtollPluginTargets.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Atoll)
