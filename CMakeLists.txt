# SPDX-License-Identifier: BSD-2-Clause
cmake_minimum_required(VERSION 3.25)
project(sailopt VERSION 0.1.0 LANGUAGES CXX C ASM)

# One build tree is either the host build (library, CLI, tests, Ipopt
# cross-check) or the Cortex-M firmware build (cross/arm-none-eabi.cmake).
option(SAILOPT_BUILD_TESTS "Build and register the tests" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

if(SAILOPT_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(lib)
if(CMAKE_CROSSCOMPILING)
  add_subdirectory(firmware)
  if(SAILOPT_FIRMWARE_IMAGES)  # a user's image built outside firmware/
    add_subdirectory(examples/cortex_m_image)
  endif()
else()
  add_subdirectory(host)
  add_subdirectory(examples)
  if(SAILOPT_BUILD_TESTS)
    add_subdirectory(tests)
  endif()
endif()
