# SPDX-License-Identifier: BSD-2-Clause
# Fails unless README contains the standard output of PROGRAM verbatim.
execute_process(COMMAND ${PROGRAM} OUTPUT_VARIABLE output RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${PROGRAM} failed: ${rc}")
endif()
file(READ ${README} readme)
string(FIND "${readme}" "${output}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${README} does not show the output of ${PROGRAM}:\n${output}")
endif()
