add_subdirectory(sky)
