add_package_test(test_surface_mesh_flows
  test_operators.cpp
  test_priors.cpp
  test_flows.cpp)

# fair_mesh on bad input: a clear message naming the problem and exit code 1.
set(bad ${PROJECT_SOURCE_DIR}/data/bad_meshes)
set(out ${CMAKE_CURRENT_BINARY_DIR}/fair_mesh_out.off)
add_tool_test(fair_mesh_empty_file fair_mesh 1 "empty" ${bad}/empty.off -o ${out})
add_tool_test(fair_mesh_missing_file fair_mesh 1 "no such file" ${bad}/missing.off -o ${out})
add_tool_test(fair_mesh_garbage_file fair_mesh 1 "cannot be read" ${bad}/garbage.off -o ${out})
add_tool_test(fair_mesh_truncated_file fair_mesh 1 "cannot be read|bytes can hold .truncated" ${bad}/truncated.off -o ${out})
add_tool_test(fair_mesh_quad_face fair_mesh 1 "only triangle meshes" ${bad}/quad.off -o ${out})
add_tool_test(fair_mesh_nan_coordinate fair_mesh 1 "non-finite|cannot be read" ${bad}/nan.off -o ${out})
# The artefacts read_mesh repairs with the vertex indexing kept, each with its warning, and
# what it refuses (an edge of three faces, a pinched vertex: separating them renumbers vertices).
add_tool_test(fair_mesh_zero_area_face fair_mesh 0 "volume_after.*warning: .*zero_area.off: found 1 zero-area faces; moved 1 vertices"
              ${bad}/zero_area.off -o ${out})
add_tool_test(fair_mesh_coincident_vertices fair_mesh 0 "volume_after.*found 2 zero-area faces; moved 1 vertices"
              ${bad}/coincident_vertices.off -o ${out})
add_tool_test(fair_mesh_reversed_face fair_mesh 0 "volume_after.*warning: .*reversed_face.off: reversed 1 faces oriented against their neighbours"
              ${bad}/reversed_face.off -o ${out} --volume-control 1e-6)
add_tool_test(fair_mesh_fin fair_mesh 1 "fin.off: an edge has more than two faces .the first joins vertices 0 and 1."
              ${bad}/fin.off -o ${out})
add_tool_test(fair_mesh_pinched_vertex fair_mesh 1 "pinched.off: vertex 0 is pinched" ${bad}/pinched.off -o ${out})
add_tool_test(fair_mesh_open_with_volume_control fair_mesh 1 "open" ${bad}/open_triangle.off
              -o ${out} --volume-control 1e-6)
add_tool_test(fair_mesh_bad_option_value fair_mesh 1 "finite number" ${bad}/open_triangle.off
              -o ${out} --time-step abc)
add_tool_test(fair_mesh_unknown_option fair_mesh 1 "unknown option" ${bad}/open_triangle.off
              -o ${out} --frobnicate)
add_tool_test(fair_mesh_missing_output fair_mesh 1 "missing -o" ${bad}/open_triangle.off)
add_tool_test(fair_mesh_help fair_mesh 0 "--volume-control" --help)
add_tool_test(fair_mesh_open_mesh_plain fair_mesh 0 "volume_after" ${bad}/open_triangle.off -o ${out})
# The report on standard output is valid JSON, a file name with quotes and a backslash escaped in
# it and read back as given.
set(escaped_name "${CMAKE_CURRENT_BINARY_DIR}/${JSON_ESCAPED_FILE_NAME}.off")
file(COPY_FILE ${bad}/open_triangle.off "${escaped_name}")
add_tool_report_test(fair_mesh_report_json fair_mesh KEY input EXPECTED "${escaped_name}"
                     ARGS "${escaped_name}" -o ${out} --quiet)
# A report that cannot be written: exit code 2, the path and the reason.
add_tool_test(fair_mesh_unwritable_report fair_mesh 2 "cannot write .*no_such_directory/report.json .No such file or directory."
              ${bad}/open_triangle.off -o ${out} --report ${CMAKE_CURRENT_BINARY_DIR}/no_such_directory/report.json --quiet)
# A fairing that stalls (CGAL's bull: a thin feature collapses after a few steps) writes its last
# accepted state with a warning and exits 0. Unguarded, it has by then made thousands of face
# pairs intersect; the default guard shortens those steps instead: none is created.
add_tool_test(fair_mesh_stalled_fairing_writes_last_state fair_mesh 0
              "\"self_intersections_created\": [1-9][0-9]*,.*stalled after [1-9] of 10 steps"
              ${CGAL_SAMPLE_MESH_DIR}/bull.off -o ${out} --quiet --allow-self-intersections)
add_tool_test(fair_mesh_creates_no_self_intersection fair_mesh 0
              "\"status\": \"max_iterations\".*\"self_intersection_tests\": \"on\",.*\"self_intersections_created\": 0,"
              ${CGAL_SAMPLE_MESH_DIR}/bull.off -o ${out} --quiet)
# Counts no file of that size can hold: refused before CGAL's reader allocates for them.
add_tool_test(fair_mesh_huge_counts fair_mesh 1 "declares 2000000000 vertices and 1 faces, more than its" ${bad}/huge_counts.off -o ${out})
add_tool_test(fair_mesh_huge_face_degree fair_mesh 1 "line 6: face 0 declares 2000000000 vertices" ${bad}/huge_face_degree.off -o ${out})
# Open meshes are faired with their boundary kept (CGAL's open cube has a vertex on no face;
# the tetrahedron pierced by a triangle has an open component).
set(robustness ${SHARED_DATA_DIR}/meshes/robustness)
if(EXISTS ${robustness})
  foreach(mesh cube-ouvert elephant-with-holes tetra_intersected_by_triangle)
    add_tool_test(fair_mesh_open_${mesh} fair_mesh 0 "\"boundary\": \"kept\"" ${robustness}/${mesh}.off -o ${out} --quiet)
  endforeach()
else()
  message(STATUS "${robustness} absent: the fair_mesh tests on CGAL's open meshes are skipped")
endif()
