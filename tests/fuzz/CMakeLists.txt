# libFuzzer targets (ATOLL_FUZZ=ON, clang only). Each compiles just the sources it exercises,
# instrumented, so building one does not build the host.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "ATOLL_FUZZ=ON needs clang for libFuzzer: configure a separate build folder "
                      "with -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang (Debian's clang package)")
endif()

set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_executable(atoll-scene-fuzzer scene_fuzzer.cpp
  ${CMAKE_SOURCE_DIR}/core/scene/scene_file.cpp ${CMAKE_SOURCE_DIR}/core/plugin/plugin_id.cpp
  ${CMAKE_SOURCE_DIR}/core/util/printable.cpp)
target_include_directories(atoll-scene-fuzzer PRIVATE ${CMAKE_SOURCE_DIR}/core ${CMAKE_SOURCE_DIR}/sdk/include)
target_link_libraries(atoll-scene-fuzzer PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(atoll-scene-fuzzer PRIVATE ${fuzz_flags})
target_link_options(atoll-scene-fuzzer PRIVATE ${fuzz_flags})
