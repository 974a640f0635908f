# checked_run(OUT COMMAND...): runs COMMAND, its stdout into OUT; a non-zero status fails the script with
# the command, its stdout and its stderr. Shared by the package and subproject test scripts.
function(checked_run out_var)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(${out_var} "${out}" PARENT_SCOPE)
endfunction()
