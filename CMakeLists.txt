cmake_minimum_required(VERSION 3.25)
project(Atoll VERSION 0.1.0 LANGUAGES C CXX)

option(ATOLL_BUILD_TESTS "Build the test suite" ON)
option(ATOLL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(ATOLL_STATIC_PLUGINS "Link every plugin into the host instead of loading libraries" OFF)
option(ATOLL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ATOLL_FUZZ "Build the libFuzzer targets (tests/fuzz; needs CMAKE_CXX_COMPILER=clang++)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

# The build tree mirrors the install layout (bin/, lib/atoll/plugins/, share/atoll/shaders/),
# so the host finds plugins and shaders relative to its own executable in both.
include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(ATOLL_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/atoll/plugins)
set(ATOLL_SHADER_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/atoll/shaders)
set(ATOLL_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/${ATOLL_PLUGIN_INSTALL_DIR})

add_compile_options(-Wall -Wextra)
if(ATOLL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(glm REQUIRED)
find_package(glfw3 3.3 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(Threads REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)

# Before any subdirectory, so plugins can register their own tests.
if(ATOLL_BUILD_TESTS)
  enable_testing()
endif()

include(cmake/Glad.cmake)
include(sdk/cmake/AtollPluginTargets.cmake)
include(cmake/AtollPluginTests.cmake)
# Test plugins go to their own folder so `atoll plugins` on the build tree lists only real ones.
set(ATOLL_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/test-plugins)

add_subdirectory(sdk)
add_subdirectory(core)
add_subdirectory(plugins)
include(cmake/StaticPlugins.cmake)
add_subdirectory(apps)

# The shared GLSL library, linked (not copied) so edits are live for hot reload.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_DATADIR}/atoll)
file(CREATE_LINK ${CMAKE_SOURCE_DIR}/shaders ${CMAKE_BINARY_DIR}/${ATOLL_SHADER_INSTALL_DIR} SYMBOLIC)
install(DIRECTORY shaders/ DESTINATION ${ATOLL_SHADER_INSTALL_DIR})

if(ATOLL_BUILD_TESTS)
  add_subdirectory(tests)
  # Benchmarks use the test plugins (chains of empty passes).
  if(ATOLL_BUILD_BENCHMARKS)
    add_subdirectory(benchmarks)
  endif()
endif()

if(ATOLL_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# The SDK package: find_package(Atoll) from an install prefix, or from this build tree (which
# mirrors the install layout, so the same relative paths hold). Targets: Atoll::sdk,
# Atoll::glad_plugin, Atoll::testhost; atoll_add_plugin comes with AtollPluginTargets.cmake.
include(CMakePackageConfigHelpers)
set(ATOLL_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Atoll)
file(STRINGS sdk/include/atoll/plugin.h abi_line REGEX "^#define ATOLL_ABI_VERSION [0-9]+u")
string(REGEX MATCH "[0-9]+" ATOLL_ABI_VERSION "${abi_line}")
set(ATOLL_CONFIG_BINDIR ${CMAKE_INSTALL_BINDIR})
set(config_vars PATH_VARS ATOLL_CONFIG_BINDIR ATOLL_PLUGIN_INSTALL_DIR ATOLL_SHADER_INSTALL_DIR)
configure_package_config_file(sdk/cmake/AtollConfig.cmake.in ${CMAKE_BINARY_DIR}/generated/AtollConfig.cmake
  INSTALL_DESTINATION ${ATOLL_CMAKE_INSTALL_DIR} ${config_vars})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/generated/AtollConfigVersion.cmake
  COMPATIBILITY AnyNewerVersion)
install(FILES ${CMAKE_BINARY_DIR}/generated/AtollConfig.cmake ${CMAKE_BINARY_DIR}/generated/AtollConfigVersion.cmake
  DESTINATION ${ATOLL_CMAKE_INSTALL_DIR})
install(EXPORT AtollTargets NAMESPACE Atoll:: DESTINATION ${ATOLL_CMAKE_INSTALL_DIR})
set(build_config_dir ${CMAKE_BINARY_DIR}/${ATOLL_CMAKE_INSTALL_DIR})
export(EXPORT AtollTargets NAMESPACE Atoll:: FILE ${build_config_dir}/AtollTargets.cmake)
configure_package_config_file(sdk/cmake/AtollConfig.cmake.in ${build_config_dir}/AtollConfig.cmake
  INSTALL_DESTINATION ${build_config_dir} INSTALL_PREFIX ${CMAKE_BINARY_DIR} ${config_vars})
configure_file(${CMAKE_BINARY_DIR}/generated/AtollConfigVersion.cmake ${build_config_dir}/ COPYONLY)
configure_file(sdk/cmake/AtollPluginTargets.cmake ${build_config_dir}/ COPYONLY)

# The SDK's own tests: ABI v1 plugins keep loading; install, build the out-of-tree example
# against the prefix, and run it with the installed host (tests/sdk/run.cmake, about a minute).
if(ATOLL_BUILD_TESTS)
  option(ATOLL_TEST_INSTALL "Test cmake --install and an out-of-tree plugin build against it" ON)
  add_subdirectory(tests/abi)
  add_subdirectory(tests/sdk)
endif()
