# SPDX-License-Identifier: BSD-2-Clause
# The solver library is header-only: templates sized at compile time.
include(GNUInstallDirs)
add_library(sailopt INTERFACE)
add_library(sailopt::sailopt ALIAS sailopt)
target_include_directories(sailopt INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sailopt INTERFACE Eigen3::Eigen)
target_compile_features(sailopt INTERFACE cxx_std_20)

# Instantiates every template for N = 1, 7, 10 with warnings as errors;
# nothing links it. By default in the firmware builds only: the target's
# compiler and flags are the ones that matter, and the host's g++ (the same
# GCC 12) took 110 CPU-s more at -O3 for the same warnings.
option(SAILOPT_INSTANTIATE "Compile lib/'s templates for the paper problems, warnings as errors" ${CMAKE_CROSSCOMPILING})
if(SAILOPT_INSTANTIATE)
  add_library(sailopt_instantiate OBJECT src/instantiate.cpp)
  target_link_libraries(sailopt_instantiate PRIVATE sailopt)
  target_compile_options(sailopt_instantiate PRIVATE -Wall -Wextra -Wpedantic -Werror -fno-exceptions)
endif()

# The C API, sailopt::sailopt_c.
add_subdirectory(capi)

# The package: cmake --install puts the headers in <prefix>/include, the C
# API library in <prefix>/lib, the CMake package (targets sailopt::sailopt,
# sailopt::sailopt_c) in <prefix>/lib/cmake/sailopt and sailopt.pc in
# <prefix>/lib/pkgconfig. Both are relocatable: they find the prefix from
# their own location. tests/consumer uses the installed tree both ways.
include(CMakePackageConfigHelpers)
set(sailopt_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/sailopt)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS sailopt sailopt_c EXPORT sailoptTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT sailoptTargets NAMESPACE sailopt:: DESTINATION ${sailopt_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sailoptConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)  # 0.x: a minor version may break the API
install(FILES package/sailoptConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/sailoptConfigVersion.cmake
  DESTINATION ${sailopt_cmake_dir})
file(RELATIVE_PATH sailopt_pc_to_prefix /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
configure_file(package/sailopt.pc.in ${CMAKE_CURRENT_BINARY_DIR}/sailopt.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sailopt.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
