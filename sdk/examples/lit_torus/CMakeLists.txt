# A lit, shadow-casting geometry plugin built against an installed Atoll SDK:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<atoll prefix> && cmake --build build
cmake_minimum_required(VERSION 3.20)
project(lit_torus_plugin VERSION 1.0.0 LANGUAGES C CXX)

find_package(Atoll 0.1 CONFIG REQUIRED)

atoll_add_plugin(NAME torus ID com.example.torus SOURCES torus.cpp SHADERS_DIR shaders)
target_compile_options(atoll_plugin_torus PRIVATE -Wall -Wextra -Werror)
