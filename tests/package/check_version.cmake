# `allan --version` prints exactly "allan <project version>" on standard output, nothing on standard error,
# and exits 0. Inputs: ALLAN_EXECUTABLE, ALLAN_VERSION (project(VERSION) of the sources).
execute_process(COMMAND "${ALLAN_EXECUTABLE}" --version RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out STREQUAL "allan ${ALLAN_VERSION}\n" OR NOT err STREQUAL "")
  message(FATAL_ERROR "allan --version: exit ${rc}, stdout '${out}', stderr '${err}'; "
                      "expected exit 0 and 'allan ${ALLAN_VERSION}'")
endif()
