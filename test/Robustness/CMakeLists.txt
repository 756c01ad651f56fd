# The quick robustness table (scripts/robustness --quick, doc/Robustness.md): every tool over
# generated bad inputs and the small meshes of ../shared/data/meshes/robustness (skipped with a
# message when absent); each case must give a correct result or a clear refusal with exit 1.
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_FOUND)
  add_test(NAME robustness.quick_table
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/robustness --build ${CMAKE_BINARY_DIR}
                   --quick --timeout 300)
  set_tests_properties(robustness.quick_table PROPERTIES TIMEOUT 900)
else()
  message(STATUS "python3 not found: the robustness table test is not run")
endif()
