include(${PROJECT_SOURCE_DIR}/cmake/Isosurface_compression_dependencies.cmake)
if(TARGET draco::draco AND LIBLZMA_FOUND AND TARGET isocodec_nifti)
  add_package_executable(benchmark_isosurface_compression benchmark_isosurface_compression.cpp
                         Draco_peer.cpp)
  target_include_directories(benchmark_isosurface_compression PRIVATE
    ${PROJECT_SOURCE_DIR}/examples/Isosurface_compression
    ${PROJECT_SOURCE_DIR}/test/Isosurface_compression)
  target_link_libraries(benchmark_isosurface_compression PRIVATE draco::draco LibLZMA::LibLZMA
                        ZLIB::ZLIB isocodec_nifti)
  if(TARGET isocodec_openvdb)
    target_link_libraries(benchmark_isosurface_compression PRIVATE isocodec_openvdb)
  endif()
else()
  message(STATUS "Isosurface_compression benchmark not built: needs libdraco-dev, liblzma-dev, libnifti2-dev")
endif()
