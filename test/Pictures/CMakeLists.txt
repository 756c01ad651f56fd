# The manuals' pictures and the benchmark plots: scripts/make_pictures --help; each
# benchmark's make_report.py writing its tables and plots from the committed JSON, and
# make_pictures drawing the fairing and isosurface pictures from the built tools
# (check_pictures.py; reported as skipped when matplotlib is not installed).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_FOUND)
  add_test(NAME pictures.make_pictures_help
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/make_pictures --help)
  set_tests_properties(pictures.make_pictures_help PROPERTIES PASS_REGULAR_EXPRESSION "--build")
  add_test(NAME pictures.plots_and_pictures
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_pictures.py --build ${CMAKE_BINARY_DIR}/bin)
  set_tests_properties(pictures.plots_and_pictures PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
else()
  message(STATUS "python3 not found: the picture and benchmark-plot checks are not run")
endif()
