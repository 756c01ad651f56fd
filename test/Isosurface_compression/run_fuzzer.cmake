# Seeds a corpus with streams made by the isocodec tool, then runs the decoder fuzzer for a
# bounded time. Usage: cmake -DTOOL=isocodec -DFUZZER=fuzz_decoder -DDIR=dir -DSECONDS=n -P ...
file(REMOVE_RECURSE ${DIR})
file(MAKE_DIRECTORY ${DIR}/corpus)
string(REPEAT "a" 12 a12)
string(REPEAT "z" 4 z4)
string(REPEAT "a" 4 a4)
set(row "${a4}${z4}${a4}")
string(REPEAT "${a12}" 12 empty_slice)
string(REPEAT "${a12}" 4 a_rows)
string(REPEAT "${row}" 4 z_rows)
set(slice "${a_rows}${z_rows}${a_rows}")
string(REPEAT "${empty_slice}" 4 a_slices)
string(REPEAT "${slice}" 4 z_slices)
file(WRITE ${DIR}/cube.raw "${a_slices}${z_slices}${a_slices}")
set(i 0)
foreach(step 0.5 0.05 0.005)
  execute_process(COMMAND ${TOOL} encode cube.raw --raw-dims 12,12,12 --raw-type uint8
                  --isovalues 100,110 --step ${step} --tangential-factor 2 -o corpus/seed${i}.isoc
                  --quiet WORKING_DIRECTORY ${DIR} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "could not make the seed corpus")
  endif()
  math(EXPR i "${i} + 1")
endforeach()
# Time-varying streams with P-frames, from the generated sequences: variable blocks (split
# flags; the deforming metaballs split the most), and fixed 8^3 blocks; with B-frames (one
# between two P-frames' references, and between two forced I-frames).
foreach(seed "merging" "splitting" "deforming-8" "merging;--block-size;8;--min-block-size;8"
        "merging;--b-frames;1" "deforming-8;--b-frames;1;--gop;2" "splitting;--b-frames;2")
  set(flags ${seed})
  list(POP_FRONT flags sequence)
  execute_process(COMMAND ${TOOL} demo --sequence ${sequence} --size 41 --frames 3 ${flags}
                  -o corpus/seed${i}.isoc WORKING_DIRECTORY ${DIR} RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "could not make the seed corpus")
  endif()
  math(EXPR i "${i} + 1")
endforeach()
execute_process(COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=10 -rss_limit_mb=2048
                -print_final_stats=1 corpus WORKING_DIRECTORY ${DIR} RESULT_VARIABLE rc
                ERROR_VARIABLE log)
string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" runs "${log}")
message(STATUS "fuzzer: ${runs}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the decoder fuzzer found a failure (exit ${rc}):\n${log}")
endif()
