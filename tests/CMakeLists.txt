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
  test_sqp.cpp
  test_hs.cpp
  test_crosscheck.cpp
  test_ipopt.cpp
)
target_compile_definitions(sailopt_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(sailopt_tests PRIVATE -Wall -Wextra -Wpedantic -UNDEBUG)
target_link_libraries(sailopt_tests PRIVATE sailopt::sailopt Catch2::Catch2)
target_link_libraries(sailopt_tests PRIVATE sailopt::ipopt)
catch_discover_tests(sailopt_tests)

# The QP's tests, an executable of their own (also built sanitized below).
set(SAILOPT_QP_TEST_SOURCES main.cpp test_qp.cpp test_qp_semidefinite.cpp test_qp_regressions.cpp)
add_executable(sailopt_qp_tests ${SAILOPT_QP_TEST_SOURCES})
target_compile_definitions(sailopt_qp_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(sailopt_qp_tests PRIVATE -Wall -Wextra -Wpedantic -UNDEBUG)
target_link_libraries(sailopt_qp_tests PRIVATE sailopt::sailopt Catch2::Catch2)
catch_discover_tests(sailopt_qp_tests)

# QP sanitizer build (ASan + UBSan, -O1, any finding aborts): only the QP
# tests, so it adds little build time. Off by default; .ci/test.sh turns it on.
option(SAILOPT_QP_SANITIZE "Build and register the QP tests under ASan + UBSan" OFF)
if(SAILOPT_QP_SANITIZE)
  set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_executable(sailopt_qp_tests_sanitized ${SAILOPT_QP_TEST_SOURCES})
  target_compile_definitions(sailopt_qp_tests_sanitized PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  target_compile_options(sailopt_qp_tests_sanitized PRIVATE -O1 -g -UNDEBUG ${sanitize})
  target_link_options(sailopt_qp_tests_sanitized PRIVATE ${sanitize})
  target_link_libraries(sailopt_qp_tests_sanitized PRIVATE sailopt::sailopt Catch2::Catch2)
  add_test(NAME qp_sanitized COMMAND sailopt_qp_tests_sanitized)
endif()

# The firmware image against the host build (needs a firmware build tree).
set(SAILOPT_FIRMWARE_ELF "" CACHE FILEPATH "Firmware image to check against the host build (optional)")
if(SAILOPT_FIRMWARE_ELF)
  target_sources(sailopt_tests PRIVATE test_firmware.cpp)
  target_compile_definitions(sailopt_tests PRIVATE
    SAILOPT_FIRMWARE_ELF="${SAILOPT_FIRMWARE_ELF}"
    SAILOPT_QEMU_RUNNER="${PROJECT_SOURCE_DIR}/cross/qemu-run.sh")
endif()
