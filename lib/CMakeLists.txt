# The solver library: header templates plus one translation unit that
# instantiates them for N = 1, 7, 10 with warnings as errors.
add_library(sailopt STATIC src/instantiate.cpp)
add_library(sailopt::sailopt ALIAS sailopt)
target_include_directories(sailopt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sailopt PUBLIC Eigen3::Eigen)
target_compile_features(sailopt PUBLIC cxx_std_20)
target_compile_options(sailopt PRIVATE -Wall -Wextra -Wpedantic -Werror -fno-exceptions)
