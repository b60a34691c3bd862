# The host library. Sources are gathered per responsibility folder.
file(GLOB ATOLL_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cpp)
add_library(atoll_core STATIC ${ATOLL_CORE_SOURCES})
add_library(Atoll::core ALIAS atoll_core)
target_include_directories(atoll_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR})
target_link_libraries(atoll_core
  PUBLIC Atoll::sdk glm::glm nlohmann_json::nlohmann_json atoll_glad
  PRIVATE glfw Boost::filesystem Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(atoll_core PRIVATE
  ATOLL_PLUGIN_RELATIVE_DIR="${ATOLL_PLUGIN_INSTALL_DIR}"
  ATOLL_SHADER_RELATIVE_DIR="${ATOLL_SHADER_INSTALL_DIR}"
  ATOLL_IMAGE_MODULE_RELATIVE_DIR="${CMAKE_INSTALL_LIBDIR}/atoll"
  BOOST_DLL_USE_STD_FS)

# OpenImageIO lives in a module the host loads on first use (image/image_module.hpp), next to
# the plugin folder in the build tree and the install alike.
add_library(atoll_image_oiio MODULE image/module/oiio_module.cpp util/printable.cpp)
target_include_directories(atoll_image_oiio PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(atoll_image_oiio PRIVATE PkgConfig::OIIO)
set_target_properties(atoll_image_oiio PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/atoll)
add_dependencies(atoll_core atoll_image_oiio)
install(TARGETS atoll_image_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/atoll)
