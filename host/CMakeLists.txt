# SPDX-License-Identifier: BSD-2-Clause
# The host side: report and solver drivers (sailopt_host), the optional
# peers Ipopt (sailopt_ipopt) and NLopt SLSQP (sailopt_nlopt), the CLI and
# the benchmarks. Peers are host only, so they never reach lib/ or firmware/.
option(SAILOPT_WITH_IPOPT "Use Ipopt (--solver ipopt, crosscheck, benchmark peer) if it is installed" ON)
find_package(PkgConfig)
if(PKG_CONFIG_FOUND AND SAILOPT_WITH_IPOPT)
  pkg_check_modules(IPOPT IMPORTED_TARGET ipopt)
endif()
if(PKG_CONFIG_FOUND)
  pkg_check_modules(NLOPT IMPORTED_TARGET nlopt)
endif()

set(host_warnings -Wall -Wextra -Wpedantic -Werror)
add_library(sailopt_host INTERFACE)  # kkt.hpp, report.hpp, solvers.hpp, multistart.hpp
add_library(sailopt::host ALIAS sailopt_host)
target_include_directories(sailopt_host INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sailopt_host INTERFACE sailopt::sailopt)

if(IPOPT_FOUND)
  # Also the installed package's component ipopt (find_package(sailopt
  # COMPONENTS ipopt), target sailopt::ipopt): ipopt_solver.hpp and kkt.hpp
  # in <prefix>/include/sailopt/ipopt, for a user's own cross-checks.
  include(GNUInstallDirs)
  add_library(sailopt_ipopt STATIC ipopt_solver.cpp)
  add_library(sailopt::ipopt ALIAS sailopt_ipopt)
  set_target_properties(sailopt_ipopt PROPERTIES EXPORT_NAME ipopt)
  target_include_directories(sailopt_ipopt PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/sailopt/ipopt>)
  target_link_libraries(sailopt_ipopt PUBLIC PkgConfig::IPOPT sailopt::sailopt)
  target_compile_definitions(sailopt_ipopt PUBLIC SAILOPT_HAVE_IPOPT=1)
  target_compile_options(sailopt_ipopt PRIVATE ${host_warnings})
  target_link_libraries(sailopt_host INTERFACE sailopt_ipopt)
  install(TARGETS sailopt_ipopt EXPORT sailoptIpoptTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(FILES ipopt_solver.hpp kkt.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sailopt/ipopt)
  install(EXPORT sailoptIpoptTargets NAMESPACE sailopt:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sailopt)
endif()
if(NLOPT_FOUND)
  add_library(sailopt_nlopt STATIC nlopt_solver.cpp)
  add_library(sailopt::nlopt ALIAS sailopt_nlopt)
  target_include_directories(sailopt_nlopt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(sailopt_nlopt PUBLIC PkgConfig::NLOPT sailopt::sailopt)
  target_compile_definitions(sailopt_nlopt PUBLIC SAILOPT_HAVE_NLOPT=1)
  target_compile_options(sailopt_nlopt PRIVATE ${host_warnings})
  target_link_libraries(sailopt_host INTERFACE sailopt_nlopt)
endif()
message(STATUS "sailopt host peers: Ipopt ${IPOPT_FOUND} (SAILOPT_WITH_IPOPT=${SAILOPT_WITH_IPOPT}), NLopt ${NLOPT_FOUND}")

# `sailopt polar` (polar_command.hpp): the sweep, shared by the CLI and its
# tests; it cross-checks every point with Ipopt, so it needs Ipopt.
if(IPOPT_FOUND)
  add_library(sailopt_polar STATIC polar_command.cpp)
  target_link_libraries(sailopt_polar PUBLIC sailopt::host)
  target_compile_options(sailopt_polar PRIVATE ${host_warnings})
endif()

# The paper's SQPs in double and float (paper_sqps.hpp), compiled once for
# the CLI's translation units that solve them (main.cpp, paper_float.cpp).
add_library(sailopt_paper_sqps STATIC paper_sqps.cpp)
target_link_libraries(sailopt_paper_sqps PUBLIC sailopt::host)
# GCC 12 at -O3 reports Eigen's dynamic-size matrix-vector loop in the
# float solver as "iteration 4611686018427387903 invokes undefined
# behavior": a false positive (the loop runs to the product's own size).
target_compile_options(sailopt_paper_sqps PRIVATE ${host_warnings} $<$<CXX_COMPILER_ID:GNU>:-Wno-aggressive-loop-optimizations>)

# The sailopt command-line program (sqp only without Ipopt).
add_executable(sailopt_cli main.cpp mpc_command.cpp paper_float.cpp)
set_target_properties(sailopt_cli PROPERTIES OUTPUT_NAME sailopt)
target_link_libraries(sailopt_cli PRIVATE sailopt::host sailopt_paper_sqps)
if(IPOPT_FOUND)
  target_link_libraries(sailopt_cli PRIVATE sailopt_polar)
endif()
target_compile_options(sailopt_cli PRIVATE ${host_warnings})

# Benchmark: sailopt's SQP against Ipopt and NLopt SLSQP per scenario, and
# the robustness table (host/bench/run_benchmark.sh). Needs both peers. The
# two benchmark programs are made by the main job (.ci/build-and-run.sh), not
# by the tests: they print figures, they assert nothing.
if(IPOPT_FOUND AND NLOPT_FOUND)
  add_executable(sailopt_bench EXCLUDE_FROM_ALL bench/bench.cpp)
  target_link_libraries(sailopt_bench PRIVATE sailopt::host)
  target_compile_options(sailopt_bench PRIVATE ${host_warnings})
endif()

# Benchmark of the QP alone on the sizes the SQP uses.
add_executable(bench_qp EXCLUDE_FROM_ALL bench_qp.cpp)
target_link_libraries(bench_qp PRIVATE sailopt::sailopt)
target_compile_options(bench_qp PRIVATE -O3 ${host_warnings})

# The QPs the SQP and the controller solve, recorded and timed cold and
# warm (host/qp_recorder.hpp), optionally beside DAQP and qpOASES: each an
# install prefix built outside this tree, never required.
set(SAILOPT_DAQP_DIR "" CACHE PATH "DAQP install prefix for bench_qp_recorded (optional)")
set(SAILOPT_QPOASES_DIR "" CACHE PATH "qpOASES install prefix for bench_qp_recorded (optional)")
add_executable(bench_qp_recorded EXCLUDE_FROM_ALL bench_qp_recorded.cpp)
target_link_libraries(bench_qp_recorded PRIVATE sailopt::host)
target_compile_options(bench_qp_recorded PRIVATE -O3 ${host_warnings})
if(SAILOPT_DAQP_DIR)
  find_library(SAILOPT_DAQP_LIBRARY NAMES daqpstat daqp PATHS ${SAILOPT_DAQP_DIR}/lib NO_DEFAULT_PATH REQUIRED)
  target_include_directories(bench_qp_recorded SYSTEM PRIVATE ${SAILOPT_DAQP_DIR}/include)
  target_link_libraries(bench_qp_recorded PRIVATE ${SAILOPT_DAQP_LIBRARY} m)
  target_compile_definitions(bench_qp_recorded PRIVATE SAILOPT_HAVE_DAQP=1)
endif()
if(SAILOPT_QPOASES_DIR)
  find_library(SAILOPT_QPOASES_LIBRARY NAMES qpOASES PATHS ${SAILOPT_QPOASES_DIR}/lib NO_DEFAULT_PATH REQUIRED)
  target_include_directories(bench_qp_recorded SYSTEM PRIVATE ${SAILOPT_QPOASES_DIR}/include)
  target_link_libraries(bench_qp_recorded PRIVATE ${SAILOPT_QPOASES_LIBRARY})
  target_compile_definitions(bench_qp_recorded PRIVATE SAILOPT_HAVE_QPOASES=1)
endif()

# The scripts' interpreter (host/plots/CMakeLists.txt: build/host/sailopt-python).
add_subdirectory(plots)

# The structured (Riccati) QP path against the condensed one on the
# cart-pole, N = 20 .. 320 (docs/structured-qp.md).
add_executable(bench_structured EXCLUDE_FROM_ALL bench_structured.cpp)
target_link_libraries(bench_structured PRIVATE sailopt::sailopt)
target_include_directories(bench_structured PRIVATE ${PROJECT_SOURCE_DIR}/examples)
target_compile_options(bench_structured PRIVATE -O3 ${host_warnings})
