# SPDX-License-Identifier: BSD-2-Clause
# The C API (lib/include/sailopt.h): a static library of the paper's problems
# and the controller behind extern "C" functions, one source per instantiation. Part of the
# library: no heap, no exceptions, no RTTI, no I/O, in the host and the
# firmware builds alike. It needs no C++ runtime, so a C compiler can link it
# (with -lm): tests/consumer builds a C program with pkg-config and cc.
add_library(sailopt_c STATIC status.cpp close_hauled.cpp tack7.cpp tack10.cpp controller.cpp
  f32_close_hauled.cpp f32_tack7.cpp f32_tack10.cpp)
add_library(sailopt::sailopt_c ALIAS sailopt_c)
target_link_libraries(sailopt_c PRIVATE sailopt)
target_include_directories(sailopt_c PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(sailopt_c PRIVATE EIGEN_NO_MALLOC)
# -Wno-aggressive-loop-optimizations (a GCC option): GCC 12 reports Eigen's dynamic-size
# matrix-vector loop in the float families as "iteration 4611686018427387903
# invokes undefined behavior", a false positive (the loop runs to the
# product's own size).
target_compile_options(sailopt_c PRIVATE
  -Wall -Wextra -Wpedantic -Werror $<$<CXX_COMPILER_ID:GNU>:-Wno-aggressive-loop-optimizations>
  -fno-exceptions -fno-rtti -fno-threadsafe-statics)
target_link_libraries(sailopt_c PUBLIC m)  # the model's sqrt, exp, sin, cos
set_target_properties(sailopt_c PROPERTIES EXPORT_NAME sailopt_c)
