include(${PROJECT_SOURCE_DIR}/cmake/Cortical_surface_io.cmake)
add_package_test(test_cortical_surface_matching test_cortical_io.cpp test_cortical_matching.cpp)
target_link_libraries(test_cortical_surface_matching PRIVATE cortical_surface_io)

# libFuzzer target of the parsers, run for a bounded time as a test.
add_package_fuzzer(fuzz_cortical_parsers fuzz_parsers.cpp TEST_NAME cortical_io.fuzz_parsers SECONDS 20
                   SEEDS ${PROJECT_SOURCE_DIR}/data/cortex/fuzz_seeds
                   INCLUDES ${GIFTIIO_INCLUDE_DIR} ${NIFTI1_IO_INCLUDE_DIR} LIBRARIES -lexpat -lz)

# match_cortex on bad input: a clear message and exit code 1.
set(bad ${PROJECT_SOURCE_DIR}/data/bad_meshes)
set(cm ${PROJECT_SOURCE_DIR}/data/cortical_matching)
set(tri ${bad}/open_triangle.off)
set(out ${CMAKE_CURRENT_BINARY_DIR}/match_cortex_out.off)
add_tool_test(match_cortex_help match_cortex 0 "--curves-from-labels" --help)
add_tool_test(match_cortex_one_input match_cortex 1 "expected TEMPLATE and SUBJECT" ${tri} -o ${out})
add_tool_test(match_cortex_label_count match_cortex 1 "holds 2 labels but the surface has 3 vertices"
              ${tri} ${tri} -o ${out} --template-labels ${bad}/two_labels.txt --subject-labels ${cm}/three_labels.txt)
add_tool_test(match_cortex_unknown_label_pair match_cortex 1 "label 5 does not occur"
              ${tri} ${tri} -o ${out} --template-labels ${cm}/three_labels.txt --subject-labels ${cm}/three_labels.txt
              --curves-from-labels 1:5)
add_tool_test(match_cortex_bad_label_pair_syntax match_cortex 1 "is not a label pair"
              ${tri} ${tri} -o ${out} --template-labels ${cm}/three_labels.txt --subject-labels ${cm}/three_labels.txt
              --curves-from-labels 1-2)
add_tool_test(match_cortex_pairs_without_labels match_cortex 1 "needs --template-labels and --subject-labels"
              ${tri} ${tri} -o ${out} --curves-from-labels 1:2)
add_tool_test(match_cortex_malformed_curves match_cortex 1 "line 1: 'x' is not an integer"
              ${tri} ${tri} -o ${out} --template-curves ${cm}/one_curve.txt --subject-curves ${cm}/malformed_curve.txt)
add_tool_test(match_cortex_curve_count match_cortex 1 "has 1 curves but .* has 2"
              ${tri} ${tri} -o ${out} --template-curves ${cm}/one_curve.txt --subject-curves ${cm}/two_curves.txt)
add_tool_test(match_cortex_curve_vertex_out_of_range match_cortex 1 "vertex 7 does not exist"
              ${tri} ${tri} -o ${out} --template-curves ${cm}/one_curve.txt --subject-curves ${cm}/bad_vertex_curve.txt)
add_tool_test(match_cortex_missing_curves match_cortex 1 "cannot open"
              ${tri} ${tri} -o ${out} --template-curves ${cm}/missing.txt --subject-curves ${cm}/one_curve.txt)
add_tool_test(match_cortex_half_curves match_cortex 1 "go together" ${tri} ${tri} -o ${out} --template-curves ${cm}/one_curve.txt)
# --first-vertices keeps one "hemisphere" (the octahedron, vertices 0-5) of a two-part file
set(hemispheres ${cm}/two_hemispheres.off)
add_tool_test(match_cortex_first_vertices match_cortex 0 "subject_vertices.: 6,"
              ${hemispheres} ${hemispheres} -o ${out} --first-vertices 6 --template-first-vertices 6 --quiet)
# The report is valid JSON, a file name with quotes and a backslash escaped in it and read back as given.
set(escaped_name "${CMAKE_CURRENT_BINARY_DIR}/${JSON_ESCAPED_FILE_NAME}.off")
file(COPY_FILE ${hemispheres} "${escaped_name}")
set(report ${CMAKE_CURRENT_BINARY_DIR}/match_cortex_report.json)
add_tool_report_test(match_cortex_report_json match_cortex REPORT ${report} KEY subject EXPECTED "${escaped_name}"
                     ARGS ${hemispheres} "${escaped_name}" -o ${out} --first-vertices 6 --template-first-vertices 6
                          --report ${report} --quiet)
add_tool_test(match_cortex_first_vertices_straddling match_cortex 1 "face 8 joins vertices below and above 7"
              ${hemispheres} ${hemispheres} -o ${out} --first-vertices 7)
add_tool_test(match_cortex_first_vertices_too_many match_cortex 1 "11 vertices asked of a surface of 10"
              ${hemispheres} ${hemispheres} -o ${out} --template-first-vertices 11)
add_tool_test(match_cortex_bad_volume_control match_cortex 1 "must be in .0, 1." ${tri} ${tri} -o ${out} --volume-control 2)
add_tool_test(match_cortex_negative_level_iterations match_cortex 1 "--level-iterations must be >= 0"
              ${tri} ${tri} -o ${out} --level-iterations -1)
add_tool_test(match_cortex_zero_smoothness match_cortex 1 "--smoothness must be positive"
              ${tri} ${tri} -o ${out} --smoothness 0)
add_tool_test(match_cortex_transfer_to_subject_without_labels match_cortex 1 "--transfer-to-subject needs --template-labels"
              ${tri} ${tri} -o ${out} --transfer-to-subject ${CMAKE_CURRENT_BINARY_DIR}/to_subject.txt)
