# Helpers used by the packages' examples/, test/ and benchmark/ subdirectories.

# add_package_executable(NAME SOURCES...): a tool, example or benchmark linked to the library
# (and to nlohmann's JSON library, which the reports are written with).
function(add_package_executable name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE deformable_shapes_volumetric deformable_shapes_data_paths
                        nlohmann_json::nlohmann_json)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/examples/common)
endfunction()

# add_package_test(NAME SOURCES...): a GoogleTest executable; each test case becomes a CTest test.
function(add_package_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE deformable_shapes_volumetric deformable_shapes_data_paths
                        GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/test/common
                             ${PROJECT_SOURCE_DIR}/examples/common)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 900)
endfunction()

# add_tool_test(NAME TOOL EXPECTED_EXIT MESSAGE_REGEX ARGS...): runs a tool and checks its exit
# code and message (bad-input handling of the command-line tools).
function(add_tool_test name tool expected_exit message)
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:${tool}> "-DARGS=${ARGN}"
                   -DEXPECTED_EXIT=${expected_exit} "-DEXPECTED_MESSAGE=${message}"
                   -P ${PROJECT_SOURCE_DIR}/cmake/Expect_tool_result.cmake)
endfunction()

# add_tool_report_test(NAME TOOL KEY PATH... [EXPECTED VALUE] [REPORT FILE] ARGS ARGS...): runs a
# tool (exit code 0) and checks that its JSON report (FILE, or standard output) parses and has
# a value at PATH (keys and array indices), the string VALUE when given.
function(add_tool_report_test name tool)
  cmake_parse_arguments(PARSE_ARGV 2 R "" "REPORT;EXPECTED" "KEY;ARGS")
  set(report "")
  if(DEFINED R_REPORT)
    set(report "-DREPORT=${R_REPORT}")
  endif()
  set(expected "")
  if(DEFINED R_EXPECTED)
    set(expected "-DEXPECTED=${R_EXPECTED}")
  endif()
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:${tool}> "-DARGS=${R_ARGS}" "-DKEY=${R_KEY}" ${report}
                   ${expected} -P ${PROJECT_SOURCE_DIR}/cmake/Expect_json_report.cmake)
endfunction()

# A file name with characters a JSON string must escape (quotes, a backslash), for copies of
# the test inputs that the report tests pass to the tools. Copy with file(COPY_FILE):
# configure_file takes the backslash for a directory separator.
set(JSON_ESCAPED_FILE_NAME "a \"quoted\" back\\slash name")

# add_package_fuzzer(NAME SOURCE SEEDS DIR [SECONDS N] [INCLUDES dirs...] [LIBRARIES flags...]):
# a libFuzzer target of the project's parsers, compiled with clang (whatever the project's
# compiler) under AddressSanitizer and UndefinedBehaviorSanitizer, and a test NAME that runs
# it for N seconds (default 10) on a corpus seeded with the files of DIR. Without clang it is
# skipped with a message. For long runs: build/test/<Package>/NAME -runs=1000000 CORPUS.
function(add_package_fuzzer name source)
  cmake_parse_arguments(F "" "SEEDS;SECONDS;TEST_NAME" "INCLUDES;LIBRARIES" ${ARGN})
  find_program(CLANGXX_PROGRAM NAMES clang++ clang++-16 clang++-15 clang++-14)
  if(NOT CLANGXX_PROGRAM)
    message(STATUS "clang++ not found: the fuzzer ${name} is not built")
    return()
  endif()
  if(NOT F_SECONDS)
    set(F_SECONDS 10)
  endif()
  if(NOT F_TEST_NAME)
    set(F_TEST_NAME ${name})
  endif()
  set(fuzzer ${CMAKE_CURRENT_BINARY_DIR}/${name})
  get_target_property(eigen_includes Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  set(include_flags -I${PROJECT_SOURCE_DIR}/include -I${eigen_includes})
  foreach(dir ${F_INCLUDES})
    list(APPEND include_flags -I${dir})
  endforeach()
  file(GLOB_RECURSE headers ${PROJECT_SOURCE_DIR}/include/*.h ${PROJECT_SOURCE_DIR}/examples/*.h)
  add_custom_command(OUTPUT ${fuzzer}
    COMMAND ${CLANGXX_PROGRAM} -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined
            -fno-sanitize-recover=undefined ${include_flags}
            ${CMAKE_CURRENT_SOURCE_DIR}/${source} -o ${fuzzer} ${F_LIBRARIES}
    DEPENDS ${source} ${headers}
    COMMENT "Building the fuzzer ${name} with clang")
  add_custom_target(${name} ALL DEPENDS ${fuzzer})
  add_test(NAME ${F_TEST_NAME} COMMAND ${CMAKE_COMMAND} -DFUZZER=${fuzzer} -DSEEDS=${F_SEEDS}
           -DDIR=${CMAKE_CURRENT_BINARY_DIR}/${name}_run -DSECONDS=${F_SECONDS}
           -P ${PROJECT_SOURCE_DIR}/cmake/Run_fuzzer.cmake)
endfunction()
