# The installed package: `cmake --install` into a temporary prefix, then a downstream project
# finds it with find_package(Deformable_shape_analysis CONFIG REQUIRED COMPONENTS Volumetric),
# builds against the installed headers only, and runs.
add_test(NAME package_install_and_downstream_build
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/downstream
                 -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/downstream -DCXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_build.cmake)
set_tests_properties(package_install_and_downstream_build PROPERTIES TIMEOUT 900)
