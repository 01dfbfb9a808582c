find_package(Catch2 2 REQUIRED)
include(Catch)

# One executable; every TEST_CASE becomes a CTest test. The whole executable
# is built with Eigen's runtime allocation check compiled in, so that tests
# can forbid the heap around a solve (test_nomalloc.cpp).
add_executable(sailopt_tests
  main.cpp
  test_model.cpp
  test_derivatives.cpp
  test_ocp.cpp
  test_ipopt.cpp
)
target_compile_definitions(sailopt_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(sailopt_tests PRIVATE -Wall -Wextra -Wpedantic)
target_link_libraries(sailopt_tests PRIVATE sailopt::sailopt Catch2::Catch2)
target_link_libraries(sailopt_tests PRIVATE sailopt::ipopt)
catch_discover_tests(sailopt_tests)
