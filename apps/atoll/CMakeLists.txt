add_executable(atoll main.cpp cli.cpp commands/inspect.cpp commands/sweep.cpp commands/bench.cpp
                     commands/stress.cpp commands/compare.cpp
                     commands/report.cpp commands/graph.cpp)
target_include_directories(atoll PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
find_package(CLI11 CONFIG REQUIRED)
target_link_libraries(atoll PRIVATE Atoll::core atoll_command_line)
target_compile_definitions(atoll PRIVATE ATOLL_VERSION="${Atoll_VERSION}")
install(TARGETS atoll RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
