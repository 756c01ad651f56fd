# cmake -DBATCH=match_batch -DTOOL_DIR=dir-of-match_meshes -DDATA=data -DWORK=dir
#       [-DLAUNCH="mpirun;-np;2;..."] [-DFAKE_TOOLS=ON] -P run_batch_test.cmake
# Runs match_batch on three small match_meshes jobs, one of them on a garbage mesh, and checks
# that the bad job fails alone with its message in the summary, the others succeed with their
# reports, a rerun skips the finished jobs and a malformed jobs file stops everything with exit 1.
# LAUNCH (e.g. mpirun -np 2) runs it under MPI. FAKE_TOOLS also runs a tool that crashes and one
# that hangs past --time-limit.
if(DEFINED LAUNCH AND LAUNCH STREQUAL "SKIP")
  message("mpirun not found: MPI test skipped")
  return()
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

function(run_batch expected_exit)
  execute_process(COMMAND ${LAUNCH} ${BATCH} ${ARGN} WORKING_DIRECTORY ${WORK}
                  RESULT_VARIABLE code OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 300)
  if(NOT code STREQUAL "${expected_exit}")
    message(FATAL_ERROR "match_batch ${ARGN}: expected exit ${expected_exit}, got '${code}'\n${out}\n${err}")
  endif()
  set(batch_output "${out}${err}" PARENT_SCOPE)
endfunction()

# expect_job(SUMMARY INDEX FIELD VALUE): the summary's jobs[INDEX].FIELD equals VALUE.
function(expect_job summary index field value)
  string(JSON got ERROR_VARIABLE missing GET "${summary}" jobs ${index} ${field})
  if(missing OR NOT got STREQUAL "${value}")
    message(FATAL_ERROR "job ${index}: expected ${field} = '${value}', got '${got}' ${missing}\n${summary}")
  endif()
endfunction()

function(require condition_text)
  if(NOT (${ARGN}))
    message(FATAL_ERROR "${condition_text}\n${batch_output}")
  endif()
endfunction()

set(capsule ${DATA}/matching/capsule.off)
# The quasi-rigid prior, whose self-match of the capsule stays within 0.002 (the default
# quasi-isometric prior drifts to 0.04 there); the jobs test the batch tool, not the default.
set(flags "--levels 1 --iterations 20 --prior rigid")
file(WRITE ${WORK}/jobs.tsv
  "# template\ttarget\toutput\toptions\n"
  "${capsule}\t${capsule}\tout/same.off\t${flags} --quiet\n"
  "\n"
  "match_meshes\t${capsule}\t${DATA}/matching/capsule_moved.off\tout/moved.off\t${flags}\n"
  "${capsule}\t${DATA}/bad_meshes/garbage.off\tout/garbage.off\t${flags}\n")

# First run: the garbage job fails alone (exit 2), the others succeed with their reports.
run_batch(2 jobs.tsv)
require("no progress line per finished job" batch_output MATCHES "\\[3/3\\]")
file(READ ${WORK}/jobs.summary.json summary)
expect_job("${summary}" 0 status ok)
expect_job("${summary}" 1 status ok)
expect_job("${summary}" 2 status failed)
expect_job("${summary}" 2 exit_code 1)
expect_job("${summary}" 1 line 4)
string(JSON tail GET "${summary}" jobs 2 stderr_tail)
require("the failed job's stderr is not in the summary: ${tail}" tail MATCHES "cannot be read")
foreach(index 0 1)
  string(JSON distance GET "${summary}" jobs ${index} distances hausdorff_final)
  string(JSON pseudo GET "${summary}" jobs ${index} distances pseudo_hausdorff_final)
  string(JSON report GET "${summary}" jobs ${index} report)
  require("job ${index}: no report ${report}" EXISTS ${WORK}/${report})
  file(READ ${WORK}/${report} report_text)
  string(JSON in_report GET "${report_text}" hausdorff_final)
  require("job ${index}: the summary's distance ${distance} is not the report's ${in_report}"
          distance STREQUAL in_report)
