# SPDX-License-Identifier: BSD-2-Clause
# cmake -DEMULATOR=<runner> -DELF=<image> -P run_twice.cmake
# Runs the image twice and fails unless both runs succeed with identical output
# (instruction counts included).
cmake_minimum_required(VERSION 3.25)
foreach(run 1 2)
  execute_process(COMMAND ${EMULATOR} ${ELF}
    OUTPUT_VARIABLE output${run} ERROR_VARIABLE output${run} RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "run ${run} exited with ${status}:\n${output${run}}")
  endif()
endforeach()
if(NOT output1 STREQUAL output2)
  message(FATAL_ERROR "the two runs differ:\n${output1}\n---\n${output2}")
endif()
message(STATUS "two identical runs:\n${output1}")
