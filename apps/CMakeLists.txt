# The programs' shared command-line pieces (apps/common), header-only over CLI11.
find_package(CLI11 CONFIG REQUIRED)
add_library(atoll_command_line INTERFACE)
target_include_directories(atoll_command_line INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(atoll_command_line INTERFACE CLI11::CLI11 Atoll::sdk)

add_subdirectory(atoll)
add_subdirectory(atoll-test-host)
add_subdirectory(atoll-viewer)
