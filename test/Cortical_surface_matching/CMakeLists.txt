include(${PROJECT_SOURCE_DIR}/cmake/Cortical_surface_io.cmake)
add_package_test(test_cortical_surface_matching test_cortical_io.cpp)
target_link_libraries(test_cortical_surface_matching PRIVATE cortical_surface_io)

# libFuzzer target of the parsers, compiled with clang and run for a bounded time as a test.
find_program(CLANGXX_PROGRAM NAMES clang++ clang++-16 clang++-15 clang++-14)
if(CLANGXX_PROGRAM)
  set(fuzzer ${CMAKE_CURRENT_BINARY_DIR}/fuzz_cortical_parsers)
  get_target_property(eigen_includes Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  file(GLOB_RECURSE io_headers ${PROJECT_SOURCE_DIR}/include/CGAL/Cortical_surface_matching/IO/*.h)
  add_custom_command(OUTPUT ${fuzzer}
    COMMAND ${CLANGXX_PROGRAM} -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined
            -fno-sanitize-recover=undefined -I${PROJECT_SOURCE_DIR}/include
            -I${eigen_includes} -I${GIFTIIO_INCLUDE_DIR} -I${NIFTI1_IO_INCLUDE_DIR}
            ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_parsers.cpp -o ${fuzzer} -lexpat -lz
    DEPENDS fuzz_parsers.cpp ${io_headers}
    COMMENT "Building the cortical parser fuzzer with clang")
  add_custom_target(fuzz_cortical_parsers ALL DEPENDS ${fuzzer})
  add_test(NAME cortical_io.fuzz_parsers COMMAND ${CMAKE_COMMAND} -DFUZZER=${fuzzer}
           -DSEEDS=${PROJECT_SOURCE_DIR}/data/cortex/fuzz_seeds -DDIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz
           -DSECONDS=20 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
else()
  message(STATUS "clang++ not found: the cortical parser fuzzer is not built")
endif()
