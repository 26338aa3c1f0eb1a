# Runs each program of PROBES on INPUT (writing into its own folder under WORK) and fails unless
# every one prints the same as the first.
set(first "")
set(index 0)
foreach(probe IN LISTS PROBES)
  set(dir "${WORK}/${index}")
  file(MAKE_DIRECTORY "${dir}")
  execute_process(COMMAND "${probe}" "${INPUT}" "${dir}" RESULT_VARIABLE status
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${probe} failed (${status}): ${err}")
  endif()
  file(WRITE "${dir}/output.txt" "${out}")
  if(index EQUAL 0)
    set(first "${out}")
    set(first_probe "${probe}")
  elseif(NOT out STREQUAL first)
    message(FATAL_ERROR "${probe} and ${first_probe} disagree: compare ${WORK}/0/output.txt "
                        "with ${dir}/output.txt")
  endif()
  math(EXPR index "${index} + 1")
endforeach()
string(LENGTH "${first}" length)
message(STATUS "${index} builds agree on ${length} bytes of output")
