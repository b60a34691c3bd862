# The loading path (tinygltf + our checks) is CPU-only, in its own library, so the unit tests and
# the fuzzer use exactly what the plugin uses.
# Compressed meshes decode through Debian's libdraco and libmeshoptimizer.
find_package(draco REQUIRED)
find_package(meshoptimizer REQUIRED)
add_library(atoll_models_gltf STATIC gltf_model.cpp gltf_compressed.cpp)
set_target_properties(atoll_models_gltf PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(atoll_models_gltf PUBLIC glm::glm PRIVATE draco::draco meshoptimizer::meshoptimizer nlohmann_json::nlohmann_json)

atoll_add_plugin(NAME models SOURCES models.cpp SHADERS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders
                 STRESS_CASES ${CMAKE_CURRENT_SOURCE_DIR}/stress.json
                 LIBRARIES glm::glm atoll_models_gltf)

if(ATOLL_BUILD_TESTS)
  atoll_add_plugin_tests(NAME models LIBRARIES atoll_models_gltf meshoptimizer::meshoptimizer
                         DEPENDS atoll_plugin_lighting atoll_plugin_primitives test_plugin_org_atoll_test_clear)
  # Writes tests/data/BoxTextured_meshopt.gltf with meshoptimizer's encoders (run by hand).
  add_executable(atoll-models-make-meshopt tests/data/make_meshopt.cpp)
  target_link_libraries(atoll-models-make-meshopt PRIVATE meshoptimizer::meshoptimizer nlohmann_json::nlohmann_json)
endif()

# libFuzzer on the loading path (plugins/models/fuzz/run.sh; ATOLL_FUZZ=ON needs clang, see
# tests/fuzz/CMakeLists.txt). It compiles gltf_model.cpp and the host's image reading (linked in
# instead of loaded as a module) itself, instrumented, so embedded images are decoded as the
# host decodes them.
if(ATOLL_FUZZ)
  set(models_fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_executable(atoll-gltf-fuzzer fuzz/gltf_fuzzer.cpp gltf_model.cpp gltf_compressed.cpp ${CMAKE_SOURCE_DIR}/core/image/image_file.cpp
                 ${CMAKE_SOURCE_DIR}/core/image/module/oiio_module.cpp ${CMAKE_SOURCE_DIR}/core/util/printable.cpp)
  target_include_directories(atoll-gltf-fuzzer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/core)
  target_link_libraries(atoll-gltf-fuzzer PRIVATE glm::glm PkgConfig::OIIO draco::draco meshoptimizer::meshoptimizer nlohmann_json::nlohmann_json)
  target_compile_options(atoll-gltf-fuzzer PRIVATE ${models_fuzz_flags})
  target_link_options(atoll-gltf-fuzzer PRIVATE ${models_fuzz_flags})
endif()

# Load time of the compressed copies against the plain file (the README's numbers).
if(ATOLL_BUILD_TESTS AND ATOLL_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(atoll-models-benchmark bench/DecodeBenchmark.cpp)
  target_include_directories(atoll-models-benchmark PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(atoll-models-benchmark PRIVATE atoll_models_gltf benchmark::benchmark)
  target_compile_definitions(atoll-models-benchmark PRIVATE ATOLL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
