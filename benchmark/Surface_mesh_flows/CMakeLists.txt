# Fairing benchmark (doc/Surface_mesh_flows/benchmark.md); not part of the test suite.
add_package_executable(bench_fairing bench_fairing.cpp)
# Sparse Cholesky benchmark (doc/Surface_mesh_flows/README.md, "Sparse Cholesky").
add_package_executable(bench_sparse_cholesky bench_sparse_cholesky.cpp)
# Self-intersection guard against PMP (doc/Surface_mesh_flows/README.md, "Self-intersections").
add_package_executable(bench_self_intersection_guard bench_self_intersection_guard.cpp)
