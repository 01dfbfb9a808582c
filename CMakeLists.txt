# SPDX-License-Identifier: BSD-2-Clause
cmake_minimum_required(VERSION 3.25)
project(sailopt VERSION 0.1.0 LANGUAGES CXX C ASM)

# One build tree is either the host build (library, CLI, tests, Ipopt
# cross-check, examples) or the Cortex-M firmware build
# (cross/arm-none-eabi.cmake). Added to another project (add_subdirectory),
# sailopt gives the library only (sailopt::sailopt, sailopt::sailopt_c):
# everything else defaults to on only when sailopt is the top-level project.
option(SAILOPT_BUILD_PROGRAMS "Build the host programs (sailopt CLI, benchmarks, Ipopt cross-check)"
  ${PROJECT_IS_TOP_LEVEL})
option(SAILOPT_BUILD_TESTS "Build and register the tests (needs SAILOPT_BUILD_PROGRAMS)" ${PROJECT_IS_TOP_LEVEL})
option(SAILOPT_BUILD_EXAMPLES "Build the examples (examples/) and register their tests" ${PROJECT_IS_TOP_LEVEL})

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

if(SAILOPT_BUILD_TESTS OR SAILOPT_BUILD_EXAMPLES)
  enable_testing()
endif()

add_subdirectory(lib)
if(CMAKE_CROSSCOMPILING)
  # The board support and sailopt_firmware_image(), always; sailopt's own
  # images behind SAILOPT_FIRMWARE_IMAGES (firmware/CMakeLists.txt), which
  # defaults like the options above.
  add_subdirectory(firmware)
  if(SAILOPT_FIRMWARE_IMAGES)  # a user's image built outside firmware/
    add_subdirectory(examples/cortex_m_image)
  endif()
else()
  if(SAILOPT_BUILD_PROGRAMS)
    add_subdirectory(host)
  endif()
  if(SAILOPT_BUILD_EXAMPLES)
    add_subdirectory(examples)
  endif()
  if(SAILOPT_BUILD_PROGRAMS AND SAILOPT_BUILD_TESTS)
    add_subdirectory(tests)
  endif()
endif()
