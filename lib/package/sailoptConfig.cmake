# SPDX-License-Identifier: BSD-2-Clause
# sailopt's CMake package: find_package(sailopt [COMPONENTS ipopt]) defines
#   sailopt::sailopt    the header-only C++20 library (needs Eigen 3.4)
#   sailopt::sailopt_c  the C API (sailopt.h), a static library
#   sailopt::ipopt      component ipopt, in a sailopt built with Ipopt: the
#                       host's cross-check, solve_with_ipopt (ipopt_solver.hpp)
#                       and the independent KKT check (kkt.hpp); needs
#                       Ipopt's pkg-config file
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.4 NO_MODULE)
include(${CMAKE_CURRENT_LIST_DIR}/sailoptTargets.cmake)

foreach(component IN LISTS sailopt_FIND_COMPONENTS)
  set(sailopt_${component}_FOUND FALSE)
  if(component STREQUAL "ipopt" AND EXISTS ${CMAKE_CURRENT_LIST_DIR}/sailoptIpoptTargets.cmake)
    find_package(PkgConfig QUIET)
    if(PKG_CONFIG_FOUND)
      pkg_check_modules(IPOPT QUIET IMPORTED_TARGET ipopt)
    endif()
    if(TARGET PkgConfig::IPOPT)
      if(NOT TARGET sailopt::ipopt)
        include(${CMAKE_CURRENT_LIST_DIR}/sailoptIpoptTargets.cmake)
      endif()
      set(sailopt_ipopt_FOUND TRUE)
    endif()
  endif()
  if(NOT sailopt_${component}_FOUND AND sailopt_FIND_REQUIRED_${component})
    set(sailopt_FOUND FALSE)
    set(sailopt_NOT_FOUND_MESSAGE
        "component ${component} not found (ipopt: a sailopt built with Ipopt, and Ipopt's pkg-config file)")
  endif()
endforeach()
