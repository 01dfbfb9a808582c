# SPDX-License-Identifier: BSD-2-Clause
# The add_subdirectory test: configures tests/subdirectory (a project that
# adds sailopt's source tree), which fails if sailopt defines more than its
# libraries, builds its program on the header-only library, and runs it.
#   cmake -DSOURCE_DIR=... -DWORK=... -DGENERATOR=... -P run_subdirectory.cmake
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${what}: ${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
endfunction()
file(REMOVE_RECURSE ${WORK})
# Debug: no optimisation, the fastest compile.
step("configure" ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR} -B ${WORK} -G ${GENERATOR}
     -DCMAKE_BUILD_TYPE=Debug -DSAILOPT_SOURCE_DIR=${SOURCE_DIR})
step("build" ${CMAKE_COMMAND} --build ${WORK} --target consumer_cpp)
step("consumer_cpp" ${WORK}/consumer_cpp)
