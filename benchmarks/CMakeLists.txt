find_package(benchmark REQUIRED)

# The empty-pass chains again, as real plugins (atoll_add_plugin), so BM_FramePluginChain
# measures static linking against dynamic loading from the same sources. Not installed.
set(bench_plugins ${CMAKE_BINARY_DIR}/bench-plugins)
foreach(count 1 10 100)
  atoll_add_plugin(NAME bench_empty${count} ID org.atoll.bench.empty${count} SOURCES ${CMAKE_SOURCE_DIR}/tests/plugins/empty_passes.c
                   OUTPUT_DIR ${bench_plugins} NO_INSTALL)
  target_compile_definitions(atoll_plugin_bench_empty${count} PRIVATE
    PASS_COUNT=${count} PLUGIN_ID="org.atoll.bench.empty${count}")
  list(APPEND bench_targets atoll_plugin_bench_empty${count})
endforeach()
if(ATOLL_STATIC_PLUGINS)
  # The host's static table was generated before this folder was read; generate it again so it
  # lists these too (they are then linked into every host binary of this build, and listed by
  # `atoll plugins`: configure a static build with -DATOLL_BUILD_BENCHMARKS=OFF to avoid that).
  include(${CMAKE_SOURCE_DIR}/cmake/StaticPlugins.cmake)
endif()

add_executable(atoll-host-benchmark HostOverheadBenchmark.cpp)
target_link_libraries(atoll-host-benchmark PRIVATE Atoll::core benchmark::benchmark)
target_compile_definitions(atoll-host-benchmark PRIVATE ATOLL_TEST_PLUGIN_DIR="${ATOLL_TEST_PLUGIN_DIR}"
  ATOLL_BENCH_PLUGIN_DIR="${bench_plugins}")
get_property(test_plugins GLOBAL PROPERTY ATOLL_TEST_PLUGINS)
add_dependencies(atoll-host-benchmark ${test_plugins} ${bench_targets})

# Whole frames of scenes/lighting.json with the in-tree plugins (the lighting README's frame times).
add_executable(atoll-scene-benchmark SceneBenchmark.cpp)
target_link_libraries(atoll-scene-benchmark PRIVATE Atoll::core benchmark::benchmark)
target_compile_definitions(atoll-scene-benchmark PRIVATE ATOLL_PLUGIN_DIR="${ATOLL_PLUGIN_OUTPUT_DIR}"
  ATOLL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_dependencies(atoll-scene-benchmark atoll_plugin_sky atoll_plugin_terrain atoll_plugin_primitives atoll_plugin_lighting)
