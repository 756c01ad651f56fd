# Fairing benchmark (doc/Surface_mesh_flows/benchmark.md); not part of the test suite.
add_package_executable(bench_fairing bench_fairing.cpp)
# Sparse Cholesky benchmark (doc/Surface_mesh_flows/README.md, "Sparse Cholesky").
add_package_executable(bench_sparse_cholesky bench_sparse_cholesky.cpp)
