# Ipopt adapter (ipopt_solver.hpp) and multistart (multistart.hpp): host
# only, so Ipopt never reaches lib/ or firmware/.
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
add_library(sailopt_ipopt STATIC ipopt_solver.cpp)
add_library(sailopt::ipopt ALIAS sailopt_ipopt)
target_include_directories(sailopt_ipopt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sailopt_ipopt PUBLIC PkgConfig::IPOPT sailopt::sailopt)
target_compile_options(sailopt_ipopt PRIVATE -Wall -Wextra -Wpedantic -Werror)

# `sailopt polar` (polar_command.hpp): the sweep, shared by the CLI and its tests.
add_library(sailopt_polar STATIC polar_command.cpp)
target_link_libraries(sailopt_polar PUBLIC sailopt::ipopt)
target_compile_options(sailopt_polar PRIVATE -Wall -Wextra -Wpedantic -Werror)

# The sailopt command-line program.
add_executable(sailopt_cli main.cpp)
set_target_properties(sailopt_cli PROPERTIES OUTPUT_NAME sailopt)
target_link_libraries(sailopt_cli PRIVATE sailopt::ipopt sailopt_polar)
target_compile_options(sailopt_cli PRIVATE -Wall -Wextra -Wpedantic -Werror)

# Benchmark: sailopt's SQP against Ipopt per scenario (host/bench/run_benchmark.sh).
add_executable(sailopt_bench bench/bench.cpp)
target_link_libraries(sailopt_bench PRIVATE sailopt::ipopt)
target_compile_options(sailopt_bench PRIVATE -Wall -Wextra -Wpedantic -Werror)

# Benchmark of the QP alone on the sizes the SQP uses.
add_executable(bench_qp bench_qp.cpp)
target_link_libraries(bench_qp PRIVATE sailopt::sailopt)
target_compile_options(bench_qp PRIVATE -O3 -Wall -Wextra -Wpedantic -Werror)
