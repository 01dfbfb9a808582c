# SPDX-License-Identifier: BSD-2-Clause
# The pendulum on a cart: built inside sailopt's tree, or on its own
# against an installed sailopt (cmake -S examples/cart_pole -B build
# -DCMAKE_PREFIX_PATH=<prefix>), where the cross-check needs the ipopt
# component.
cmake_minimum_required(VERSION 3.25)
project(sailopt_cart_pole LANGUAGES CXX)
if(NOT TARGET sailopt::sailopt)
  set(CMAKE_CXX_STANDARD 20)
  find_package(sailopt 0.1 REQUIRED OPTIONAL_COMPONENTS ipopt)
  enable_testing()
endif()

add_executable(cart_pole_open_loop open_loop.cpp)
target_link_libraries(cart_pole_open_loop PRIVATE sailopt::sailopt)
add_executable(cart_pole_closed_loop closed_loop.cpp)
target_link_libraries(cart_pole_closed_loop PRIVATE sailopt::sailopt)
add_test(NAME "example cart-pole: the open loop solves" COMMAND cart_pole_open_loop)
set_tests_properties("example cart-pole: the open loop solves" PROPERTIES PASS_REGULAR_EXPRESSION "^solved after")
add_test(NAME "example cart-pole: the closed loop is upright within 1.5 s and holds" COMMAND cart_pole_closed_loop)
add_test(NAME "example cart-pole float: the closed loop is upright within 1.5 s and holds"
  COMMAND cart_pole_closed_loop --float)

if(TARGET sailopt::ipopt)
  add_executable(cart_pole_crosscheck crosscheck.cpp)
  target_link_libraries(cart_pole_crosscheck PRIVATE sailopt::ipopt)
  foreach(n IN ITEMS 20 40 80)
    add_test(NAME "example cart-pole: SQP against Ipopt, N = ${n}" COMMAND cart_pole_crosscheck ${n})
  endforeach()
endif()
