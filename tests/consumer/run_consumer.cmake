# SPDX-License-Identifier: BSD-2-Clause
# The installed-tree test: installs BUILD_DIR into WORK/prefix, then builds
# and runs tests/consumer against it with find_package(sailopt) (CMake) and
# with pkg-config (pkgconfig.sh). Every step must succeed.
#   cmake -DBUILD_DIR=... -DWORK=... -DGENERATOR=... -P run_consumer.cmake
function(step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${what}: ${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
endfunction()

set(src ${CMAKE_CURRENT_LIST_DIR})
set(prefix ${WORK}/prefix)
file(REMOVE_RECURSE ${WORK})
step("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})

# find_package(sailopt), Debug: no optimisation, the fastest compile.
step("configure" ${CMAKE_COMMAND} -S ${src} -B ${WORK}/cmake -G ${GENERATOR}
     -DCMAKE_BUILD_TYPE=Debug -DCMAKE_PREFIX_PATH=${prefix})
step("build" ${CMAKE_COMMAND} --build ${WORK}/cmake)
step("consumer_c (find_package)" ${WORK}/cmake/consumer_c)
step("consumer_cpp (find_package)" ${WORK}/cmake/consumer_cpp)

# pkg-config, from the installed sailopt.pc only.
file(GLOB pc_file ${prefix}/*/pkgconfig/sailopt.pc ${prefix}/*/*/pkgconfig/sailopt.pc)
if(NOT pc_file)
  message(FATAL_ERROR "no sailopt.pc under ${prefix}")
endif()
get_filename_component(pc_dir ${pc_file} DIRECTORY)
set(ENV{PKG_CONFIG_PATH} ${pc_dir})
step("pkg-config" pkg-config --cflags --libs sailopt)
step("build (pkg-config)" sh ${src}/pkgconfig.sh ${WORK}/consumer_c_pkgconfig)
step("consumer_c (pkg-config)" ${WORK}/consumer_c_pkgconfig)

# The component ipopt, if this sailopt has it: the cart-pole's cross-check
# built against the installed tree only (Debug: the fastest compile).
file(GLOB ipopt_targets ${prefix}/*/cmake/sailopt/sailoptIpoptTargets.cmake
     ${prefix}/*/*/cmake/sailopt/sailoptIpoptTargets.cmake)
if(ipopt_targets AND EXAMPLES)
  step("configure (component ipopt)" ${CMAKE_COMMAND} -S ${EXAMPLES}/cart_pole -B ${WORK}/cart_pole -G ${GENERATOR}
       -DCMAKE_BUILD_TYPE=Debug -DCMAKE_PREFIX_PATH=${prefix})
  step("build (component ipopt)" ${CMAKE_COMMAND} --build ${WORK}/cart_pole --target cart_pole_crosscheck)
endif()
