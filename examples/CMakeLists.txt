# SPDX-License-Identifier: BSD-2-Clause
# The examples of the host build: every folder here with a CMakeLists.txt is
# one. Each builds a small program a user can copy and registers a test (its
# name contains "example") that runs it and checks its output against a
# reference with a stated tolerance (check_output.cmake). An image example
# (one that calls sailopt_firmware_image) belongs to the firmware build, which
# adds it from the top-level CMakeLists.txt.
set(SAILOPT_EXAMPLE_CHECK ${CMAKE_CURRENT_SOURCE_DIR}/check_output.cmake)
file(GLOB entries LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT entries)
foreach(entry IN LISTS entries)
  set(lists ${CMAKE_CURRENT_SOURCE_DIR}/${entry}/CMakeLists.txt)
  if(EXISTS ${lists})
    file(STRINGS ${lists} image REGEX "^sailopt_firmware_image\\(")
    if(NOT image)
      add_subdirectory(${entry})
    endif()
  endif()
endforeach()
