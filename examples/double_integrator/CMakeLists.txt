# SPDX-License-Identifier: BSD-2-Clause
# A cart on a rail brought to rest with least effort (main.cpp; README.md
# shows it).
add_executable(example_double_integrator main.cpp)
target_link_libraries(example_double_integrator PRIVATE sailopt::sailopt)
target_compile_options(example_double_integrator PRIVATE -Wall -Wextra -Wpedantic -Werror)
# Reference from maths: the bounds are inactive at the optimum (|v| <= 0.75
# m/s, |F| <= 3.7 N), RK4 is exact on p'' = F/m with F constant over a step,
# so the problem is a discrete LQ problem whose optimum the backward Riccati
# recursion gives: objective x0' P_0 x0 = 0.136410693487, p_N =
# 0.00360240337 m. Tolerances: 1e-8 relative on the objective, 1e-8 m on p_N
# (the SQP stops at KKT residuals of 1e-8 on this well-conditioned problem).
add_test(NAME example_double_integrator_matches_riccati
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:example_double_integrator>
          "-DEXPECT=objective|0.13641069212|0.13641069485;final position|0.00360239337|0.00360241337"
          -P ${SAILOPT_EXAMPLE_CHECK})
