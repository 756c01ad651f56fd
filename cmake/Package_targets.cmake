# Helpers used by the packages' examples/, test/ and benchmark/ subdirectories.

# add_package_executable(NAME SOURCES...): a tool, example or benchmark linked to the library.
function(add_package_executable name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE deformable_shapes_volumetric deformable_shapes_data_paths)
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
