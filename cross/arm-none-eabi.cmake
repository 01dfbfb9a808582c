# SPDX-License-Identifier: BSD-2-Clause
# Toolchain for the sailopt firmware: bare-metal Cortex-M, GNU Arm Embedded
# 12 + newlib. SAILOPT_BOARD names the board (a folder of firmware/boards, one
# configure preset each); SAILOPT_CPU_FLAGS defaults to its core's flags:
#   mps2-an500 (Cortex-M7, double-precision FPU):
#     -mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard
#   stm32f405 (Cortex-M4F, single-precision FPU; double in software):
#     -mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard
set(CMAKE_SYSTEM_NAME Generic)
set(SAILOPT_BOARD "mps2-an500" CACHE STRING "Board of the firmware: a folder of firmware/boards")
if(SAILOPT_BOARD STREQUAL "stm32f405")
  set(CMAKE_SYSTEM_PROCESSOR cortex-m4)
  set(_sailopt_cpu_default "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
else()
  set(CMAKE_SYSTEM_PROCESSOR cortex-m7)
  set(_sailopt_cpu_default "-mcpu=cortex-m7 -mthumb -mfpu=fpv5-d16 -mfloat-abi=hard")
endif()
set(SAILOPT_CPU_FLAGS "${_sailopt_cpu_default}" CACHE STRING "Compiler flags of the board's core and FPU")
# The test projects CMake compiles while configuring use the same flags.
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES SAILOPT_BOARD SAILOPT_CPU_FLAGS)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
# Test programs cannot be linked without the board's startup and linker script.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Applies to every translation unit of the build tree, the library included.
#  -ffp-contract=off: GCC fuses a*b+c into VFMA by default in C++; the host
#     (x86-64 baseline, no FMA) does not, so fusing would make target and host
#     disagree in the last digits.
#  -fno-threadsafe-statics: single-threaded image; avoids __cxa_guard_*.
#  EIGEN_NO_MALLOC: Eigen asserts on any dynamic allocation. No vectorization
#     flag is needed: Eigen has no SIMD path for Cortex-M (no NEON).
set(_sailopt_common "${SAILOPT_CPU_FLAGS} -ffunction-sections -fdata-sections -ffp-contract=off -DEIGEN_NO_MALLOC")
set(CMAKE_C_FLAGS_INIT "${_sailopt_common}")
set(CMAKE_CXX_FLAGS_INIT "${_sailopt_common} -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_ASM_FLAGS_INIT "${SAILOPT_CPU_FLAGS}")
# The optimisation level the firmware ships with, exactly: CMake would append
# its own -O3 to a *_FLAGS_RELEASE_INIT, so the cache entries are set here.
set(SAILOPT_FW_OPT "-O2" CACHE STRING "Optimisation level of the firmware build")
foreach(_lang C CXX ASM)
  set(CMAKE_${_lang}_FLAGS_RELEASE "${SAILOPT_FW_OPT} -DNDEBUG" CACHE STRING "")
  set(CMAKE_${_lang}_FLAGS_RELWITHDEBINFO "${SAILOPT_FW_OPT} -g -DNDEBUG" CACHE STRING "")
endforeach()
# The compile flags also reach the link line, which picks the multilib
# (thumb/v7e-m+dp/hard on the M7, thumb/v7e-m+fp/hard on the M4F). Startup, linker script, --specs and the heap ban are
# per image: firmware/CMakeLists.txt.

# add_test(NAME x COMMAND <firmware target>) runs the ELF under QEMU.
set(CMAKE_CROSSCOMPILING_EMULATOR ${CMAKE_CURRENT_LIST_DIR}/qemu-run.sh)

