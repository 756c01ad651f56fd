# cmake -DTOOL=... -DARGS="a;b;c" [-DREPORT=FILE] -DKEY="k1;k2" [-DEXPECTED=VALUE] -P Expect_json_report.cmake
# Runs a command-line tool, which must exit with 0, and parses its JSON report (FILE, or the
# tool's standard output without REPORT): the report must be valid JSON holding a value at the
# path KEY (object keys and array indices) and, with EXPECTED, that value must be the string
# EXPECTED. Given a file name with characters JSON escapes (a quote, a backslash), this checks
# that the report escapes them and that a reader gets the name back as it was given.
if(DEFINED REPORT)
  file(REMOVE "${REPORT}")
endif()
execute_process(COMMAND ${TOOL} ${ARGS} RESULT_VARIABLE exit_code OUTPUT_VARIABLE out
                ERROR_VARIABLE err TIMEOUT 600)
if(NOT exit_code STREQUAL "0")
  message(FATAL_ERROR "expected exit 0, got '${exit_code}'\nstdout: ${out}\nstderr: ${err}")
endif()
if(DEFINED REPORT)
  if(NOT EXISTS "${REPORT}")
    message(FATAL_ERROR "no report ${REPORT}\nstdout: ${out}\nstderr: ${err}")
  endif()
  file(READ "${REPORT}" text)
else()
  set(text "${out}")
endif()
string(JSON value ERROR_VARIABLE error GET "${text}" ${KEY})
if(error)
  message(FATAL_ERROR "the report is not valid JSON or has no value at '${KEY}': ${error}\n${text}")
endif()
if(DEFINED EXPECTED AND NOT value STREQUAL EXPECTED)
  message(FATAL_ERROR "the report's '${KEY}' is '${value}', expected '${EXPECTED}'\n${text}")
endif()
