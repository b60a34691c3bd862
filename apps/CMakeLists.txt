add_subdirectory(atoll)
