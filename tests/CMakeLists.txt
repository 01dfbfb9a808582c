# SPDX-License-Identifier: BSD-2-Clause
find_package(Catch2 2 REQUIRED)
include(Catch)

# Catch2's main, compiled once for every test executable of the build (-O0:
# the single header's main took ~25 CPU-s per executable at -O2, and none of
# the tests' time is spent in it).
add_library(sailopt_test_main OBJECT main.cpp)
target_compile_options(sailopt_test_main PRIVATE -O0)
target_link_libraries(sailopt_test_main PUBLIC Catch2::Catch2)

# The SQPs of the paper's three problems in double and float, compiled once
# for the test executables that solve them (host/paper_sqps.hpp declares
# them extern; the CLI compiles the same file without assertions for
# itself): -O2, with assertions and Eigen's runtime allocation check on,
# which every executable that links it then has too.
add_library(sailopt_test_instances STATIC ${PROJECT_SOURCE_DIR}/host/paper_sqps.cpp)
target_compile_definitions(sailopt_test_instances PUBLIC EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(sailopt_test_instances PRIVATE -O2 -Wall -Wextra -Wpedantic -UNDEBUG)
target_include_directories(sailopt_test_instances PUBLIC ${PROJECT_SOURCE_DIR}/host)
target_link_libraries(sailopt_test_instances PUBLIC sailopt::sailopt)

# One executable; every TEST_CASE becomes a CTest test. It is built with
# Eigen's runtime allocation check compiled in, and with assertions on in
# every build type (the check is an eigen_assert), so that tests can forbid
# the heap around a solve.
add_executable(sailopt_tests
  test_model.cpp
  test_derivatives.cpp
  test_ocp.cpp
  test_sqp.cpp
  test_hs.cpp
  test_params.cpp
)
target_compile_definitions(sailopt_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_include_directories(sailopt_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples/unicycle)
# -O1: the tests are dominated by compile time (Eigen fixed-size templates);
# the timed figures come from the host programs, built -O3.
target_compile_options(sailopt_tests PRIVATE -O1 -Wall -Wextra -Wpedantic -UNDEBUG)
target_link_libraries(sailopt_tests PRIVATE sailopt::sailopt Catch2::Catch2 sailopt_test_main sailopt_test_instances)
target_link_libraries(sailopt_tests PRIVATE sailopt::host)
catch_discover_tests(sailopt_tests)

# The model writer's API: derivative check, the grid's home, the cold start.
add_executable(sailopt_api_tests test_problem_api.cpp)
target_link_libraries(sailopt_api_tests PRIVATE sailopt_test_main sailopt::sailopt sailopt::host Catch2::Catch2)
target_include_directories(sailopt_api_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples/unicycle)
target_compile_options(sailopt_api_tests PRIVATE -O1 -Wall -Wextra -Wpedantic -UNDEBUG)
catch_discover_tests(sailopt_api_tests)

# The host's peers and their adapters: the sparsity the NLPs declare, Ipopt
# and the SQP-Ipopt cross-check (if the build has Ipopt), NLopt SLSQP (if
# it has NLopt). A build without them still builds and runs the rest.
add_executable(sailopt_host_tests test_structure.cpp)
if(TARGET sailopt_ipopt)
  target_sources(sailopt_host_tests PRIVATE test_ipopt.cpp test_crosscheck.cpp test_ocp_layer.cpp)
  target_link_libraries(sailopt_host_tests PRIVATE sailopt_test_instances)
endif()
if(TARGET sailopt_nlopt)
  target_sources(sailopt_host_tests PRIVATE test_nlopt.cpp)
endif()
target_include_directories(sailopt_host_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples/unicycle)
target_compile_options(sailopt_host_tests PRIVATE -O1 -Wall -Wextra -Wpedantic -UNDEBUG)
target_link_libraries(sailopt_host_tests PRIVATE sailopt::host Catch2::Catch2 sailopt_test_main)
catch_discover_tests(sailopt_host_tests)

# The CLI's error paths (non-zero exit, one line on stderr).
set(cli_expect sh ${CMAKE_CURRENT_SOURCE_DIR}/cli_expect.sh)
set(cli $<TARGET_FILE:sailopt_cli>)
add_test(NAME cli.bare_call_prints_usage COMMAND ${cli_expect} 2 "^usage: sailopt solve" --lines 8 -- ${cli})
add_test(NAME cli.unknown_scenario COMMAND ${cli_expect} 2 "^sailopt: unknown scenario 'tack8'" -- ${cli} solve tack8)
add_test(NAME cli.bad_flag COMMAND ${cli_expect} 2 "^sailopt: bad argument '--fast'" -- ${cli} solve tack7 --fast)
add_test(NAME cli.missing_value COMMAND ${cli_expect} 2 "^sailopt: --solver needs a value" -- ${cli} solve tack7 --solver)
add_test(NAME cli.empty_csv_name COMMAND ${cli_expect} 2 "^sailopt: --csv needs a file name" -- ${cli} solve tack7 --csv "")
add_test(NAME cli.mpc_gust_out_of_range
  COMMAND ${cli_expect} 2 "^sailopt: --gust needs a relative amplitude in \\[0, 0.5\\]" --no-stdout -- ${cli} mpc --gust 2)
add_test(NAME cli.mpc_noise_needs_two_amplitudes
  COMMAND ${cli_expect} 2 "^sailopt: --noise needs two amplitudes" --no-stdout -- ${cli} mpc --noise 0.1)
add_test(NAME cli.unwritable_csv_before_solve
  COMMAND ${cli_expect} 1 "^sailopt: cannot open /nonexistent-dir/x.csv: No such file or directory$"
  --no-stdout -- ${cli} solve tack7 --csv /nonexistent-dir/x.csv)
add_test(NAME cli.json_to_full_disk
  COMMAND ${cli_expect} 1 "^sailopt: cannot write standard output: No space left on device$"
  --stdout /dev/full -- ${cli} solve close-hauled --json)
if(TARGET sailopt_ipopt)
  add_test(NAME cli.bfgs_with_ipopt_rejected
    COMMAND ${cli_expect} 2 "^sailopt: --hessian applies to the sqp solver only" -- ${cli} solve tack7 --hessian bfgs --solver ipopt)
else()
  add_test(NAME cli.no_ipopt_solver
    COMMAND ${cli_expect} 2 "^sailopt: --solver ipopt: this sailopt was built without Ipopt" -- ${cli} solve tack7 --solver ipopt)
  add_test(NAME cli.no_ipopt_crosscheck
    COMMAND ${cli_expect} 2 "^sailopt: crosscheck needs Ipopt" -- ${cli} crosscheck)
endif()

# The controller and its closed loop: a small executable of its own.
add_executable(sailopt_mpc_tests test_mpc.cpp)
target_compile_definitions(sailopt_mpc_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_compile_options(sailopt_mpc_tests PRIVATE -O2 -Wall -Wextra -Wpedantic -UNDEBUG)
target_link_libraries(sailopt_mpc_tests PRIVATE sailopt::sailopt Catch2::Catch2 sailopt_test_main)
# COST (see the consumer test below): its firmware test runs QEMU for ~10 s.
catch_discover_tests(sailopt_mpc_tests PROPERTIES COST 10)

set(SAILOPT_MPC_FIRMWARE_ELF "" CACHE FILEPATH "Controller firmware image to compare with the host's closed loop (optional)")
if(SAILOPT_MPC_FIRMWARE_ELF)
  target_sources(sailopt_mpc_tests PRIVATE test_mpc_firmware.cpp)
  target_compile_definitions(sailopt_mpc_tests PRIVATE
    SAILOPT_MPC_FIRMWARE_ELF="${SAILOPT_MPC_FIRMWARE_ELF}"
    SAILOPT_QEMU_RUNNER="${PROJECT_SOURCE_DIR}/cross/qemu-run.sh")
endif()

# The QP's tests, an executable of their own (also built sanitized below).
set(SAILOPT_QP_TEST_SOURCES test_qp.cpp test_qp_semidefinite.cpp test_qp_regressions.cpp)
add_executable(sailopt_qp_tests ${SAILOPT_QP_TEST_SOURCES})
target_compile_definitions(sailopt_qp_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
# -O1, as the other test executables: test_qp.cpp took 147 CPU-s to compile at -O3.
target_compile_options(sailopt_qp_tests PRIVATE -O1 -Wall -Wextra -Wpedantic -UNDEBUG)
target_link_libraries(sailopt_qp_tests PRIVATE sailopt::sailopt Catch2::Catch2 sailopt_test_main)
catch_discover_tests(sailopt_qp_tests)

# The QPs the SQP and the controller solve, recorded (host/qp_recorder.hpp) and solved again cold and warm.
add_executable(sailopt_qp_recorded_tests test_qp_recorded.cpp)
target_compile_options(sailopt_qp_recorded_tests PRIVATE -O1 -Wall -Wextra -Wpedantic -UNDEBUG)
target_link_libraries(sailopt_qp_recorded_tests PRIVATE sailopt::host Catch2::Catch2 sailopt_test_main)
catch_discover_tests(sailopt_qp_recorded_tests)

# The QP and the SQP in float (the float defaults of settings.hpp): a small executable.
add_executable(sailopt_float_tests test_qp_float.cpp test_sqp_float.cpp)
target_include_directories(sailopt_float_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(sailopt_float_tests PRIVATE -O1 -Wall -Wextra -Wpedantic -UNDEBUG)
target_link_libraries(sailopt_float_tests PRIVATE sailopt::sailopt Catch2::Catch2 sailopt_test_main)
catch_discover_tests(sailopt_float_tests)

# The OCP layer, the models and the controller in float (test_ocp_float.cpp).
# Eigen's runtime allocation check comes with sailopt_test_instances.
add_executable(sailopt_ocp_float_tests test_ocp_float.cpp test_ocp_float_examples.cpp test_mpc_float.cpp)
target_include_directories(sailopt_ocp_float_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(sailopt_ocp_float_tests PRIVATE -O1 -Wall -Wextra -Wpedantic -UNDEBUG)
target_link_libraries(sailopt_ocp_float_tests PRIVATE sailopt::sailopt sailopt::host Catch2::Catch2 sailopt_test_main
  sailopt_test_instances)
catch_discover_tests(sailopt_ocp_float_tests)

# QP sanitizer build (ASan + UBSan, -O1, any finding aborts). Off by default; .ci/test.sh turns it on.
option(SAILOPT_QP_SANITIZE "Build and register the QP tests under ASan + UBSan" OFF)
if(SAILOPT_QP_SANITIZE)
  set(sanitize -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  # The reproducers only: the whole QP suite under ASan needs ~1.6 GB and
  # tens of minutes per file to compile on 2 cores.
  add_executable(sailopt_qp_tests_sanitized test_qp_regressions.cpp)
  target_compile_definitions(sailopt_qp_tests_sanitized PRIVATE EIGEN_RUNTIME_NO_MALLOC)
  # -g1: the line tables a finding's stack trace needs, without the types and
  # locals of -g (a third of the file's compile time).
  target_compile_options(sailopt_qp_tests_sanitized PRIVATE -O1 -g1 -UNDEBUG ${sanitize})
  target_link_options(sailopt_qp_tests_sanitized PRIVATE ${sanitize})
  target_link_libraries(sailopt_qp_tests_sanitized PRIVATE sailopt::sailopt Catch2::Catch2 sailopt_test_main)
  add_test(NAME qp_sanitized COMMAND sailopt_qp_tests_sanitized)
endif()
if(TARGET sailopt_polar)
  # The polar diagram: a small executable of its own, linked with
  # the sweep library of `sailopt polar`, so the main test binary is not rebuilt.
  add_executable(sailopt_polar_tests test_polar.cpp)
  target_include_directories(sailopt_polar_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(sailopt_polar_tests PRIVATE -O1 -Wall -Wextra -Wpedantic -UNDEBUG)
  target_link_libraries(sailopt_polar_tests PRIVATE sailopt_polar Catch2::Catch2 sailopt_test_main)
  catch_discover_tests(sailopt_polar_tests PROPERTIES COST 4)  # ~4 s each (COST: see the consumer test)
endif()

# The firmware image against the host build (needs a firmware build tree).
set(SAILOPT_FIRMWARE_ELF "" CACHE FILEPATH "Firmware image to check against the host build (optional)")
if(SAILOPT_FIRMWARE_ELF)
  target_sources(sailopt_tests PRIVATE test_firmware.cpp)
  target_compile_definitions(sailopt_tests PRIVATE
    SAILOPT_FIRMWARE_ELF="${SAILOPT_FIRMWARE_ELF}"
    SAILOPT_QEMU_RUNNER="${PROJECT_SOURCE_DIR}/cross/qemu-run.sh")
endif()

# The float images of a single-precision part (the STM32F405's) against the
# host's float runs, an executable of its own (needs that firmware build tree).
set(SAILOPT_FLOAT_FIRMWARE_DIR "" CACHE PATH "Folder of the float firmware images to check against the host (optional)")
if(SAILOPT_FLOAT_FIRMWARE_DIR)
  add_executable(sailopt_firmware_float_tests test_firmware_float.cpp)
  target_include_directories(sailopt_firmware_float_tests PRIVATE ${PROJECT_SOURCE_DIR}/firmware
                                                                   ${PROJECT_SOURCE_DIR}/examples/cart_pole)
  target_compile_definitions(sailopt_firmware_float_tests PRIVATE
    SAILOPT_FLOAT_FIRMWARE_DIR="${SAILOPT_FLOAT_FIRMWARE_DIR}"
    SAILOPT_QEMU_RUNNER="${PROJECT_SOURCE_DIR}/cross/qemu-run.sh")
  target_compile_options(sailopt_firmware_float_tests PRIVATE -O2 -Wall -Wextra -Wpedantic -UNDEBUG)
  target_link_libraries(sailopt_firmware_float_tests PRIVATE sailopt::sailopt Catch2::Catch2 sailopt_test_main
    sailopt_test_instances)
  catch_discover_tests(sailopt_firmware_float_tests PROPERTIES COST 10)  # QEMU runs of seconds (COST: see the consumer test)
endif()

# The documents show these files as they are (readme_contains.cmake).
function(sailopt_doc_shows name doc snippet)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/${doc}
    -DSNIPPET=${PROJECT_SOURCE_DIR}/${snippet} -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_contains.cmake)
endfunction()
sailopt_doc_shows(readme_shows_the_example README.md examples/double_integrator/main.cpp)

# Jets as a user writes them (mixed arithmetic, math spellings, float): a
# small executable, so that it compiles in seconds.
add_executable(sailopt_jet_tests test_jet.cpp)
target_compile_options(sailopt_jet_tests PRIVATE -O1 -Wall -Wextra -Wpedantic -UNDEBUG)
target_link_libraries(sailopt_jet_tests PRIVATE sailopt::sailopt Catch2::Catch2 sailopt_test_main)
catch_discover_tests(sailopt_jet_tests)
# Code that must not compile: test NAME builds compile_fail/SOURCE.cpp and
# passes when the compiler's message matches REGEX.
function(sailopt_compile_fail_test name source regex)
  add_library(${source} OBJECT EXCLUDE_FROM_ALL compile_fail/${source}.cpp)
  target_link_libraries(${source} PRIVATE sailopt::sailopt)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target ${source})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT LC_ALL=C PASS_REGULAR_EXPRESSION "${regex}")
endfunction()
# A wrong user type gives an error whose message names what it misses.
sailopt_compile_fail_test(ocp_concept_rejects_a_bad_problem problem_without_status
  "OcpProblem: needs an enum Status")
sailopt_compile_fail_test(ocp_concept_names_a_missing_guess problem_without_guess
  "OcpProblem: needs void defaults.*initial_guess")
# std::sin(jet) is a compile error that names sin and the jet (g++: "call
# to 'sin(const sailopt::Jet<...>&)'"; clang: "call to 'sin'", then the
# offending line or the candidates' "no known conversion from 'const
# sailopt::Jet<...>'").
sailopt_compile_fail_test(jet_std_sin_is_a_compile_error std_sin_of_a_jet
  "no matching function for call to 'sin[(']([^;])*sailopt::Jet")

# A C99 program against the C API, strict, passing when it prints `passed`.
function(sailopt_c_api_test test target source passed)
  add_executable(${target} ${source})
  set_target_properties(${target} PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  target_link_libraries(${target} PRIVATE sailopt::sailopt_c)
  add_test(NAME ${test} COMMAND ${target})
  set_tests_properties(${test} PROPERTIES PASS_REGULAR_EXPRESSION "${passed}")
endfunction()
# Every function and error code; the float families (sailopt_f32_*) against the double ones.
sailopt_c_api_test(capi_c_test test_capi capi/test_capi.c "all C API checks passed")
sailopt_c_api_test(capi_c_float_test test_capi_float capi/test_capi_float.c "all C API float checks passed")

# The README's controller example (C11, for _Alignas): it runs, warm
# periods converge, no fallback; and it is the text the README shows.
add_executable(capi_controller_example capi/controller_example.c)
set_target_properties(capi_controller_example PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(capi_controller_example PRIVATE -Wall -Wextra -Wpedantic -Werror)
target_link_libraries(capi_controller_example PRIVATE sailopt::sailopt_c)
add_test(NAME capi_controller_example_runs COMMAND capi_controller_example)
set_tests_properties(capi_controller_example_runs PROPERTIES
  PASS_REGULAR_EXPRESSION "period 4: converged" FAIL_REGULAR_EXPRESSION "fallback")
sailopt_doc_shows(readme_shows_the_controller_example docs/c-api.md tests/capi/controller_example.c)

# The storage each handle needs, as docs/c-api.md's table shows it.
add_executable(capi_storage_sizes capi/storage_sizes.c)
target_link_libraries(capi_storage_sizes PRIVATE sailopt::sailopt_c)
add_test(NAME readme_shows_the_storage_sizes
  COMMAND ${CMAKE_COMMAND} -DREADME=${PROJECT_SOURCE_DIR}/docs/c-api.md -DPROGRAM=$<TARGET_FILE:capi_storage_sizes>
          -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_contains_output.cmake)

# The installed package, used by a project outside this build both ways:
# find_package(sailopt) and pkg-config (tests/consumer).
add_test(NAME consumer_uses_the_installed_package
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer
          -DGENERATOR=${CMAKE_GENERATOR} -DEXAMPLES=${PROJECT_SOURCE_DIR}/examples
          -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer.cmake)
# The source tree added to a user's project (add_subdirectory), which gets
# the library only (tests/subdirectory).
add_test(NAME consumer_add_subdirectory_gets_the_library_only
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/subdirectory
          -DGENERATOR=${CMAKE_GENERATOR} -P ${CMAKE_CURRENT_SOURCE_DIR}/subdirectory/run_subdirectory.cmake)
set_tests_properties(consumer_add_subdirectory_gets_the_library_only PROPERTIES TIMEOUT 600 COST 20)
# COST: ctest -j starts the most costly tests first; without the measured
# costs of an earlier run (a fresh clone), it has only these, so the longest
# tests (seconds, measured) do not start last and run alone at the end.
set_tests_properties(consumer_uses_the_installed_package PROPERTIES TIMEOUT 600 COST 30)
# With Ipopt, the consumer also builds the cart-pole's cross-check against
# the installed component ipopt; these run it.
if(TARGET sailopt_ipopt)
  set_tests_properties(consumer_uses_the_installed_package PROPERTIES FIXTURES_SETUP installed_package)
  foreach(n IN ITEMS 20 40 80)
    set(test "example cart-pole: SQP against Ipopt through the installed ipopt component, N = ${n}")
    add_test(NAME ${test} COMMAND ${CMAKE_CURRENT_BINARY_DIR}/consumer/cart_pole/cart_pole_crosscheck ${n})
    set_tests_properties(${test} PROPERTIES FIXTURES_REQUIRED installed_package)
  endforeach()
endif()
# The documents show the consumer's files as they are.
sailopt_doc_shows(readme_shows_consumer_CMakeLists_txt README.md tests/consumer/CMakeLists.txt)
sailopt_doc_shows(readme_shows_consumer_main_c docs/c-api.md tests/consumer/main.c)
sailopt_doc_shows(readme_shows_consumer_pkgconfig_sh docs/getting-started.md tests/consumer/pkgconfig.sh)

# Every relative link and file path named in README.md and docs/ exists.
add_test(NAME docs_name_only_existing_files
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/readme_paths_exist.cmake)

# The SQP's robustness sets, tests/robustness/: a measuring program
# sqp_robustness 200 --ipopt measures the full sets, SQP beside Ipopt.
if(TARGET sailopt_ipopt)
  add_executable(sqp_robustness EXCLUDE_FROM_ALL robustness/sqp_robustness.cpp)
  target_link_libraries(sqp_robustness PRIVATE sailopt::ipopt)
  target_compile_options(sqp_robustness PRIVATE -O2 -Wall -Wextra -Wpedantic)
  # A seeded quarter of the sets and one start per failure class, as CTests
  # (-O2: about 10 s).
  add_executable(sailopt_robustness_tests robustness/test_robustness.cpp)
  target_include_directories(sailopt_robustness_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(sailopt_robustness_tests PRIVATE sailopt::ipopt Catch2::Catch2 sailopt_test_main
    sailopt_test_instances)
  target_compile_options(sailopt_robustness_tests PRIVATE -O2 -Wall -Wextra -Wpedantic -UNDEBUG)
  catch_discover_tests(sailopt_robustness_tests)
endif()

# The main job's steps (.ci/main-job.sh) at small size, so that a main job
# that cannot finish fails here: every program and script it runs, the
# scripts with the configured interpreter (sailopt-python), each output file
# checked to exist and not be empty. Needs the benchmark program (built by
# the fixture) and both peers.
if(TARGET sailopt_bench AND TARGET sailopt_polar)
  add_test(NAME main_job_small_builds_the_benchmark
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target sailopt_bench)
  set_tests_properties(main_job_small_builds_the_benchmark PROPERTIES FIXTURES_SETUP main_job TIMEOUT 900 COST 40)
  add_test(NAME main_job_small
    COMMAND ${PROJECT_SOURCE_DIR}/.ci/main-job.sh --small ${CMAKE_BINARY_DIR} none
            ${CMAKE_CURRENT_BINARY_DIR}/main_job/report ${CMAKE_CURRENT_BINARY_DIR}/main_job/figures)
  set_tests_properties(main_job_small PROPERTIES FIXTURES_REQUIRED main_job TIMEOUT 900 COST 40)
endif()

# The stage-wise (Riccati) QP subproblem: its own executable, the heap
# check compiled in.
add_executable(sailopt_structured_tests test_structured.cpp test_structured_sailboat.cpp)
target_compile_definitions(sailopt_structured_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
target_include_directories(sailopt_structured_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples ${PROJECT_SOURCE_DIR}/examples/unicycle)
target_compile_options(sailopt_structured_tests PRIVATE -O2 -Wall -Wextra -Wpedantic -UNDEBUG)
target_link_libraries(sailopt_structured_tests PRIVATE sailopt::sailopt Catch2::Catch2 sailopt_test_main sailopt::host
  sailopt_test_instances)
catch_discover_tests(sailopt_structured_tests)

# Constraints a measured state breaks: stage-0 rows, soft constraints (ocp/soft.hpp).
add_executable(sailopt_soft_tests test_soft.cpp)
target_include_directories(sailopt_soft_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples/unicycle)
target_compile_options(sailopt_soft_tests PRIVATE -O1 -Wall -Wextra -Wpedantic -UNDEBUG)
target_link_libraries(sailopt_soft_tests PRIVATE sailopt::sailopt sailopt::host Catch2::Catch2 sailopt_test_main)
catch_discover_tests(sailopt_soft_tests)
