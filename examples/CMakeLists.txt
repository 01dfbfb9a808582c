# SPDX-License-Identifier: BSD-2-Clause
# The examples: every folder here with a CMakeLists.txt is one. Each builds a
# small program a user can copy and registers a test (its name contains
# "example") that runs it and checks its output against a reference with a
# stated tolerance (check_output.cmake). Folders are added in both kinds of
# build tree; a host example returns early in the firmware tree, and an
# image example in the host tree.
set(SAILOPT_EXAMPLE_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check_output.cmake)
file(GLOB entries LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT entries)
foreach(entry IN LISTS entries)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${entry}/CMakeLists.txt)
    add_subdirectory(${entry})
  endif()
endforeach()
