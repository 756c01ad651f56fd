include(${PROJECT_SOURCE_DIR}/cmake/Isosurface_compression_dependencies.cmake)
add_package_test(test_isosurface_compression
  test_isosurface_compression.cpp test_time_varying.cpp)
target_link_libraries(test_isosurface_compression PRIVATE ZLIB::ZLIB)
target_include_directories(test_isosurface_compression PRIVATE
  ${PROJECT_SOURCE_DIR}/examples/Isosurface_compression)
if(TARGET isocodec_nifti)
  target_link_libraries(test_isosurface_compression PRIVATE isocodec_nifti)
endif()

# The tool end to end and on bad input (exit code 1 with a message, never a crash).
add_test(NAME isocodec.tool COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:isocodec>
         -DDIR=${CMAKE_CURRENT_BINARY_DIR}/tool_test -DSHARED=${SHARED_DATA_DIR}
         "-DESCAPED_NAME=${JSON_ESCAPED_FILE_NAME}" -P ${CMAKE_CURRENT_SOURCE_DIR}/tool_test.cmake)

# libFuzzer target of the decoder, compiled with clang (whatever the project's compiler) and
# run for a bounded time as a test.
find_program(CLANGXX_PROGRAM NAMES clang++ clang++-16 clang++-15 clang++-14)
if(CLANGXX_PROGRAM)
  set(fuzzer ${CMAKE_CURRENT_BINARY_DIR}/fuzz_decoder)
  get_target_property(eigen_includes Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  file(GLOB_RECURSE codec_headers ${PROJECT_SOURCE_DIR}/include/CGAL/Isosurface_compression/*.h)
  add_custom_command(OUTPUT ${fuzzer}
    COMMAND ${CLANGXX_PROGRAM} -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined
            -fno-sanitize-recover=undefined -I${PROJECT_SOURCE_DIR}/include
            -I${eigen_includes} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_decoder.cpp -o ${fuzzer} -lz
            -lgmp
    DEPENDS fuzz_decoder.cpp ${codec_headers}
    COMMENT "Building the decoder fuzzer with clang")
  add_custom_target(fuzz_decoder ALL DEPENDS ${fuzzer})
  add_test(NAME isocodec.fuzz_decoder COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:isocodec>
           -DFUZZER=${fuzzer} -DDIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz -DSECONDS=20
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
else()
  message(STATUS "clang++ not found: the decoder fuzzer is not built")
endif()

# libFuzzer target of isocodec's MetaImage header and compressed-data reader.
add_package_fuzzer(fuzz_metaimage fuzz_metaimage.cpp TEST_NAME isocodec.fuzz_metaimage
                   SEEDS ${PROJECT_SOURCE_DIR}/data/fuzz_seeds/metaimage
                   INCLUDES ${PROJECT_SOURCE_DIR}/examples/common ${PROJECT_SOURCE_DIR}/examples/Isosurface_compression
                   LIBRARIES -lz -lgmp)
