# match_batch: three small match_meshes jobs (one on a garbage mesh) run alone and under
# mpirun -np 2; a rerun skips the finished jobs; a malformed jobs file gives exit 1.
if(NOT TARGET match_batch)
  return()
endif()
set(batch_test ${CMAKE_CURRENT_SOURCE_DIR}/run_batch_test.cmake)
add_test(NAME match_batch_serial
         COMMAND ${CMAKE_COMMAND} -DBATCH=$<TARGET_FILE:match_batch> -DDATA=${PROJECT_SOURCE_DIR}/data
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/serial -DFAKE_TOOLS=ON -P ${batch_test})
# As root Open MPI needs --allow-run-as-root; --oversubscribe lets 2 ranks run on 1 core.
find_program(MPIRUN_PROGRAM NAMES mpirun mpiexec)
if(MATCH_BATCH_WITH_MPI AND MPIRUN_PROGRAM)
  set(launch "${MPIRUN_PROGRAM};--allow-run-as-root;--oversubscribe;-np;2")
else()
  set(launch SKIP)
endif()
add_test(NAME match_batch_mpi
         COMMAND ${CMAKE_COMMAND} -DBATCH=$<TARGET_FILE:match_batch> -DDATA=${PROJECT_SOURCE_DIR}/data
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/mpi "-DLAUNCH=${launch}" -P ${batch_test})
set_tests_properties(match_batch_mpi PROPERTIES SKIP_REGULAR_EXPRESSION "MPI test skipped")
set_tests_properties(match_batch_serial match_batch_mpi PROPERTIES TIMEOUT 600)

add_tool_test(match_batch_help match_batch 0 "time-limit" --help)
add_tool_test(match_batch_missing_jobs_file match_batch 1 "cannot open the jobs file"
              ${CMAKE_CURRENT_BINARY_DIR}/no_such_jobs.tsv)
add_tool_test(match_batch_unknown_tool match_batch 1 "unknown --tool" ${batch_test} --tool magic)
add_tool_test(match_batch_no_jobs match_batch 1 "holds no jobs" ${PROJECT_SOURCE_DIR}/data/bad_meshes/empty.off)
add_tool_test(match_batch_missing_tool match_batch 1 "no executable .*match_cortex"
              ${PROJECT_SOURCE_DIR}/test/Batch/cortex_jobs.tsv --tool-dir ${CMAKE_CURRENT_BINARY_DIR})
add_tool_test(match_batch_unwritable_summary match_batch 1 "cannot write the summary"
              ${PROJECT_SOURCE_DIR}/test/Batch/unrun_jobs.tsv
              --summary ${PROJECT_SOURCE_DIR}/README.md/summary.json)
