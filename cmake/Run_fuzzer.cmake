# Runs a parser fuzzer (see add_package_fuzzer) for a bounded time on a corpus seeded with the
# tiny files of SEEDS. Usage: cmake -DFUZZER=fuzzer -DSEEDS=dir -DDIR=dir -DSECONDS=n -P ...
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR}/corpus)
file(GLOB seeds ${SEEDS}/*)
file(COPY ${seeds} DESTINATION ${DIR}/corpus)
execute_process(COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=10 -rss_limit_mb=2048
                -malloc_limit_mb=1024 -print_final_stats=1 corpus WORKING_DIRECTORY ${DIR}
                RESULT_VARIABLE rc ERROR_VARIABLE log)
string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" runs "${log}")
message(STATUS "fuzzer: ${runs}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the parser fuzzer found a failure (exit ${rc}):\n${log}")
endif()
