# Fairing benchmark (doc/Surface_mesh_flows/benchmark.md); not part of the test suite.
add_package_executable(bench_fairing bench_fairing.cpp)
# Sparse Cholesky benchmark (doc/Surface_mesh_flows/README.md, "Sparse Cholesky").
add_package_executable(bench_sparse_cholesky bench_sparse_cholesky.cpp)
# Self-intersection guard against PMP (doc/Surface_mesh_flows/README.md, "Self-intersections").
add_package_executable(bench_self_intersection_guard bench_self_intersection_guard.cpp)

# The reports are valid JSON, a mesh file name with quotes and a backslash escaped in them and
# read back as given (short runs on a small closed mesh).
if(BUILD_TESTING)
  set(escaped_name "${CMAKE_CURRENT_BINARY_DIR}/${JSON_ESCAPED_FILE_NAME}.off")
  file(COPY_FILE ${PROJECT_SOURCE_DIR}/data/matching/capsule.off "${escaped_name}")
  set(report ${CMAKE_CURRENT_BINARY_DIR}/bench_fairing_report.json)
  add_tool_report_test(bench_fairing_report_json bench_fairing REPORT ${report} KEY meshes 0 name
                       EXPECTED "${escaped_name}"
                       ARGS "${escaped_name}" --target 0.8 --defaults-meshes "${escaped_name}" -o ${report})
  set(report ${CMAKE_CURRENT_BINARY_DIR}/bench_sparse_cholesky_report.json)
  add_tool_report_test(bench_sparse_cholesky_report_json bench_sparse_cholesky REPORT ${report} KEY rows 0 mesh
                       EXPECTED "${escaped_name}" ARGS --mesh "${escaped_name}" -o ${report})
endif()
