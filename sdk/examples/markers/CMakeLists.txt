# Entities in a third-party plugin, built against an installed Atoll SDK:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<atoll prefix> && cmake --build build
cmake_minimum_required(VERSION 3.20)
project(markers_plugin VERSION 1.0.0 LANGUAGES C CXX)

find_package(Atoll 0.1 CONFIG REQUIRED)

# build/atoll-plugins/com.example.markers.so; no shaders: markers are scissored clears.
atoll_add_plugin(NAME markers ID com.example.markers SOURCES markers.cpp)
target_compile_options(atoll_plugin_markers PRIVATE -Wall -Wextra -Werror)
