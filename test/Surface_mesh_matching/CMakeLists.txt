add_package_test(test_surface_mesh_matching test_distances.cpp test_matching.cpp test_motion_segmentation.cpp test_spectral_start.cpp
                 test_vertex_files.cpp)

# libFuzzer target of the label, landmark, part-tree and curve readers, run briefly as a test.
add_package_fuzzer(fuzz_vertex_files fuzz_vertex_files.cpp TEST_NAME matching_io.fuzz_vertex_files
                   SEEDS ${PROJECT_SOURCE_DIR}/data/fuzz_seeds/vertex_files)

# match_meshes on bad input: a clear message and exit code 1.
set(bad ${PROJECT_SOURCE_DIR}/data/bad_meshes)
set(good ${PROJECT_SOURCE_DIR}/data/bad_meshes/open_triangle.off)
set(out ${CMAKE_CURRENT_BINARY_DIR}/match_out.off)
add_tool_test(match_meshes_help match_meshes 0 "--segmentation" --help)
add_tool_test(match_meshes_empty_template match_meshes 1 "empty" ${bad}/empty.off ${good} -o ${out})
add_tool_test(match_meshes_garbage_target match_meshes 1 "cannot be read" ${good} ${bad}/garbage.off -o ${out})
add_tool_test(match_meshes_quad_template match_meshes 1 "only triangle meshes" ${bad}/quad.off ${good} -o ${out})
# Repaired on reading (warnings), matched onto themselves with a finite distance; a fin refused.
add_tool_test(match_meshes_coincident_vertices match_meshes 0 "hausdorff_final.: [0-9].*found 2 zero-area faces; moved 1 vertices"
              ${bad}/coincident_vertices.off ${bad}/coincident_vertices.off -o ${out} --quiet)
add_tool_test(match_meshes_reversed_face match_meshes 0 "hausdorff_final.: [0-9].*reversed 1 faces oriented against their neighbours"
              ${bad}/reversed_face.off ${bad}/reversed_face.off -o ${out} --quiet)
add_tool_test(match_meshes_fin match_meshes 1 "fin.off: an edge has more than two faces" ${good} ${bad}/fin.off -o ${out})
add_tool_test(match_meshes_one_input match_meshes 1 "expected TEMPLATE and TARGET" ${good} -o ${out})
add_tool_test(match_meshes_unknown_prior match_meshes 1 "unknown --prior" ${good} ${good} -o ${out} --prior magic)
add_tool_test(match_meshes_automatic_parts_plain_start match_meshes 1 "automatic parts .--segmentation auto. come from the spectral start"
              ${good} ${good} -o ${out} --prior articulated --init plain)
add_tool_test(match_meshes_sdf_bad_clusters match_meshes 1 "clusters must be at least 1"
              ${good} ${good} -o ${out} --segmentation sdf:0)
add_tool_test(match_meshes_sdf_not_a_number match_meshes 1 "sdf:K needs an integer K"
              ${good} ${good} -o ${out} --segmentation sdf:many)
# A mesh the spectral start cannot take (a single triangle): no automatic parts, the isometric prior, a warning.
add_tool_test(match_meshes_automatic_parts_fallback match_meshes 0 "prior.: .isometric.*no automatic parts"
              ${good} ${good} -o ${out} --quiet)
add_tool_test(match_meshes_label_count match_meshes 1 "labels for a template of 3 vertices"
              ${good} ${good} -o ${out} --prior articulated --segmentation ${bad}/two_labels.txt)
# A label on two separate regions (both ends of a capsule): split into one part each, with a warning.
add_tool_test(match_meshes_label_on_separate_regions match_meshes 0 "hausdorff_final.*label 0 covers 2 separate regions"
              ${PROJECT_SOURCE_DIR}/data/matching/capsule.off ${PROJECT_SOURCE_DIR}/data/matching/capsule.off
              -o ${out} --prior articulated --quiet
              --segmentation ${PROJECT_SOURCE_DIR}/data/matching/capsule_both_ends_one_label.txt)
add_tool_test(match_meshes_volumetric_open_template match_meshes 1 "use a surface prior"
              ${good} ${good} -o ${out} --prior volumetric)
add_tool_test(match_meshes_levels_out_of_reach match_meshes 1 "levels" ${good} ${good} -o ${out} --levels 3)
add_tool_test(match_meshes_negative_levels match_meshes 1 "must be >= 0" ${good} ${good} -o ${out} --levels -1)
add_tool_test(match_meshes_negative_neighbourhood_limit match_meshes 1 "neighbourhood-limit must be in" ${good} ${good}
              -o ${out} --neighbourhood-limit -1)
add_tool_test(match_meshes_neighbourhood_limit_reported match_meshes 0 "neighbourhood_limit.: 4" ${good} ${good}
              -o ${out} --neighbourhood-limit 4 --quiet)
