# atoll-viewer: the host in a GLFW window with Dear ImGui panels built from plugin parameters.
# Debian's libimgui-dev ships the core library but only the sources of its backends.
pkg_check_modules(IMGUI IMPORTED_TARGET imgui)
set(IMGUI_BACKEND_DIR /usr/share/doc/libimgui-dev/examples/backends CACHE PATH
    "Folder holding imgui_impl_glfw.cpp and imgui_impl_opengl3.cpp")
if(NOT IMGUI_FOUND OR NOT EXISTS ${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
  message(WARNING "atoll-viewer is not built: it needs Dear ImGui (apt install libimgui-dev) "
                  "with its backend sources in IMGUI_BACKEND_DIR (${IMGUI_BACKEND_DIR})")
  return()
endif()

# The OpenGL3 backend resolves GL through the host's glad instead of its own loader.
add_library(atoll_imgui_backends STATIC ${IMGUI_BACKEND_DIR}/imgui_impl_glfw.cpp
                                        ${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
target_include_directories(atoll_imgui_backends PUBLIC /usr/include/imgui/backends)
target_compile_definitions(atoll_imgui_backends PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(atoll_imgui_backends PRIVATE -w -include glad/gl.h)
target_link_libraries(atoll_imgui_backends PUBLIC PkgConfig::IMGUI glfw atoll_glad)

add_executable(atoll-viewer main.cpp options.cpp viewer.cpp panels.cpp camera_control.cpp
                            presenter.cpp file_watch.cpp plugin_reload.cpp input_queue.cpp journal.cpp)
find_package(CLI11 CONFIG REQUIRED)
target_link_libraries(atoll-viewer PRIVATE Atoll::core atoll_imgui_backends glfw atoll_command_line)
target_compile_definitions(atoll-viewer PRIVATE ATOLL_VERSION="${Atoll_VERSION}")
install(TARGETS atoll-viewer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
