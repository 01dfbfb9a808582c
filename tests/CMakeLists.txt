find_package(Catch2 2 REQUIRED)
include(Catch)

# One executable; every TEST_CASE becomes a CTest test. It is built with
# Eigen's runtime allocation check compiled in, and with assertions on in
# every build type (the check is an eigen_assert), so that tests can forbid
# the heap around a solve.
add_executable(sailopt_tests
  main.cpp
  test_model.cpp
  test_derivatives.cpp
  test_ocp.cpp
  test_ocp_layer.cpp
  test_qp.cpp
  test_sqp.cpp
  test_hs.cpp
  test_crosscheck.cpp
  test_ipopt.cpp
)
target_compile_definitions(sailopt_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_include_directories(sailopt_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# -O1: the tests are dominated by compile time (Eigen fixed-size templates);
# the timed figures come from the host programs, built -O3.
target_compile_options(sailopt_tests PRIVATE -O1 -Wall -Wextra -Wpedantic -UNDEBUG)
target_link_libraries(sailopt_tests PRIVATE sailopt::sailopt Catch2::Catch2)
target_link_libraries(sailopt_tests PRIVATE sailopt::ipopt)
catch_discover_tests(sailopt_tests)

# The firmware image against the host build (needs a firmware build tree).
set(SAILOPT_FIRMWARE_ELF "" CACHE FILEPATH "Firmware image to check against the host build (optional)")
if(SAILOPT_FIRMWARE_ELF)
  target_sources(sailopt_tests PRIVATE test_firmware.cpp)
  target_compile_definitions(sailopt_tests PRIVATE
    SAILOPT_FIRMWARE_ELF="${SAILOPT_FIRMWARE_ELF}"
    SAILOPT_QEMU_RUNNER="${PROJECT_SOURCE_DIR}/cross/qemu-run.sh")
endif()

# The README's example of a user model: it builds and solves.
add_executable(example_double_integrator examples/double_integrator.cpp)
target_link_libraries(example_double_integrator PRIVATE sailopt::sailopt)
target_compile_options(example_double_integrator PRIVATE -Wall -Wextra -Wpedantic -Werror)
add_test(NAME example_double_integrator_solves COMMAND example_double_integrator)
set_tests_properties(example_double_integrator_solves PROPERTIES PASS_REGULAR_EXPRESSION "^solved after")
# ... and it is the text the README shows.
add_test(NAME readme_shows_the_example
  COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/README.md
          -DSNIPPET=${CMAKE_CURRENT_SOURCE_DIR}/examples/double_integrator.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_contains.cmake)

# A wrong user type gives a readable error naming the concept it misses.
add_library(problem_without_status OBJECT EXCLUDE_FROM_ALL compile_fail/problem_without_status.cpp)
target_link_libraries(problem_without_status PRIVATE sailopt::sailopt)
add_test(NAME ocp_concept_rejects_a_bad_problem
  COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target problem_without_status)
set_tests_properties(ocp_concept_rejects_a_bad_problem PROPERTIES
  ENVIRONMENT LC_ALL=C PASS_REGULAR_EXPRESSION "constraints not satisfied.*OcpProblem|OcpProblem.*not satisfied")

# The SQP's robustness sets (issue 13), tests/robustness/: a measuring program
# sqp_robustness 200 --ipopt measures the full sets, SQP beside Ipopt.
add_executable(sqp_robustness robustness/sqp_robustness.cpp)
target_link_libraries(sqp_robustness PRIVATE sailopt::ipopt)
target_compile_options(sqp_robustness PRIVATE -O2 -Wall -Wextra -Wpedantic)
