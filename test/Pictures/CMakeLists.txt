# The manuals' pictures and the benchmark plots: scripts/make_pictures --help, and each
# benchmark's make_report.py writing its tables and plots from the committed JSON
# (check_benchmark_plots.py; reported as skipped when matplotlib is not installed).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_FOUND)
  add_test(NAME pictures.make_pictures_help
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/make_pictures --help)
  set_tests_properties(pictures.make_pictures_help PROPERTIES PASS_REGULAR_EXPRESSION "--build")
  add_test(NAME pictures.benchmark_plots
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_benchmark_plots.py)
  set_tests_properties(pictures.benchmark_plots PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
else()
  message(STATUS "python3 not found: the picture and benchmark-plot checks are not run")
endif()
