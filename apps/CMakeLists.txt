add_subdirectory(atoll)
add_subdirectory(atoll-test-host)
add_subdirectory(atoll-viewer)
