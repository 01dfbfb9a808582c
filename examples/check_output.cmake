# SPDX-License-Identifier: BSD-2-Clause
# Runs PROGRAM and checks the numbers it prints against references:
#   cmake -DPROGRAM=exe "-DEXPECT=name|low|high;name|low|high..." -P check_output.cmake
# Each name is a line "name = value" of its output; the value must lie in
# [low, high] (a reference with its tolerance, stated where the test is
# registered). The program must exit 0.
execute_process(COMMAND ${PROGRAM} OUTPUT_VARIABLE out RESULT_VARIABLE rc)
message("${out}")
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "${PROGRAM} exited with ${rc}")
endif()
foreach(item IN LISTS EXPECT)
  string(REPLACE "|" ";" item "${item}")
  list(GET item 0 name)
  list(GET item 1 low)
  list(GET item 2 high)
  if(NOT out MATCHES "(^|\n)${name} = ([-+0-9.eE]+)")
    message(FATAL_ERROR "no line \"${name} = <number>\" in the output")
  endif()
  set(value ${CMAKE_MATCH_2})
  if(value LESS low OR value GREATER high)
    message(FATAL_ERROR "${name} = ${value}, outside its reference interval [${low}, ${high}]")
  endif()
endforeach()
