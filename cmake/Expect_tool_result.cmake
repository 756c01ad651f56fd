# cmake -DTOOL=... -DARGS="a;b;c" -DEXPECTED_EXIT=N [-DEXPECTED_MESSAGE=regex] -P Expect_tool_result.cmake
# Runs a command-line tool and fails unless it exits with EXPECTED_EXIT and its output matches
# EXPECTED_MESSAGE: used to test the tools' handling of bad input.
execute_process(COMMAND ${TOOL} ${ARGS} RESULT_VARIABLE exit_code OUTPUT_VARIABLE out
                ERROR_VARIABLE err TIMEOUT 120)
if(NOT exit_code STREQUAL "${EXPECTED_EXIT}")
  message(FATAL_ERROR "expected exit ${EXPECTED_EXIT}, got '${exit_code}'\nstdout: ${out}\nstderr: ${err}")
endif()
if(DEFINED EXPECTED_MESSAGE AND NOT "${out}${err}" MATCHES "${EXPECTED_MESSAGE}")
  message(FATAL_ERROR "output does not match '${EXPECTED_MESSAGE}'\nstdout: ${out}\nstderr: ${err}")
endif()
