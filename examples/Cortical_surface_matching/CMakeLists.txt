include(${PROJECT_SOURCE_DIR}/cmake/Cortical_surface_io.cmake)
add_package_executable(match_cortex match_cortex.cpp)
target_link_libraries(match_cortex PRIVATE cortical_surface_io)
