add_package_test(test_surface_mesh_flows
  test_operators.cpp
  test_priors.cpp
  test_flows.cpp)
