# The host library. Sources are gathered per responsibility folder.
file(GLOB ATOLL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
add_library(atoll_core STATIC ${ATOLL_CORE_SOURCES})
add_library(Atoll::core ALIAS atoll_core)
target_include_directories(atoll_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
target_link_libraries(atoll_core
  PUBLIC Atoll::sdk glm::glm nlohmann_json::nlohmann_json atoll_glad
  PRIVATE glfw Boost::filesystem PkgConfig::OIIO Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(atoll_core PRIVATE
  ATOLL_PLUGIN_RELATIVE_DIR="${ATOLL_PLUGIN_INSTALL_DIR}"
  ATOLL_SHADER_RELATIVE_DIR="${ATOLL_SHADER_INSTALL_DIR}"
  BOOST_DLL_USE_STD_FS)
