add_package_executable(make_pose_pair make_pose_pair.cpp)
add_package_executable(match_meshes match_meshes.cpp)

# The manual's example programs, run as tests: each exits non-zero unless its result holds.
foreach(example matching_with_landmarks_example articulated_coarse_to_fine_example)
  add_package_executable(${example} ${example}.cpp)
  if(BUILD_TESTING)
    add_test(NAME Surface_mesh_matching.${example} COMMAND ${example} ${PROJECT_SOURCE_DIR}/data/matching/capsule.off)
  endif()
endforeach()
