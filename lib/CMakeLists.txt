# The solver library is header-only: templates sized at compile time.
add_library(sailopt INTERFACE)
add_library(sailopt::sailopt ALIAS sailopt)
target_include_directories(sailopt INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sailopt INTERFACE Eigen3::Eigen)
target_compile_features(sailopt INTERFACE cxx_std_20)

# Instantiates every template for N = 1, 7, 10 with warnings as errors, in
# every build (host and firmware); nothing links it.
add_library(sailopt_instantiate OBJECT src/instantiate.cpp)
target_link_libraries(sailopt_instantiate PRIVATE sailopt)
target_compile_options(sailopt_instantiate PRIVATE -Wall -Wextra -Wpedantic -Werror -fno-exceptions)
