add_subdirectory(sky)
add_subdirectory(terrain)
