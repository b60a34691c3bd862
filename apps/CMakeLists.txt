add_subdirectory(atoll)
add_subdirectory(atoll-viewer)
