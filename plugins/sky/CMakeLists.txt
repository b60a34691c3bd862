atoll_add_plugin(NAME sky SOURCES sky.cpp SHADERS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/shaders
                 STRESS_CASES ${CMAKE_CURRENT_SOURCE_DIR}/stress.json LIBRARIES glm::glm)
