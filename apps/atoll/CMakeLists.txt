add_executable(atoll main.cpp)
target_link_libraries(atoll PRIVATE Atoll::core)
install(TARGETS atoll RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
