# SPDX-License-Identifier: BSD-2-Clause
# A project that uses an installed sailopt (not part of sailopt's build):
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<sailopt's install prefix>
cmake_minimum_required(VERSION 3.25)
project(sailopt_consumer LANGUAGES C CXX)
set(CMAKE_C_STANDARD 11)

find_package(sailopt 0.1 REQUIRED)

add_executable(consumer_c main.c)      # C: the C API, sailopt.h
target_link_libraries(consumer_c PRIVATE sailopt::sailopt_c)

add_executable(consumer_cpp main.cpp)  # C++20: the header-only library
target_link_libraries(consumer_cpp PRIVATE sailopt::sailopt)
