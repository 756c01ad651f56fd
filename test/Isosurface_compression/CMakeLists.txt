include(${PROJECT_SOURCE_DIR}/cmake/Isosurface_compression_dependencies.cmake)
add_package_test(test_isosurface_compression
  test_isosurface_compression.cpp)
target_link_libraries(test_isosurface_compression PRIVATE ZLIB::ZLIB)
target_include_directories(test_isosurface_compression PRIVATE
  ${PROJECT_SOURCE_DIR}/examples/Isosurface_compression)
if(TARGET isocodec_nifti)
  target_link_libraries(test_isosurface_compression PRIVATE isocodec_nifti)
endif()

# The tool end to end and on bad input (exit code 1 with a message, never a crash).
add_test(NAME isocodec.tool COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:isocodec>
         -DDIR=${CMAKE_CURRENT_BINARY_DIR}/tool_test -DSHARED=${SHARED_DATA_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/tool_test.cmake)
