add_package_test(test_pose_pair test_pose_pair.cpp)

# make_pose_pair on bad input: a clear message naming the problem and exit code 1; one good run.
set(bad ${PROJECT_SOURCE_DIR}/data/bad_meshes)
set(out ${CMAKE_CURRENT_BINARY_DIR}/make_pose_pair)
set(outputs -o ${out}_target.off --ground-truth ${out}_truth.off)
set(hand ${CGAL_SAMPLE_MESH_DIR}/hand.off)
set(thumb "0.2,-0.25,0.25,0,-1,0,40")
add_tool_test(make_pose_pair_help make_pose_pair 0 "--ground-truth.*--bend.*--axis.*--band.*--remesh.*--labels.*--crop.*--seed" --help)
add_tool_test(make_pose_pair_missing_file make_pose_pair 1 "no such file" ${bad}/missing.off ${outputs} --bend ${thumb})
add_tool_test(make_pose_pair_empty_file make_pose_pair 1 "empty" ${bad}/empty.off ${outputs} --bend ${thumb})
add_tool_test(make_pose_pair_garbage_file make_pose_pair 1 "cannot be read" ${bad}/garbage.off ${outputs} --bend ${thumb})
add_tool_test(make_pose_pair_quad_face make_pose_pair 1 "only triangle meshes" ${bad}/quad.off ${outputs}
              --bend "0.5,0.5,0,1,0,0,30")
add_tool_test(make_pose_pair_nan_coordinate make_pose_pair 1 "non-finite|cannot be read" ${bad}/nan.off ${outputs}
              --bend "0,0,0,1,0,0,30")
add_tool_test(make_pose_pair_pinched_vertex make_pose_pair 1 "pinched.off: vertex 0 is pinched" ${bad}/pinched.off ${outputs}
              --bend "0,0,0,1,0,0,30")
add_tool_test(make_pose_pair_missing_output make_pose_pair 1 "missing -o" ${bad}/open_triangle.off
              --ground-truth ${out}_truth.off --bend ${thumb})
add_tool_test(make_pose_pair_missing_ground_truth make_pose_pair 1 "missing --ground-truth" ${bad}/open_triangle.off
              -o ${out}_target.off --bend ${thumb})
if(EXISTS ${hand})
  add_tool_test(make_pose_pair_no_bend make_pose_pair 1 "no --bend" ${hand} ${outputs})
  add_tool_test(make_pose_pair_bend_count make_pose_pair 1 "--bend expects 7 comma-separated numbers" ${hand} ${outputs}
                --bend "0.2,-0.25,0.25,0,-1,0")
  add_tool_test(make_pose_pair_bend_nan make_pose_pair 1 "--bend expects a finite number, got 'nan'" ${hand} ${outputs}
                --bend "0.2,-0.25,0.25,0,-1,0,nan")
  add_tool_test(make_pose_pair_bend_text make_pose_pair 1 "--bend expects a finite number" ${hand} ${outputs}
                --bend "0.2,-0.25,0.25,0,-1,0,forty")
  add_tool_test(make_pose_pair_axis_count make_pose_pair 1 "1 --axis for 2 --bend" ${hand} ${outputs}
                --bend ${thumb} --bend "0,0,-0.25,0,0,1,30" --axis 1,0,0)
  add_tool_test(make_pose_pair_empty_handle make_pose_pair 1 "bend 1: empty handle" ${hand} ${outputs}
                --bend "0.2,-0.39,0.25,0,-1,0,40")
  add_tool_test(make_pose_pair_outside make_pose_pair 1 "outside the mesh's bounding box" ${hand} ${outputs}
                --bend "2,0,0,1,0,0,40")
  add_tool_test(make_pose_pair_narrow_band make_pose_pair 1 "widen the band" ${hand} ${outputs}
                --bend ${thumb} --band 0.001)
  add_tool_test(make_pose_pair_crop_count make_pose_pair 1 "--crop expects 4 comma-separated numbers" ${hand} ${outputs}
                --bend ${thumb} --crop "0,0,0")
  add_tool_test(make_pose_pair_axis_parallel make_pose_pair 1 "bend 1: the axis is zero or parallel" ${hand} ${outputs}
                --bend ${thumb} --axis 0,2,0)
  add_tool_test(make_pose_pair_negative_remesh make_pose_pair 1 "remeshing edge length" ${hand} ${outputs}
                --bend ${thumb} --remesh -0.01)
  add_tool_test(make_pose_pair_bad_seed make_pose_pair 1 "--seed" ${hand} ${outputs} --bend ${thumb} --seed -3)
  add_tool_test(make_pose_pair_crop_everything make_pose_pair 1 "holds the whole mesh" ${hand} ${outputs}
                --bend ${thumb} --crop "0,0,0,5")
  add_tool_test(make_pose_pair_hand make_pose_pair 0 "bend 1: 40 degrees.*bend 2: 30 degrees.*target: .*open"
                ${hand} ${outputs} --bend ${thumb} --bend "0,0,-0.3,0,0,1,30" --band 0.08 --remesh 0.02
                --crop "0,0,-0.5,0.15" --labels ${out}_labels.txt --quiet)
endif()
