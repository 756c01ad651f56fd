add_package_executable(fair_mesh fair_mesh.cpp)
add_package_executable(implicit_fairing_example implicit_fairing_example.cpp)
if(BUILD_TESTING)  # the README's example program: it exits non-zero unless its result holds
  add_test(NAME Surface_mesh_flows.implicit_fairing_example
           COMMAND implicit_fairing_example ${PROJECT_SOURCE_DIR}/data/matching/capsule.off
                   ${CMAKE_CURRENT_BINARY_DIR}/faired_capsule.off)
endif()
