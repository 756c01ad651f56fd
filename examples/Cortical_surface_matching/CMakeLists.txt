include(${PROJECT_SOURCE_DIR}/cmake/Cortical_surface_io.cmake)
add_package_executable(match_cortex match_cortex.cpp)
target_link_libraries(match_cortex PRIVATE cortical_surface_io)

# The manual's example program, run as a test: it exits non-zero unless the Dice rose above 0.95.
add_package_executable(cortical_matching_example cortical_matching_example.cpp)
if(BUILD_TESTING)
  add_test(NAME Cortical_surface_matching.cortical_matching_example COMMAND cortical_matching_example)
endif()
