# Matching benchmark (doc/Surface_mesh_matching/benchmark.md); not part of the test suite.
add_package_executable(bench_matching bench_matching.cpp)
target_include_directories(bench_matching PRIVATE ${PROJECT_SOURCE_DIR}/examples/Surface_mesh_matching)
# The tools' mesh reading against CGAL's reader (doc/Robustness.md).
add_package_executable(bench_mesh_reading bench_mesh_reading.cpp)
# The one-sided distances on the precomputed grid against their exact forms (benchmark.md).
add_package_executable(bench_distance_grid bench_distance_grid.cpp)

# The reports are valid JSON, a mesh file name with quotes and a backslash escaped in them and
# read back as given (short runs on a small mesh; the reports of the distance grid and of the
# matching benchmark, on its hand pair with one prior, hold no file name).
if(BUILD_TESTING)
  set(escaped_name "${CMAKE_CURRENT_BINARY_DIR}/${JSON_ESCAPED_FILE_NAME}.off")
  file(COPY_FILE ${PROJECT_SOURCE_DIR}/data/matching/capsule.off "${escaped_name}")
  set(report ${CMAKE_CURRENT_BINARY_DIR}/bench_mesh_reading_report.json)
  add_tool_report_test(bench_mesh_reading_report_json bench_mesh_reading REPORT ${report} KEY meshes 0 name
                       EXPECTED "${escaped_name}" ARGS "${escaped_name}" --runs 1 -o ${report})
  add_tool_report_test(bench_distance_grid_report_json bench_distance_grid KEY 0 distance EXPECTED l2-one-sided
                       ARGS "${escaped_name}")
  set(report ${CMAKE_CURRENT_BINARY_DIR}/bench_matching_report.json)
  add_tool_report_test(bench_matching_report_json bench_matching REPORT ${report} KEY runs 2 levels 0 0
                       ARGS -o ${report} --cases hand --priors l2 --distances hausdorff --no-peer --no-scaling)
endif()
