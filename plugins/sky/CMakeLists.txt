atoll_add_plugin(NAME sky SOURCES sky.cpp SHADERS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders
                 LIBRARIES glm::glm)
