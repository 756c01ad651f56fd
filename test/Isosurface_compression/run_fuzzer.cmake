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
# between two P-frames' references, and between two forced I-frames). The metaballs deforming
# by 2 voxels a frame give P- and B-frames with affine leaves (at 41^3, 3 frames, the other
# seeds have none: checked below with isocodec info).
foreach(seed "merging" "splitting" "deforming-8" "merging;--block-size;8;--min-block-size;8"
        "deforming-2;--b-frames;1" "deforming-2;--b-frames;1;--gop;2" "splitting;--b-frames;2")
  set(flags ${seed})
  list(POP_FRONT flags sequence)
  execute_process(COMMAND ${TOOL} demo --sequence ${sequence} --size 41 --frames 3 ${flags}
                  -o corpus/seed${i}.isoc WORKING_DIRECTORY ${DIR} RESULT_VARIABLE rc OUTPUT_QUIET)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "could not make the seed corpus")
  endif()
  math(EXPR i "${i} + 1")
endforeach()
# The seeds hold P-frames and B-frames, and both with affine leaves (isocodec info's per-frame
# "affine leaves N").
foreach(kind P B)
  set(found_${kind} 0)
  set(affine_${kind} 0)
endforeach()
file(GLOB seeds ${DIR}/corpus/*.isoc)
foreach(seed IN LISTS seeds)
  execute_process(COMMAND ${TOOL} info ${seed} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "isocodec info ${seed} failed (exit ${rc})")
  endif()
  foreach(kind P B)
    string(REGEX MATCHALL "\nframe [0-9]+: ${kind}-frame[^\n;]*, affine leaves [0-9]+" lines "${out}")
    foreach(line IN LISTS lines)
      math(EXPR found_${kind} "${found_${kind}} + 1")
      if(NOT line MATCHES "affine leaves 0$")
        math(EXPR affine_${kind} "${affine_${kind}} + 1")
      endif()
    endforeach()
  endforeach()
endforeach()
message(STATUS "seeds: ${found_P} P-frames (${affine_P} with affine leaves), ${found_B} B-frames (${affine_B} with affine leaves)")
if(affine_P EQUAL 0 OR affine_B EQUAL 0)
  message(FATAL_ERROR "the seed corpus lacks P- or B-frames with affine leaves")
endif()
execute_process(COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=10 -rss_limit_mb=2048
                -print_final_stats=1 corpus WORKING_DIRECTORY ${DIR} RESULT_VARIABLE rc
                ERROR_VARIABLE log)
string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" runs "${log}")
message(STATUS "fuzzer: ${runs}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the decoder fuzzer found a failure (exit ${rc}):\n${log}")
endif()
