# SPDX-License-Identifier: BSD-2-Clause
# A project that adds sailopt's source tree to its own build:
#   cmake -S . -B build -DSAILOPT_SOURCE_DIR=<sailopt's source tree>
# It gets the libraries (sailopt::sailopt, sailopt::sailopt_c) and nothing
# else: no programs, firmware images, tests or examples of sailopt's. It
# builds its own program only (the C API's library builds on demand).
cmake_minimum_required(VERSION 3.25)
project(sailopt_subdirectory_consumer LANGUAGES C CXX)

add_subdirectory(${SAILOPT_SOURCE_DIR} sailopt)

add_executable(consumer_cpp main.cpp)  # the header-only library: a small QP
target_link_libraries(consumer_cpp PRIVATE sailopt::sailopt)

# sailopt's own targets here may only be its libraries.
function(sailopt_targets dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    sailopt_targets(${sub} more)
    list(APPEND targets ${more})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()
sailopt_targets(${SAILOPT_SOURCE_DIR} targets)
foreach(t IN LISTS targets)
  get_target_property(type ${t} TYPE)
  if(NOT type MATCHES "^(INTERFACE_LIBRARY|STATIC_LIBRARY|OBJECT_LIBRARY)$")
    message(FATAL_ERROR "add_subdirectory(sailopt) defines ${t} (${type}): a user's build should get the library only")
  endif()
endforeach()
message(STATUS "sailopt's targets in this build: ${targets}")
