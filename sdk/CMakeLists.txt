add_library(atoll_sdk INTERFACE)
add_library(Atoll::sdk ALIAS atoll_sdk)
target_include_directories(atoll_sdk INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(atoll_sdk INTERFACE cxx_std_17)
install(DIRECTORY include/atoll DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
