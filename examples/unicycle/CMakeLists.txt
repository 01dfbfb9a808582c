# SPDX-License-Identifier: BSD-2-Clause
# A second model: a unicycle around an obstacle (unicycle.hpp, main.cpp).
add_executable(example_unicycle main.cpp)
target_link_libraries(example_unicycle PRIVATE sailopt::sailopt)
target_compile_options(example_unicycle PRIVATE -Wall -Wextra -Wpedantic -Werror)
# Reference: Ipopt's optimum of the same NLP from the same guess (tol 1e-10),
# objective 2.17778235475; tolerance 1e-8 relative (the SQP stops at KKT
# residuals of 1e-8). The path keeps outside the obstacle: clearance >= 0
# within the constraint tolerance. Between the nodes the path may cut into
# it, by at most the sagitta of a chord of v dt <= 1.5 m/s * 0.25 s on a
# circle of 0.8 m: (v dt)^2 / (8 r) = 0.022 m.
add_test(NAME example_unicycle_matches_ipopt
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:example_unicycle>
          "-DEXPECT=objective|2.1777823330|2.1777823765;clearance|-1e-9|10;clearance between nodes|-0.022|10"
          -P ${SAILOPT_EXAMPLE_CHECK})
