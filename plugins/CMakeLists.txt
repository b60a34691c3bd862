add_subdirectory(sky)
add_subdirectory(terrain)
add_subdirectory(lighting)
add_subdirectory(primitives)
