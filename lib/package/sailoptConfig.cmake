# SPDX-License-Identifier: BSD-2-Clause
# sailopt's CMake package: find_package(sailopt) defines
#   sailopt::sailopt    the header-only C++20 library (needs Eigen 3.4)
#   sailopt::sailopt_c  the C API (sailopt.h), a static library
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.4 NO_MODULE)
include(${CMAKE_CURRENT_LIST_DIR}/sailoptTargets.cmake)
