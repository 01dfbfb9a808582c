# SPDX-License-Identifier: BSD-2-Clause
# The close-hauled problem through the C API (main.c, C11 for _Alignas).
add_executable(example_c_api main.c)
set_target_properties(example_c_api PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(example_c_api PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(example_c_api PRIVATE sailopt::sailopt_c)
# Reference: the paper's close-hauled optimum (37)-(39), v = (4.6432,
# 3.8115) m/s, alpha = 9.6073 deg, gamma = -0.3922 deg, within half a unit
# of its last printed digit.
add_test(NAME example_c_api_reproduces_the_paper
  COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:example_c_api>
          "-DEXPECT=vmg|4.64315|4.64325;vy|3.81145|3.81155;alpha|9.60725|9.60735;gamma|-0.39225|-0.39215"
          -P ${SAILOPT_EXAMPLE_CHECK})
