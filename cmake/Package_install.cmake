# Install rules and the CMake package config: `cmake --install build --prefix P` puts the
# headers under P/include and the config under P/lib/cmake/Deformable_shape_analysis, so that a
# downstream project's find_package(Deformable_shape_analysis CONFIG REQUIRED) gives the
# interface target Deformable_shape_analysis::Deformable_shape_analysis (CGAL, Eigen and, when
# the library was configured with them, TBB and CHOLMOD), and COMPONENTS Volumetric gives
# Deformable_shape_analysis::Volumetric (the volumetric prior, which adds TetGen).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(package_config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/Deformable_shape_analysis)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS deformable_shapes deformable_shapes_volumetric EXPORT Deformable_shape_analysis_targets)
install(EXPORT Deformable_shape_analysis_targets NAMESPACE Deformable_shape_analysis::
        FILE Deformable_shape_analysis_targets.cmake DESTINATION ${package_config_dir})
set(DEFORMABLE_SHAPES_WITH_TBB ${TBB_FOUND})
set(DEFORMABLE_SHAPES_WITH_CHOLMOD ${CHOLMOD_FOUND})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/Deformable_shape_analysisConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/Deformable_shape_analysisConfig.cmake
                              INSTALL_DESTINATION ${package_config_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/Deformable_shape_analysisConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/Deformable_shape_analysisConfig.cmake
              ${PROJECT_BINARY_DIR}/Deformable_shape_analysisConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindTetGen.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindCHOLMOD.cmake
        DESTINATION ${package_config_dir})
