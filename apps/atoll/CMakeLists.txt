add_executable(atoll main.cpp cli.cpp commands/inspect.cpp commands/sweep.cpp commands/bench.cpp
                     commands/stress.cpp)
target_include_directories(atoll PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(atoll PRIVATE Atoll::core)
install(TARGETS atoll RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