add_tool_test(match_meshes_negative_curvature_weight match_meshes 1 "--curvature-weight must be >= 0" ${good} ${good}
              -o ${out} --curvature-weight -0.5)
add_tool_test(match_meshes_nan_curvature_weight match_meshes 1 "--curvature-weight expects a finite number, got 'nan'"
              ${good} ${good} -o ${out} --curvature-weight nan)
add_tool_test(match_meshes_curvature_weight_reported match_meshes 0 "curvature_weight.: 0.5" ${good} ${good}
              -o ${out} --curvature-weight 0.5 --quiet)
add_tool_test(match_meshes_curvature_weight_help match_meshes 0 "--curvature-weight W +gamma >= 0" --help)
add_tool_test(match_meshes_curvature_smoothing_out_of_range match_meshes 1 "--curvature-smoothing must be in .0, 1." ${good} ${good}
              -o ${out} --curvature-smoothing 1.5)
add_tool_test(match_meshes_curvature_smoothing_reported match_meshes 0 "curvature_smoothing.: 0.25" ${good} ${good}
              -o ${out} --curvature-weight 0.5 --curvature-smoothing 0.25 --quiet)
add_tool_test(match_meshes_one_sided_hausdorff match_meshes 0 "distance.: .hausdorff-one-sided.*hausdorff_final" ${good} ${good}
              -o ${out} --distance hausdorff-one-sided --quiet)
add_tool_test(match_meshes_grid_needs_one_sided match_meshes 1 "--precomputed-grid needs --distance hausdorff-one-sided or l2-one-sided"
              ${good} ${good} -o ${out} --precomputed-grid)
add_tool_test(match_meshes_zero_grid_spacing match_meshes 1 "--grid-spacing must be positive" ${good} ${good}
              -o ${out} --distance l2-one-sided --precomputed-grid --grid-spacing 0)
add_tool_test(match_meshes_grid_reported match_meshes 0 "precomputed_grid.: true,.*grid_spacing.: 0.25.*hausdorff_final"
              ${good} ${good} -o ${out} --distance l2-one-sided --precomputed-grid --grid-spacing 0.25 --quiet)
add_tool_test(match_meshes_missing_landmarks match_meshes 1 "cannot open" ${good} ${good} -o ${out}
              --landmarks ${bad}/missing.txt)
add_tool_test(match_meshes_malformed_labels match_meshes 1 "integer" ${good} ${good} -o ${out}
              --prior articulated --segmentation ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt)
add_tool_test(match_meshes_far_apart match_meshes 1 "far apart" ${good} ${bad}/far_triangle.off -o ${out})
add_tool_test(match_meshes_far_apart_prealigned match_meshes 0 "hausdorff_final" ${good}
              ${bad}/far_triangle.off -o ${out} --prealign --quiet)
# The report is valid JSON, a file name with quotes and a backslash escaped in it and read back as given.
set(escaped_name "${CMAKE_CURRENT_BINARY_DIR}/${JSON_ESCAPED_FILE_NAME}.off")
file(COPY_FILE ${good} "${escaped_name}")
set(report ${CMAKE_CURRENT_BINARY_DIR}/match_meshes_report.json)
add_tool_report_test(match_meshes_report_json match_meshes REPORT ${report} KEY template EXPECTED "${escaped_name}"
                     ARGS "${escaped_name}" ${good} -o ${out} --report ${report} --quiet)

# A flow that diverges (a landmark term that overflows): reported, exit code 2.
add_tool_test(match_meshes_diverging_flow match_meshes 2 "the flow failed .diverged."
              ${CGAL_SAMPLE_MESH_DIR}/elephant.off ${CGAL_SAMPLE_MESH_DIR}/elephant.off -o ${out} --quiet
              --landmarks ${PROJECT_SOURCE_DIR}/data/matching/one_landmark.txt --landmark-weight 1e306)

# The spectral start's choice on the command line.
add_tool_test(match_meshes_init_help match_meshes 0 "--init NAME.*spectral .default. or plain" --help)
# With no options: the label-free default (the articulated prior on the parts of the spectral
# start's motion; a capsule matched to itself moves rigidly: one part).
add_tool_test(match_meshes_label_free_default match_meshes 0 "prior.: .articulated.*segmentation.: .automatic.*parts.: 1,.*init.: .spectral"
              ${PROJECT_SOURCE_DIR}/data/matching/capsule.off ${PROJECT_SOURCE_DIR}/data/matching/capsule.off
              -o ${out} --quiet)
add_tool_test(match_meshes_unknown_init match_meshes 1 "unknown --init 'magic' .plain, spectral." ${good} ${good}
              -o ${out} --init magic)