endforeach()
# The capsule (diagonal 6.5) matched onto itself stays on it, and onto its rigidly moved copy
# (pseudo-Hausdorff 0.56 apart at the start) it lands on it: both within 0.15% of the diagonal.
foreach(index 0 1)
  string(JSON final GET "${summary}" jobs ${index} distances hausdorff_final)
  require("job ${index}: hausdorff_final ${final}" final LESS 0.01)
endforeach()
string(JSON initial GET "${summary}" jobs 1 distances pseudo_hausdorff_initial)
require("the moved copy is not moved: ${initial}" initial GREATER 0.1)
string(JSON ok_count GET "${summary}" totals ok)
string(JSON failed_count GET "${summary}" totals failed)
require("totals: ${ok_count} ok, ${failed_count} failed" ok_count EQUAL 2 AND failed_count EQUAL 1)
if(DEFINED LAUNCH)
  string(JSON ranks GET "${summary}" ranks)
  expect_job("${summary}" 0 rank 1)  # rank 0 only distributes
  require("summary ranks ${ranks}" ranks EQUAL 2)
endif()

# Rerun: the finished jobs are skipped, the failed one runs (and fails) again.
run_batch(2 jobs.tsv --quiet)
file(READ ${WORK}/jobs.summary.json summary)
expect_job("${summary}" 0 status skipped)
expect_job("${summary}" 1 status skipped)
expect_job("${summary}" 2 status failed)
string(JSON kept GET "${summary}" jobs 1 distances hausdorff_final)
require("a skipped job keeps its report's distances" kept GREATER_EQUAL 0)

# --force reruns the finished jobs too (checked alone: it costs a second).
if(NOT DEFINED LAUNCH)
  run_batch(2 jobs.tsv --force --quiet)
  file(READ ${WORK}/jobs.summary.json summary)
  expect_job("${summary}" 0 status ok)
  expect_job("${summary}" 1 status ok)
endif()

# A malformed line: exit 1 naming the line, before any job runs (line 2 would have run first).
file(WRITE ${WORK}/bad.tsv
  "# a job, then a line with two columns\n"
  "${capsule}\t${capsule}\tout/never.off\t${flags}\n"
  "${capsule}\t${capsule}\n")
run_batch(1 bad.tsv)
require("the message does not name the line" batch_output MATCHES "bad.tsv:3: expected")
require("a job ran before the jobs file was checked" NOT EXISTS ${WORK}/out/never.off)

if(FAKE_TOOLS)
  # A tool that crashes and one that hangs: each fails alone, with its signal or time limit.
  file(MAKE_DIRECTORY ${WORK}/fake)
  file(WRITE ${WORK}/fake/match_meshes
    "#!/bin/sh\nfor a in \"$@\"; do case \"$a\" in\n"
    "  --crash) echo 'about to crash' >&2; kill -SEGV $$;;\n"
    "  --hang) exec sleep 60;;\n"
    "esac; done\nexit 3\n")
  file(CHMOD ${WORK}/fake/match_meshes PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE)
  file(WRITE ${WORK}/fake.tsv
    "a.off\tb.off\tout/crash.off\t--crash\n"
    "a.off\tb.off\tout/hang.off\t--hang\n"
    "a.off\tb.off\tout/quoted.off\t'--no such flag'\n")
  string(TIMESTAMP start "%s")
  run_batch(2 fake.tsv --tool-dir fake --time-limit 1 --reports logs)
  string(TIMESTAMP stop "%s")
  math(EXPR seconds "${stop} - ${start}")
  require("the hanging job was not stopped in time (${seconds} s)" seconds LESS 20)
  file(READ ${WORK}/fake.summary.json summary)
  expect_job("${summary}" 0 signal 11)
  expect_job("${summary}" 1 timed_out ON)  # CMake reads JSON true as ON
  expect_job("${summary}" 2 exit_code 3)
  expect_job("${summary}" 2 "options;0" "--no such flag")
  string(JSON tail GET "${summary}" jobs 0 stderr_tail 0)
  require("the crash's stderr is not in the summary" tail STREQUAL "about to crash")
  require("the log is not in --reports" EXISTS ${WORK}/logs/crash.log)
endif()
