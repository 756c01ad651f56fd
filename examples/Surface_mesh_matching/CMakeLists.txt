add_package_executable(make_pose_pair make_pose_pair.cpp)
add_package_executable(match_meshes match_meshes.cpp)

# The manual's example programs, run as tests: each exits non-zero unless its result holds.
foreach(example matching_with_landmarks_example articulated_coarse_to_fine_example)
  add_package_executable(${example} ${example}.cpp)
  if(BUILD_TESTING)
    add_test(NAME Surface_mesh_matching.${example} COMMAND ${example} ${PROJECT_SOURCE_DIR}/data/matching/capsule.off)
  endif()
endforeach()
add_package_executable(label_free_matching_example label_free_matching_example.cpp)
if(BUILD_TESTING AND EXISTS ${CGAL_SAMPLE_MESH_DIR}/armadillo.off)
  add_test(NAME Surface_mesh_matching.label_free_matching_example
           COMMAND label_free_matching_example ${CGAL_SAMPLE_MESH_DIR}/armadillo.off)
endif()
