# Matching benchmark (doc/Surface_mesh_matching/benchmark.md); not part of the test suite.
add_package_executable(bench_matching bench_matching.cpp)
target_include_directories(bench_matching PRIVATE ${PROJECT_SOURCE_DIR}/examples/Surface_mesh_matching)
# The tools' mesh reading against CGAL's reader (doc/Robustness.md).
add_package_executable(bench_mesh_reading bench_mesh_reading.cpp)
# The one-sided distances on the precomputed grid against their exact forms (benchmark.md).
add_package_executable(bench_distance_grid bench_distance_grid.cpp)
